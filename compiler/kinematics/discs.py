"""Counter-rotation discs along a solved motion: each turns relative to its carrier by
`ratio` times its drive (a joint's relative angle, body_b minus body_a, or another disc's
angle to its own carrier); its absolute angle is the carrier's plus that."""

from __future__ import annotations

from dataclasses import dataclass

from compiler.ir.mechanism import CounterRotation, Mechanism
from compiler.kinematics.motion import Motion, R


@dataclass(frozen=True)
class DiscMotion:
    angle: R  # absolute (rad), up to a constant
    omega: R
    alpha: R


def _relative(mech: Mechanism, motion: Motion, d: CounterRotation) -> tuple[R, R, R]:
    """Angle, rate and acceleration of the disc relative to its carrier."""
    if d.drive_joint is not None:
        j = mech.joint(d.drive_joint)
        a, b = motion[j.body_a], motion[j.body_b]
        rel = (b.angle - a.angle, b.omega - a.omega, b.alpha - a.alpha)
    else:
        assert d.drive_disc is not None
        rel = _relative(mech, motion, mech.counter_rotation(d.drive_disc))
    return rel[0] * d.ratio, rel[1] * d.ratio, rel[2] * d.ratio


def disc_motion(mech: Mechanism, motion: Motion) -> dict[str, DiscMotion]:
    out: dict[str, DiscMotion] = {}
    for d in mech.counter_rotations:
        c = motion[d.carrier]
        ra, rw, rl = _relative(mech, motion, d)
        out[d.name] = DiscMotion(c.angle + ra, c.omega + rw, c.alpha + rl)
    return out
