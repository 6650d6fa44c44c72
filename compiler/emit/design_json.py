"""design.json: the machine-readable record of a compiled design.

Byte-deterministic: dicts are built in a fixed order and dumped without sorting (the order
is the document's reading order), every float goes through `_num` (12 significant digits,
no -0) and figures that are round-off of the kinematic model are written as bounds, so the
file does not change between runs, hash seeds or machines. Drake's own verification
figures are written by `balance verify`, not here; "verification" holds what it needs to
check a compiled directory on its own (`balance verify DIR`): tolerances, the models, the
drive of the input joints (exact doubles: the check from the file must reach the same
ratios) and the random-state parameters.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import fields
from typing import Any

from compiler.emit.drive_record import topology_inputs, verification_drive
from compiler.emit.report import (
    ROUNDOFF_RELATIVE,
    TOOL,
    CompileResultLike,
    Figures,
    at_roundoff,
    changes,
    figures,
    one_turn,
    tool_version,
)
from compiler.emit.tex_prose import plain
from compiler.ir.derivation import Derivation
from compiler.ir.drive_law import DriveLaw
from compiler.ir.mechanism import Mechanism
from compiler.ir.simulation import TabulatedDrive
from compiler.kinematics import drive
from compiler.kinematics.trajectory import initial_motion

SCHEMA_VERSION = 1
SIGNIFICANT = 12
# Round-off relative to the figure's own scale: digits below it are not printed (a value
# 1e-8 of the original peak keeps 4 digits, one at 1e-3 keeps 9).
NOISE_RELATIVE = 1e-12

Json = dict[str, Any]


def _num(value: float, digits: int = SIGNIFICANT) -> float:
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"non-finite number {v!r} cannot be written to JSON")
    r = float(f"{v:.{digits}g}")
    return 0.0 if r == 0 else r


def _len(value: float, scale: float) -> float:
    """A length or angle: values below 1e-12 of `scale` are round-off, written as 0."""
    return 0.0 if abs(value) <= NOISE_RELATIVE * scale else _num(value)


def _vec(p: tuple[float, float] | complex, scale: float) -> list[float]:
    x, y = (p.real, p.imag) if isinstance(p, complex) else p
    return [_len(x, scale), _len(y, scale)]


def _angle(a: float) -> float:
    """Wrapped to (-pi, pi], so that a body along -x does not flip between +pi and -pi."""
    w = math.remainder(a, 2.0 * math.pi)
    if w <= -math.pi + NOISE_RELATIVE:
        w += 2.0 * math.pi
    return _len(w, 1.0)


def _plain(value: Any, where: str = "inputs") -> Any:
    """Spec data (already SI, plain) -> JSON values, key order kept."""
    if isinstance(value, Mapping):
        out: Json = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise TypeError(f"{where}: key {k!r} is not a string")
            out[k] = _plain(v, f"{where}.{k}")
        return out
    if isinstance(value, list | tuple):
        return [_plain(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        return _num(value)
    raise TypeError(f"{where}: cannot write {type(value).__name__} to JSON")


def _length_scale(mech: Mechanism) -> float:
    s = max((math.hypot(*p) for b in mech.bodies for _, p in b.points), default=1.0)
    return s if s > 0 else 1.0


def _topology(original: Mechanism, mech: Mechanism, scale: float) -> Json:
    """The balanced design's topology (counterweights are listed under design), with what
    the balancing added or changed relative to the original mechanism."""
    ch = changes(original, mech)
    bodies = [
        {
            "name": b.name,
            "mass": _num(b.mass),
            "com": _vec(b.com, scale),
            "inertia": _num(b.inertia),
            "radius_of_gyration": _num(b.radius_of_gyration),
            "points": {n: _vec(p, scale) for n, p in b.points},
        }
        for b in mech.bodies
    ]
    joints = []
    for j in mech.joints:
        row: Json = {
            "name": j.name,
            "kind": j.kind,
            "body_a": j.body_a,
            "point_a": j.point_a,
            "body_b": j.body_b,
            "point_b": j.point_b,
        }
        if j.kind == "prismatic":
            row["axis_angle"] = _angle(j.axis_angle)
        joints.append(row)
    dyads = [
        {
            "kind": d.kind,
            "link": d.link,
            "other": d.other,
            "joint_link": d.joint_link,
            "middle": d.middle,
            "joint_other": d.joint_other,
            "mode": d.mode,
        }
        for d in mech.dyads
    ]
    return {
        "bodies": bodies,
        "joints": joints,
        **_inputs(mech),
        "dyads": dyads,
        "cut_joints": list(mech.cut_joints),
        "mobility": mech.mobility,
        "added_bodies": list(ch.added_bodies),
        "added_joints": list(ch.added_joints),
        "modified_bodies": list(ch.modified_bodies),
    }


def _inputs(mech: Mechanism) -> dict[str, Any]:
    """`input` of a one-input mechanism; `inputs` and the `period` checked for several;
    with a pose drive, the actuated joints and the drive (compiler/emit/drive_record.py)."""
    if mech.drive is not None:
        return topology_inputs(mech)
    rows = [
        {
            "joint": im.joint,
            "body": im.body,
            "angle0": _num(im.angle0),
            "speed": _num(im.speed),
        }
        for im in mech.inputs
    ]
    if len(rows) == 1:
        return {"input": rows[0]}
    p = drive.period(mech)
    return {
        "inputs": rows,
        "period": {"duration": _num(p.duration), "periodic": p.periodic, "statement": p.statement},
    }


def _initial_configuration(mech: Mechanism, scale: float) -> Json:
    motion = initial_motion(mech)
    poses = []
    for b in mech.bodies:
        bm = motion[b.name]
        poses.append(
            {
                "body": b.name,
                "origin": _vec(complex(bm.origin[0]), scale),
                "angle": _angle(float(bm.angle[0])),
            }
        )
    joints = []
    for j in mech.joints:
        bm = motion[j.body_b]
        p = mech.body(j.body_b).point(j.point_b)
        pos, _, _ = bm.point(complex(p[0], p[1]))
        joints.append({"joint": j.name, "position": _vec(complex(pos[0]), scale)})
    angles: dict[str, Any] = (
        {"input_angle": _num(mech.input.angle0)}
        if len(mech.inputs) == 1
        else {"input_angles": [_num(im.angle0) for im in mech.inputs]}
    )
    return {**angles, "poses": poses, "joints": joints}


def _design(derivation: Derivation, balanced: Mechanism, scale: float) -> Json:
    values = []
    for r in derivation.results:
        # null without a paper value and where the quotient is infinite (paper value 0)
        d = r.relative_difference
        rel = None if d is None or math.isinf(d) else (0.0 if abs(d) <= NOISE_RELATIVE else _num(d))
        values.append(
            {
                "name": r.name,
                "value": _num(r.value),
                "unit": r.unit,
                "meaning": plain(r.meaning),
                "paper": None if r.paper is None else _num(r.paper),
                "relative_difference": rel,
            }
        )
    counterweights = [
        {
            "name": c.name,
            "body": c.body,
            "position": _vec(c.position, scale),
            "mass": _num(c.mass),
            "inertia": _num(c.inertia),
            "radius_of_gyration": _num(math.sqrt(c.inertia / c.mass)),
            "radius": _num(c.radius),
        }
        for c in balanced.counterweights
    ]
    out: Json = {
        "strategy": derivation.strategy,
        "claims": list(derivation.claims),
        "summary": plain(derivation.summary),
        "values": values,
        "counterweights": counterweights,
    }
    if balanced.counter_rotations:
        out["counter_rotations"] = [
            {
                "name": d.name,
                "carrier": d.carrier,
                "position": _vec(d.position, scale),
                "drive_joint": d.drive_joint,
                "drive_disc": d.drive_disc,
                "ratio": _num(d.ratio),
                "inertia": _num(d.inertia),
                "mass": _num(d.mass),
                "radius_of_gyration": _num(math.sqrt(d.inertia / d.mass)),
            }
            for d in balanced.counter_rotations
        ]
    if derivation.solutions:
        out["solutions"] = [
            {
                "label": f.label,
                "strategy": f.strategy,
                "added_mass": _num(f.added_mass),
                "added_inertia": _num(f.added_inertia),
                "gear_pairs": f.gear_pairs,
                "peak_input_torque": _num(f.peak_input_torque),
                "peak_joint_reaction": _num(f.peak_joint_reaction),
                "peak_reaction_joint": f.peak_reaction_joint,
            }
            for f in derivation.solutions
        ]
    return out


def _measured(value: float, scale: float, relative_to: str) -> float | Json:
    """A figure of the kinematic model with only the digits above its round-off."""
    if at_roundoff(value, scale):
        return {"below": ROUNDOFF_RELATIVE, "relative_to": relative_to}
    if scale <= 0:
        return _num(value)
    digits = min(SIGNIFICANT, int(math.floor(math.log10(abs(value) / (NOISE_RELATIVE * scale)))))
    return _num(value, max(digits, 1))


def _ratio(value: float) -> float | Json:
    """balanced / original, with only the digits above round-off."""
    if value <= ROUNDOFF_RELATIVE:
        return {"below": ROUNDOFF_RELATIVE}
    return _measured(value, 1.0, "")


def _shaking_quantity(orig: Figures, bal: Figures, unit: str, name: str) -> Json:
    scale = orig.peak
    ref = f"shaking.{name}.original.peak"
    ratio_peak = bal.peak / scale if scale > 0 else 0.0
    ratio_rms = bal.rms / orig.rms if orig.rms > 0 else 0.0
    return {
        "unit": unit,
        "original": {"peak": _num(orig.peak), "rms": _num(orig.rms)},
        "balanced": {
            "peak": _measured(bal.peak, scale, ref),
            "rms": _measured(bal.rms, scale, ref),
        },
        "ratio": {"peak": _ratio(ratio_peak), "rms": _ratio(ratio_rms)},
        "balanced_at_roundoff": at_roundoff(bal.peak, scale),
    }


def _shaking(result: CompileResultLike) -> Json:
    samples = max(result.spec.verify.samples, 2)
    sweep = one_turn(result.original, result.balanced, samples, endpoint=False)
    return {
        "model": "kinematic, constant input speed, no gravity (compiler.kinematics)",
        "samples_per_turn": samples,
        "moment_about": [0.0, 0.0],
        "force": _shaking_quantity(
            figures(sweep.force_original), figures(sweep.force_balanced), "N", "force"
        ),
        "moment": _shaking_quantity(
            figures(sweep.moment_original), figures(sweep.moment_balanced), "N m", "moment"
        ),
    }


def _exact(value: float) -> float:
    """A number `balance verify DIR` computes with: the double itself (json writes the
    shortest repr that reads back to it), no -0."""
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"non-finite number {v!r} cannot be written to JSON")
    return 0.0 if v == 0 else v


def _drive(mech: Mechanism) -> Json:
    """The inputs as `balance verify DIR` drives the emitted models: each input joint (its
    name in the SDFormat) at constant speed, as the joint's own coordinate (zero at the
    emitted configuration; the sign of the tree joint's parent -> child orientation)."""
    from compiler.passes.structure import spanning_tree

    tree = {tj.name: tj for tj in spanning_tree(mech)}
    inputs = []
    for im in mech.inputs:
        tj = tree[im.joint]
        sign = 1.0 if tj.child == im.body else -1.0
        inputs.append(
            {
                "joint": im.joint,
                "kind": tj.kind,
                "law": im.law.kind,
                "position0": 0.0,
                "rate": _exact(sign * im.speed),
                "angle0": _exact(im.angle0),
                "speed": _exact(im.speed),
                **({} if im.law.constant else {"motion_law": _law(im.law)}),
            }
        )
    return {
        # the period of all inputs (one turn of a single input): kinematics/drive.py
        "duration": _exact(drive.period(mech).duration),
        "inputs": inputs,
    }


