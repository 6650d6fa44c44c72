"""Vectorised kinematics of planar closed chains (the shared engine).

- `engine.solve`: the one entry, mechanism + drive samples -> `Motion`;
- `groups/`: one module per Assur group kind (its closed-form solve and conditioning);
- `motion`: `Motion`, `BodyMotion`, `AssemblyFailure` and the planar helpers;

Everything downstream (synthesis, sweeps, emitters, Drake verification) takes its motion
from `solve`. The inertial quantities along a motion (momenta, shaking force and moment,
input torques) are the momentum model's: compiler/model/dynamics.py.
"""

from compiler.kinematics.engine import solve
from compiler.kinematics.motion import AssemblyFailure, BodyMotion, C, Motion, R

__all__ = [
    "C",
    "R",
    "AssemblyFailure",
    "BodyMotion",
    "Motion",
    "solve",
]
