"""The file against the compiler: the kinematics engine's states of the compiled mechanism
next to the states closed from the emitted file, at the same input angles.

This is a separate question from whether the file is balanced: a compiler bug (its
kinematics or its emitter) shows here, a defect of the file (a hand-edited mass, a
truncated number) shows in the balance criteria judged on the file alone, and also here
when the file no longer says what the compiler designed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.ir.mechanism import Mechanism
from compiler.kinematics import drive, solve
from compiler.model.dynamics import inertial, input_torque, input_torques
from compiler.model.momentum import gross_momentum
from compiler.passes.structure import joint_states
from compiler.verify.file_check import FileCheck, FileModel

R = NDArray[np.float64]


@dataclass(frozen=True)
class CompilerComparison:
    model: str
    point_difference: float  # max |body point: file-closed - kinematics engine| (m)
    joint_difference: float  # max |joint coordinate: file-closed - engine| (rad or m)
    momentum_difference: float  # max |L_file - L_engine| (kg m/s)
    angular_momentum_difference: float  # max |H_file - H_engine| (kg m^2/s)
    momentum_scale: float  # gross momentum: sum |m v| (max over samples)
    angular_momentum_scale: float
    length_scale: float  # m
    # the engine's Lagrangian input torque (eq. 58): (n,), or (n, m) for m inputs
    kinematic_torque: R

    @property
    def momentum_relative(self) -> float:
        return max(
            _ratio(self.momentum_difference, self.momentum_scale),
            _ratio(self.angular_momentum_difference, self.angular_momentum_scale),
        )

    @property
    def points_relative(self) -> float:
        return _ratio(self.point_difference, self.length_scale)

    def as_dict(self) -> dict[str, float]:
        return {
            "model": self.model,  # type: ignore[dict-item]
            "point_difference": self.point_difference,
            "joint_difference": self.joint_difference,
            "momentum_difference": self.momentum_difference,
            "angular_momentum_difference": self.angular_momentum_difference,
            "momentum_scale": self.momentum_scale,
            "angular_momentum_scale": self.angular_momentum_scale,
            "length_scale": self.length_scale,
            "peak_kinematic_torque": float(np.max(np.abs(self.kinematic_torque))),
        }


def _ratio(a: float, b: float) -> float:
    if b == 0:
        return 0.0 if a == 0 else float("inf")
    return a / b


def _kinematic_torque(mech: Mechanism, motion: Any, t: R, several: bool) -> R:
    """The engine's input torques along the motion (a pose drive's actuated joints: by
    virtual power through the output twist, model.dynamics.actuated_dynamics)."""
    if mech.drive is not None:
        from compiler.model.dynamics import actuated_dynamics

        return np.asarray(actuated_dynamics(mech, mech.drive.start + np.asarray(t))[1])
    return np.asarray((input_torques if several else input_torque)(mech, motion), dtype=float)


def compare(fm: FileModel, fc: FileCheck, mech: Mechanism) -> CompilerComparison:
    """The engine's motion of `mech` at the file check's input angles against `fc` (for
    several inputs, every input's angle at the check's times)."""
    several = len(mech.inputs) > 1
    if mech.drive is not None:  # along the trajectory, from its start
        from compiler.kinematics.trajectory import follow

        motion = follow(mech, mech.drive.start + np.asarray(fc.t)).motion
    else:
        motion = solve(mech, drive.times_to_inputs(mech, fc.t) if several else fc.angle)
    q_file = fc.closed.q
    # joint coordinates, by name (revolute differences wrapped to (-pi, pi])
    joint_diff = 0.0
    for name, st in joint_states(mech, motion).items():
        joint = fm.plant.GetJointByName(name, fm.instance)
        d = q_file[:, joint.position_start()] - st.q
        if joint.type_name() == "revolute":
            d = np.angle(np.exp(1j * d))
        joint_diff = max(joint_diff, float(np.max(np.abs(d))))
    # body points: Drake at the file-closed q against the engine
    bodies = []
    ref = []
    for b in mech.moving_bodies:
        pts = [p for _, p in b.points] or [b.com]
        bodies.append(
            (b.name, np.array([[x for x, _ in pts], [y for _, y in pts], [0.0] * len(pts)]))
        )
        bm = motion[b.name]
        z = np.array([complex(x, y) for x, y in pts])
        ref.append(bm.origin[:, None] + z[None, :] * np.exp(1j * bm.angle)[:, None])
    drake_pts = fm.body_points(q_file, bodies)
    engine = np.concatenate(ref, axis=1)
    point_diff = float(np.max(np.abs(drake_pts[:, :, 0] + 1j * drake_pts[:, :, 1] - engine)))
    point_diff = max(point_diff, float(np.max(np.abs(drake_pts[:, :, 2]))))
    kin = inertial(mech, motion)
    lin = fc.momentum
    dl = float(np.max(np.abs(lin[:, 0] + 1j * lin[:, 1] - kin.momentum)))
    dl = max(dl, float(np.max(np.abs(lin[:, 2]))))
    dh = float(np.max(np.abs(fc.angular_momentum[:, 2] - kin.angular_momentum)))
    dh = max(dh, float(np.max(np.abs(fc.angular_momentum[:, :2]))))
    lin_scale, ang_scale = gross_momentum(mech, motion)
    return CompilerComparison(
        model=fc.model,
        point_difference=point_diff,
        joint_difference=joint_diff,
        momentum_difference=dl,
        angular_momentum_difference=dh,
        momentum_scale=lin_scale,
        angular_momentum_scale=ang_scale,
        length_scale=fc.size,
        kinematic_torque=_kinematic_torque(mech, motion, fc.t, several),
    )
