"""design.json's record of a pose drive (Mechanism.drive): the prescribed trajectory of the
output body and the actuated joints' tabulated motion, as `balance verify DIR` reads it
(compiler/verify/plan.py). Numbers are the IR's and the simulation pass's doubles; this
module computes nothing."""

from __future__ import annotations

import math
from typing import Any

from compiler.ir.mechanism import Mechanism
from compiler.ir.pose_drive import PoseDrive
from compiler.ir.simulation import TabulatedDrive

Json = dict[str, Any]


def _exact(value: float) -> float:
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"non-finite number {v!r} cannot be written to JSON")
    return 0.0 if v == 0 else v


def pose_record(d: PoseDrive) -> Json:
    rec = d.record()
    rec["waypoints"] = [{k: _exact(v) for k, v in w.items()} for w in rec["waypoints"]]
    return rec


def topology_inputs(mech: Mechanism) -> Json:
    """The topology's `inputs` (the actuated joints), the drive and what the checks cover."""
    assert mech.drive is not None
    rows = [
        {
            "joint": im.joint,
            "body": im.body,
            "kind": mech.joint(im.joint).kind,
            "position0": _exact(im.angle0),
        }
        for im in mech.inputs
    ]
    d = mech.drive
    return {
        "inputs": rows,
        "drive": pose_record(d),
        "period": {"duration": _exact(d.duration), "periodic": False, "statement": d.statement},
    }


def verification_drive(mech: Mechanism, table: TabulatedDrive) -> Json:
    """The actuated joints as `balance verify DIR` drives the emitted models: tabulated
    tree coordinates (zero at the trajectory's start), rates and accelerations."""
    assert mech.drive is not None and table.joints == mech.input_joints
    inputs = []
    for k, im in enumerate(mech.inputs):
        rates = [row[k] for row in table.rate]
        inputs.append(
            {
                "joint": im.joint,
                "kind": mech.joint(im.joint).kind,
                "law": "tabulated",
                "position0": 0.0,
                "rate": _exact(max(rates, key=abs)),
                "angle0": _exact(im.angle0),
                "speed": _exact(max(rates, key=abs)),
            }
        )
    return {
        "duration": _exact(mech.drive.duration),
        "inputs": inputs,
        "pose": pose_record(mech.drive),
        "tabulated": {
            "t": [_exact(x - table.t[0]) for x in table.t],
            "position": [[_exact(x) for x in row] for row in table.position],
            "rate": [[_exact(x) for x in row] for row in table.rate],
            "acceleration": [[_exact(x) for x in row] for row in table.acceleration],
        },
    }
