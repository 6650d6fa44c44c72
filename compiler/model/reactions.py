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

from compiler.ir.mechanism import GROUND, Mechanism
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


def reactions(mech: Mechanism, motion: Motion) -> Reactions:
    n = motion.theta.shape[0]
    bodies = [b.name for b in mech.moving_bodies] + [d.name for d in mech.counter_rotations]
    row = {b: 3 * i for i, b in enumerate(bodies)}
    dms = disc_motion(mech, motion)
    # rigid-body data per body: total mass, world centre of mass, its acceleration,
    # inertia about it, angular acceleration
    mass: dict[str, float] = {}
    com: dict[str, C] = {}
    acc: dict[str, C] = {}
    inertia: dict[str, float] = {}
    alpha: dict[str, R] = {}
    for b in mech.moving_bodies:
        items = [(complex(*b.com), b.mass, b.inertia)] + [
            (complex(*c.position), c.mass, c.inertia) for c in b.counterweights
        ]
        m = sum(i[1] for i in items)
        g = sum(i[0] * i[1] for i in items) / m
        inertia[b.name] = sum(i[2] + i[1] * abs(i[0] - g) ** 2 for i in items)
        mass[b.name] = m
        com[b.name], _, acc[b.name] = motion[b.name].point(g)
        alpha[b.name] = motion[b.name].alpha
    for d in mech.counter_rotations:
        mass[d.name], inertia[d.name] = d.mass, d.inertia
        com[d.name], _, acc[d.name] = motion[d.carrier].point(complex(*d.position))
        alpha[d.name] = dms[d.name].alpha

    cols: list[tuple[str, str]] = []  # (kind, name)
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
    size = len(cols)
    if size != 3 * len(bodies):
        raise ValueError(f"{mech.name}: {size} unknowns for {3 * len(bodies)} equations")
    a = np.zeros((n, 3 * len(bodies), size))
    rhs = np.zeros((n, 3 * len(bodies)))

    def apply_force(body: str, col: int, at: C, unit: Any) -> None:
        """Unknown `col` times the world force `unit` applied to `body` at point `at`."""
        if body == GROUND:
            return
        r = row[body]
        a[:, r, col] += np.real(unit)
        a[:, r + 1, col] += np.imag(unit)
        a[:, r + 2, col] += _cross(at - com[body], unit * np.ones(n))

    def apply_torque(body: str, col: int, k: float) -> None:
        if body != GROUND:
            a[:, row[body] + 2, col] += k

    index = {c: i for i, c in enumerate(cols)}
    for j in mech.joints:
        on_b = mech.body(j.body_b).point(j.point_b)
        at = (
            motion[j.body_b].point(complex(*on_b))[0]
            if j.body_b != GROUND
            else np.full(n, complex(*on_b))
        )
        if j.kind == "revolute":
            for k, unit in (("fx", 1.0 + 0j), ("fy", 1j)):
                apply_force(j.body_b, index[(k, j.name)], at, unit)
                apply_force(j.body_a, index[(k, j.name)], at, -unit)
        else:
            normal = 1j * np.exp(1j * (motion[j.body_a].angle + j.axis_angle))
            apply_force(j.body_b, index[("fn", j.name)], at, normal)
            apply_force(j.body_a, index[("fn", j.name)], at, -normal)
            apply_torque(j.body_b, index[("mc", j.name)], 1.0)
            apply_torque(j.body_a, index[("mc", j.name)], -1.0)
    for d in mech.counter_rotations:
        ax = d.name + "__axle"
        for k, unit in (("fx", 1.0 + 0j), ("fy", 1j)):
            apply_force(d.name, index[(k, ax)], com[d.name], unit)
            apply_force(d.carrier, index[(k, ax)], com[d.name], -unit)
        col = index[("lam", d.name)]
        apply_torque(d.name, col, 1.0)
        apply_torque(d.carrier, col, -1.0)
        if d.drive_joint is not None:
            dj = mech.joint(d.drive_joint)
            apply_torque(dj.body_b, col, -d.ratio)
            apply_torque(dj.body_a, col, d.ratio)
        else:
            assert d.drive_disc is not None
            apply_torque(d.drive_disc, col, -d.ratio)
            apply_torque(mech.counter_rotation(d.drive_disc).carrier, col, d.ratio)
    apply_torque(mech.input.body, index[("tau", mech.input.joint)], 1.0)
    for name in bodies:
        r = row[name]
        rhs[:, r] = mass[name] * np.real(acc[name])
        rhs[:, r + 1] = mass[name] * np.imag(acc[name])
        rhs[:, r + 2] = inertia[name] * alpha[name]
    x = np.linalg.solve(a, rhs[..., None])[..., 0]
    force: dict[str, C] = {}
    couple: dict[str, R] = {}
    for j in mech.joints:
        if j.kind == "revolute":
            force[j.name] = x[:, index[("fx", j.name)]] + 1j * x[:, index[("fy", j.name)]]
        else:
            normal = 1j * np.exp(1j * (motion[j.body_a].angle + j.axis_angle))
            force[j.name] = x[:, index[("fn", j.name)]] * normal
            couple[j.name] = x[:, index[("mc", j.name)]]
    for d in mech.counter_rotations:
        ax = d.name + "__axle"
        force[ax] = x[:, index[("fx", ax)]] + 1j * x[:, index[("fy", ax)]]
    gear = {d.name: x[:, index[("lam", d.name)]] for d in mech.counter_rotations}
    return Reactions(motion.theta, force, couple, gear, x[:, index[("tau", mech.input.joint)]])
