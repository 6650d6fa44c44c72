"""What every Assur group module provides (groups/rrr.py, groups/rrp.py, groups/rpr.py).

A group is solved from bodies already known: `KnownPoint(joint, body)` gives the world
position, velocity and acceleration of the joint's point on a known body. Each module
exports a `KIND: GroupKind` with
- `solve`: the motion of the group's two bodies, the coordinate of its prismatic joint if
  it has one, and its conditioning (|sin| of the angle between the two directions of the
  differentiated closure: 0 at a singular configuration); AssemblyFailure where it cannot
  close;
- `closure`: the residual of the group's three joints along a solved motion (m);
- `cannot_close` and `singular`: the design messages, given where (input values) it fails.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from compiler.ir.mechanism import Dyad, Mechanism
from compiler.kinematics.motion import BodyMotion, C, Motion, R, vec

KnownPoint = Callable[[str, str], tuple[C, C, C]]


@dataclass(frozen=True)
class GroupMotion:
    bodies: dict[str, BodyMotion]
    slider: dict[str, tuple[R, R, R]]
    conditioning: R


@dataclass(frozen=True)
class GroupKind:
    solve: Callable[[Mechanism, Dyad, KnownPoint, R], GroupMotion]
    cannot_close: Callable[[Mechanism, Dyad, str], str]
    singular: Callable[[Mechanism, Dyad, str], str]

    def closure(self, mech: Mechanism, d: Dyad, motion: Motion) -> R:
        """Largest gap of the group's joints per sample (m): pins apart, a slider's point
        off its guide line, or a slider's angle off its guide's (times the slider's reach)."""
        gaps = [joint_gap(mech, motion, j) for j in (d.joint_link, d.middle, d.joint_other)]
        return np.max(np.stack(gaps), axis=0)


def length(mech: Mechanism, body: str, j1: str, j2: str) -> float:
    b = mech.body(body)
    return abs(
        vec(b.point(mech.joint(j2).point_on(body))) - vec(b.point(mech.joint(j1).point_on(body)))
    )


def joint_gap(mech: Mechanism, motion: Motion, joint: str) -> R:
    """How far joint `joint` is from being satisfied along `motion` (m). Revolute: the
    distance between its two points. Prismatic: the distance of body_b's point from the
    guide line plus the angle error (body_b's angle minus body_a's minus the axis angle)
    times the distance along the guide."""
    j = mech.joint(joint)
    ma, mb = motion[j.body_a], motion[j.body_b]
    pa = ma.point(vec(mech.body(j.body_a).point(j.point_a)))[0]
    pb = mb.point(vec(mech.body(j.body_b).point(j.point_b)))[0]
    if j.kind == "revolute":
        return np.abs(pb - pa)
    u = np.exp(1j * (ma.angle + j.axis_angle))
    rel = (pb - pa) * np.conj(u)
    err = np.angle(np.exp(1j * (mb.angle - ma.angle - j.axis_angle)))
    return np.abs(np.imag(rel)) + np.abs(err) * np.abs(rel)
