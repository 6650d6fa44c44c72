"""Joint reactions of a planar mechanism along a solved motion: vectorised inverse
dynamics, Newton-Euler per body and one linear solve per sample (numpy, no Drake).

Every moving body (with its counterweights, as one rigid body about its total centre of
mass) and every counter-rotation disc gives three equations: sum F = M a_G and
sum (moment about G) = I_G alpha. The unknowns are
- per revolute joint the force F_j (x, y) that body_a applies to body_b at the joint
  (body_b applies -F_j to body_a); a disc's axle is a revolute joint to its carrier;
- per prismatic joint the force normal to the guide that the guide body applies to the
  slider at its joint point, and the couple it applies;
- per disc the torque lambda of its gear coupling omega_d - omega_carrier = ratio *
  (drive's relative rate): by virtual power +lambda on the disc, -lambda on its carrier,
  -ratio lambda on the drive's second body and +ratio lambda on its first (on the
  driving disc and its carrier for a gear train). The mesh is an ideal torque coupling:
  the tooth force of a real gear pair depends on the pitch radii, which are not modelled;
- the input torque tau on the input link (-tau on the ground).
No gravity. For a mobility-one mechanism the system is square and regular away from
singular configurations.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from compiler.ir.mechanism import GROUND, Joint, Mechanism
from compiler.kinematics import C, Motion, R
from compiler.kinematics.discs import disc_motion


@dataclass(frozen=True)
class Reactions:
    theta: R
    force: dict[str, C]  # joint -> complex force body_a applies to body_b (world), per sample
    couple: dict[str, R]  # prismatic joint -> couple on the slider (N m)
    gear_torque: dict[str, R]  # disc -> lambda (N m)
    input_torque: R

    def peak(self) -> tuple[str, float]:
        """(joint, peak |force|) over the joints and samples."""
        best = max(self.force, key=lambda j: float(np.max(np.abs(self.force[j]))))
        return best, float(np.max(np.abs(self.force[best])))


def _cross(r: C, f: C) -> R:
    """z-component of r x f for complex planar vectors."""
    return np.imag(np.conj(r) * f)


@dataclass(frozen=True)
class _Inertial:
    """Rigid-body data per body (a body with its counterweights, or a disc): total mass,
    world centre of mass and its acceleration, inertia about it, angular acceleration."""

    mass: dict[str, float]
    com: dict[str, C]
    acc: dict[str, C]
    inertia: dict[str, float]
    alpha: dict[str, R]


def _inertial(mech: Mechanism, motion: Motion) -> _Inertial:
    out = _Inertial({}, {}, {}, {}, {})
    dms = disc_motion(mech, motion)
    for b in mech.moving_bodies:
        items = [(complex(*b.com), b.mass, b.inertia)] + [
            (complex(*c.position), c.mass, c.inertia) for c in b.counterweights
        ]
        m = sum(i[1] for i in items)
        g = sum(i[0] * i[1] for i in items) / m
        out.inertia[b.name] = sum(i[2] + i[1] * abs(i[0] - g) ** 2 for i in items)
        out.mass[b.name] = m
        out.com[b.name], _, out.acc[b.name] = motion[b.name].point(g)
        out.alpha[b.name] = motion[b.name].alpha
    for d in mech.counter_rotations:
        out.mass[d.name], out.inertia[d.name] = d.mass, d.inertia
        out.com[d.name], _, out.acc[d.name] = motion[d.carrier].point(complex(*d.position))
        out.alpha[d.name] = dms[d.name].alpha
    return out


def _columns(mech: Mechanism) -> list[tuple[str, str]]:
    """The unknowns, (kind, name): per joint two (revolute fx, fy; prismatic normal force
    and couple), per disc its axle force and gear torque, and the input torque."""
    cols: list[tuple[str, str]] = []
    for j in mech.joints:
        cols += (
            [("fx", j.name), ("fy", j.name)]
            if j.kind == "revolute"
            else [
                ("fn", j.name),
                ("mc", j.name),
            ]
        )
    for d in mech.counter_rotations:
        cols += [("fx", d.name + "__axle"), ("fy", d.name + "__axle"), ("lam", d.name)]
    cols.append(("tau", mech.input.joint))
    return cols


class _System:
    """The Newton-Euler equations, three rows per body, one column per unknown, stacked
    over the samples."""

    def __init__(self, n: int, bodies: list[str], cols: list[tuple[str, str]], com: dict[str, C]):
        self.n = n
        self.row = {b: 3 * i for i, b in enumerate(bodies)}
        self.index = {c: i for i, c in enumerate(cols)}
        self.com = com
        self.a = np.zeros((n, 3 * len(bodies), len(cols)))

    def force(self, body: str, col: tuple[str, str], at: C, unit: Any) -> None:
        """Unknown `col` times the world force `unit` applied to `body` at point `at`."""
        if body == GROUND:
            return
        r, c = self.row[body], self.index[col]
        self.a[:, r, c] += np.real(unit)
        self.a[:, r + 1, c] += np.imag(unit)
        self.a[:, r + 2, c] += _cross(at - self.com[body], unit * np.ones(self.n))

    def torque(self, body: str, col: tuple[str, str], k: float) -> None:
        if body != GROUND:
            self.a[:, self.row[body] + 2, self.index[col]] += k


def _normal(motion: Motion, j: Joint) -> C:
    """The world unit normal of a prismatic joint's guide (on body_a)."""
    return 1j * np.exp(1j * (motion[j.body_a].angle + j.axis_angle))


