"""Vectorised kinematics of planar closed chains (the shared engine).

- `engine.solve`: the one entry, mechanism + drive samples -> `Motion`;
- `groups/`: one module per Assur group kind (its closed-form solve and conditioning);
- `motion`: `Motion`, `BodyMotion`, `AssemblyFailure` and the planar helpers;
- `dynamics`: shaking force and moment, momenta, input torque along a motion.

Everything downstream (synthesis, sweeps, emitters, Drake verification) takes its motion
from `solve`.
"""

from compiler.kinematics.dynamics import Inertial, inertial, input_torque, input_torques
from compiler.kinematics.engine import solve
from compiler.kinematics.motion import AssemblyFailure, BodyMotion, C, Motion, R

__all__ = [
    "C",
    "R",
    "AssemblyFailure",
    "BodyMotion",
    "Inertial",
    "Motion",
    "inertial",
    "input_torque",
    "input_torques",
    "solve",
]