def _law(law: DriveLaw) -> Json:
    """The input's motion law, exactly (compiler/ir/drive_law.py): `balance verify DIR`
    rebuilds it from these numbers alone."""
    rec = law.record()
    out: dict[str, Any] = {"kind": rec["kind"]}
    if "a0" in rec:
        out["a0"] = _exact(rec["a0"])
        out["harmonics"] = [
            {"order": h["order"], "cos": _exact(h["cos"]), "sin": _exact(h["sin"])}
            for h in rec["harmonics"]
        ]
        if "table" in rec:
            out["table"] = [_exact(x) for x in rec["table"]]
    if "ramp_time" in rec:
        out["ramp_time"] = _exact(rec["ramp_time"])
    return out


def _verification(result: CompileResultLike) -> Json:
    v = result.spec.verify
    tol = v.tolerances
    return {
        "cycles": v.cycles,
        "samples": v.samples,
        "tolerances": {f.name: _plain(getattr(tol, f.name)) for f in fields(tol)},
        # one SDFormat model per design stage, in order: original first, balanced last
        "models": {s.name: s.file for s in result.stages},
        "drive": (
            _drive(result.balanced)
            if result.balanced.drive is None
            else verification_drive(result.balanced, _table(result))
        ),
        "random_states": {
            "seed": v.random_states.seed,
            "draws": v.random_states.draws,
            "min_accepted": v.random_states.min_accepted,
            "spread": _plain(v.random_states.spread),
        },
    }


