"""What every Assur group module provides (groups/rrr.py, groups/rrp.py, groups/rpr.py).

A group is solved from bodies already known: `KnownPoint(joint, body)` gives the world
position, velocity and acceleration of the joint's point on a known body. A group's
`solve` returns the motion of its two bodies, the coordinate of its prismatic joint if it
has one, and its conditioning (|sin| of the angle between the two directions of the
differentiated closure: 0 at a singular configuration). It raises AssemblyFailure where
it cannot close.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from compiler.kinematics.motion import BodyMotion, C, R

KnownPoint = Callable[[str, str], tuple[C, C, C]]


@dataclass(frozen=True)
class GroupMotion:
    bodies: dict[str, BodyMotion]
    slider: dict[str, tuple[R, R, R]]
    conditioning: R
