"""Motion and momentum of counter-rotation discs along a solved motion (numpy).

A disc turns relative to its carrier by `ratio` times its drive: the relative angle of a
joint (body_b minus body_a) or the relative angle of another disc to its own carrier.
Its absolute angle is the carrier's plus that. The kinematics engine solves the links;
this module adds the discs, so that the momentum, shaking force and moment and the input
torque of a design with discs can be evaluated independently of the symbolic synthesis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from compiler.ir.mechanism import CounterRotation, Mechanism
from compiler.kinematics import Inertial, Motion, R, inertial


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


def inertial_with_discs(mech: Mechanism, motion: Motion) -> Inertial:
    """The kinematics engine's `inertial` (links and counterweights) plus every disc: its
    mass at its axle on the carrier, its axial inertia at its own angular velocity."""
    base = inertial(mech, motion)
    f, lin = base.force.copy(), base.momentum.copy()
    mom, ang, ke = base.moment.copy(), base.angular_momentum.copy(), base.kinetic_energy.copy()
    for d in mech.counter_rotations:
        dm = disc_motion(mech, motion)[d.name]
        r, v, a = motion[d.carrier].point(complex(*d.position))
        f += d.mass * a
        lin += d.mass * v
        mom += d.mass * np.imag(np.conj(r) * a) + d.inertia * dm.alpha
        ang += d.mass * np.imag(np.conj(r) * v) + d.inertia * dm.omega
        ke += 0.5 * (d.mass * np.abs(v) ** 2 + d.inertia * dm.omega**2)
    return Inertial(f, mom, lin, ang, ke)


def input_torque_with_discs(mech: Mechanism, motion: Motion) -> R:
    """Input torque without gravity from the power balance tau w_in = dT/dt, discs
    included (the discs' gears are ideal: they store no energy and lose none)."""
    power = np.zeros(motion.theta.shape[0])
    for b in mech.moving_bodies:
        bm = motion[b.name]
        items = [(complex(*b.com), b.mass, b.inertia)] + [
            (complex(*c.position), c.mass, c.inertia) for c in b.counterweights
        ]
        for p, m, inertia in items:
            _, v, a = bm.point(p)
            power += m * np.real(np.conj(v) * a) + inertia * bm.omega * bm.alpha
    dms = disc_motion(mech, motion)
    for d in mech.counter_rotations:
        _, v, a = motion[d.carrier].point(complex(*d.position))
        dm = dms[d.name]
        power += d.mass * np.real(np.conj(v) * a) + d.inertia * dm.omega * dm.alpha
    return power / motion[mech.input.body].omega