def _joint_columns(sys_: _System, mech: Mechanism, motion: Motion) -> None:
    n = sys_.n
    for j in mech.joints:
        on_b = mech.body(j.body_b).point(j.point_b)
        at = (
            motion[j.body_b].point(complex(*on_b))[0]
            if j.body_b != GROUND
            else np.full(n, complex(*on_b))
        )
        if j.kind == "revolute":
            for k, unit in (("fx", 1.0 + 0j), ("fy", 1j)):
                sys_.force(j.body_b, (k, j.name), at, unit)
                sys_.force(j.body_a, (k, j.name), at, -unit)
        else:
            normal = _normal(motion, j)
            sys_.force(j.body_b, ("fn", j.name), at, normal)
            sys_.force(j.body_a, ("fn", j.name), at, -normal)
            sys_.torque(j.body_b, ("mc", j.name), 1.0)
            sys_.torque(j.body_a, ("mc", j.name), -1.0)


def _disc_columns(sys_: _System, mech: Mechanism) -> None:
    for d in mech.counter_rotations:
        ax = d.name + "__axle"
        for k, unit in (("fx", 1.0 + 0j), ("fy", 1j)):
            sys_.force(d.name, (k, ax), sys_.com[d.name], unit)
            sys_.force(d.carrier, (k, ax), sys_.com[d.name], -unit)
        col = ("lam", d.name)
        sys_.torque(d.name, col, 1.0)
        sys_.torque(d.carrier, col, -1.0)
        if d.drive_joint is not None:
            dj = mech.joint(d.drive_joint)
            sys_.torque(dj.body_b, col, -d.ratio)
            sys_.torque(dj.body_a, col, d.ratio)
        else:
            assert d.drive_disc is not None
            sys_.torque(d.drive_disc, col, -d.ratio)
            sys_.torque(mech.counter_rotation(d.drive_disc).carrier, col, d.ratio)


def reactions(mech: Mechanism, motion: Motion) -> Reactions:
    n = motion.theta.shape[0]
    bodies = [b.name for b in mech.moving_bodies] + [d.name for d in mech.counter_rotations]
    data = _inertial(mech, motion)
    cols = _columns(mech)
    if len(cols) != 3 * len(bodies):
        raise ValueError(f"{mech.name}: {len(cols)} unknowns for {3 * len(bodies)} equations")
    sys_ = _System(n, bodies, cols, data.com)
    _joint_columns(sys_, mech, motion)
    _disc_columns(sys_, mech)
    sys_.torque(mech.input.body, ("tau", mech.input.joint), 1.0)
    rhs = np.zeros((n, 3 * len(bodies)))
    for name in bodies:
        r = sys_.row[name]
        rhs[:, r] = data.mass[name] * np.real(data.acc[name])
        rhs[:, r + 1] = data.mass[name] * np.imag(data.acc[name])
        rhs[:, r + 2] = data.inertia[name] * data.alpha[name]
    x = np.linalg.solve(sys_.a, rhs[..., None])[..., 0]
    return _read(mech, motion, x, sys_.index)


def _read(mech: Mechanism, motion: Motion, x: R, index: dict[tuple[str, str], int]) -> Reactions:
    """The solved unknowns as forces per joint and axle, couples, gear and input torques."""
    force: dict[str, C] = {}
    couple: dict[str, R] = {}
    for j in mech.joints:
        if j.kind == "revolute":
            force[j.name] = x[:, index[("fx", j.name)]] + 1j * x[:, index[("fy", j.name)]]
        else:
            force[j.name] = x[:, index[("fn", j.name)]] * _normal(motion, j)
            couple[j.name] = x[:, index[("mc", j.name)]]
    for d in mech.counter_rotations:
        ax = d.name + "__axle"
        force[ax] = x[:, index[("fx", ax)]] + 1j * x[:, index[("fy", ax)]]
    gear = {d.name: x[:, index[("lam", d.name)]] for d in mech.counter_rotations}
    return Reactions(motion.theta, force, couple, gear, x[:, index[("tau", mech.input.joint)]])