def _table(result: CompileResultLike) -> TabulatedDrive:
    """The simulation pass's tabulated drive (a pose-driven design's result has it)."""
    table = getattr(result, "simulation").tabulated  # noqa: B009 (not in the Protocol)
    assert isinstance(table, TabulatedDrive)
    return table


def design_document(result: CompileResultLike) -> Json:
    """The design record as plain JSON data, in reading order."""
    spec = result.spec
    scale = _length_scale(result.balanced)
    comparisons = [
        {
            "reference": c.reference,
            "printed": plain(c.printed),
            "derived": plain(c.derived),
            "agrees": c.agrees,
            "note": plain(c.note),
        }
        for c in result.derivation.comparisons
    ]
    return {
        "tool": {"name": TOOL, "version": tool_version()},
        "schema_version": SCHEMA_VERSION,
        "spec": {
            "name": spec.name,
            "description": spec.description,
            "inputs": _plain(spec.inputs),
        },
        "topology": _topology(result.original, result.balanced, scale),
        "initial_configuration": _initial_configuration(result.balanced, scale),
        "design": _design(result.derivation, result.balanced, scale),
        "comparisons": comparisons,
        "shaking": _shaking(result),
        "verification": _verification(result),
    }


def _dumps(value: Any, indent: str = "") -> str:
    """json.dumps(indent=2) layout, except that arrays of scalars (coordinates) stay on one
    line. Scalars and keys go through json.dumps itself (ASCII only, no NaN)."""
    inner = indent + "  "
    if isinstance(value, dict):
        if not value:
            return "{}"
        items = [f"{inner}{_scalar(k)}: {_dumps(v, inner)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + indent + "}"
    if isinstance(value, list):
        if all(not isinstance(v, dict | list) for v in value):
            return "[" + ", ".join(_scalar(v) for v in value) + "]"
        return "[\n" + ",\n".join(inner + _dumps(v, inner) for v in value) + "\n" + indent + "]"
    return _scalar(value)


def _scalar(value: Any) -> str:
    return json.dumps(value, ensure_ascii=True, allow_nan=False)


def render_design(result: CompileResultLike) -> str:
    """design.json text: 2-space indent, ASCII only, trailing newline."""
    return _dumps(design_document(result)) + "\n"


__all__ = ["design_document", "render_design"]
