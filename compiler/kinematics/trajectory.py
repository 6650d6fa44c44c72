"""The motion of a mechanism driven by a prescribed trajectory of an output body
(Mechanism.drive): every body's position, velocity and acceleration along the trajectory,
and the actuated joints' travel, by the closed-form inverse kinematics of its Assur groups
(solved from the ground and the output body, kinematics/inverse.py).

Besides the groups' own conditioning (inverse.SINGULAR), a pose is singular when the
actuated joints no longer fix the output's pose (the lines of three actuated prismatic legs
meeting at one point): `pose_conditioning` measures it as |det| of the matrix J whose row k holds
the rate of actuated joint k per unit output twist (vx, vy, omega L), L the output body's
size, each row scaled to unit length (so joints of either kind compare): 1 when the rows
are orthogonal, 0 at a singular pose. `pose_conditioning` returns it signed (det changes
sign where the motion crosses a singular pose between two samples).
"""

from __future__ import annotations

import math

import numpy as np

from compiler.ir.mechanism import Mechanism
from compiler.ir.pose_drive import PoseDrive
from compiler.kinematics.inverse import InverseSolution, Target, closed_form
from compiler.kinematics.motion import Motion, R, vec

SINGULAR_POSE = 1e-3  # |det| of the row-normalised actuation matrix below this: singular


def _drive(mech: Mechanism) -> PoseDrive:
    if mech.drive is None:
        raise ValueError(f"{mech.name} has no pose drive")
    return mech.drive


def reference_point(mech: Mechanism) -> complex:
    d = _drive(mech)
    return 0j if d.point is None else vec(mech.body(d.body).point(d.point))


def target(mech: Mechanism, t: R | None = None) -> Target:
    """The drive's prescribed pose at times `t` (default: its check samples)."""
    d = _drive(mech)
    p = d.at(d.times() if t is None else np.asarray(t, dtype=float))
    return Target(
        d.body,
        p.t,
        p.position,
        angle=p.angle,
        point=reference_point(mech),
        velocity=p.velocity,
        acceleration=p.acceleration,
        omega=p.omega,
        alpha=p.alpha,
    )


def follow(mech: Mechanism, t: R | None = None) -> InverseSolution:
    """The motion along the drive at times `t` (default: its check samples), from the
    mechanism's dyads (the topology pass's decomposition). InverseFailure (naming the
    pose and its time) where a group cannot close or is singular."""
    return closed_form(mech, target(mech, t), mech.dyads)


def drive_motion(mech: Mechanism, n: int) -> Motion:
    """The motion over the mechanism's drive at `n` samples: the inputs' period (one turn
    of a single crank; kinematics/drive.py), or the prescribed trajectory (n evenly spaced
    times, both ends)."""
    if mech.drive is None:
        from compiler.kinematics.drive import cycle
        from compiler.kinematics.engine import solve

        return solve(mech, cycle(mech, n))
    return follow(mech, mech.drive.times(n)).motion


def initial_motion(mech: Mechanism) -> Motion:
    """The motion at t = 0 of the drive: the inputs at their initial values, or the
    trajectory's start (one sample)."""
    if mech.drive is None:
        from compiler.kinematics.drive import initial
        from compiler.kinematics.engine import solve

        return solve(mech, initial(mech))
    return follow(mech, np.array([mech.drive.start])).motion


def joint_coordinate(mech: Mechanism, motion: Motion, joint: str) -> tuple[R, R, R]:
    """A joint's coordinate, rate and acceleration along `motion`: a prismatic joint's
    travel (body_b's point along the guide from body_a's point), a revolute joint's
    relative angle (body_b's minus body_a's, continuous, starting in [-pi, pi))."""
    j = mech.joint(joint)
    if j.kind == "prismatic":
        return motion.slider[joint]
    a, b = motion[j.body_a], motion[j.body_b]
    q = np.unwrap(b.angle - a.angle)
    q = q - 2 * math.pi * np.floor((q[0] + math.pi) / (2 * math.pi))
    return q, b.omega - a.omega, b.alpha - a.alpha


def range_violation(mech: Mechanism, motion: Motion) -> tuple[int, str, float] | None:
    """(sample, joint, coordinate) of the first sample where a joint leaves its range
    (joints in mechanism order at the same sample), None if none does."""
    first: tuple[int, str, float] | None = None
    for j in mech.joints:
        if j.range is None:
            continue
        q = joint_coordinate(mech, motion, j.name)[0]
        out = np.flatnonzero((q < j.range[0]) | (q > j.range[1]))
        if out.size and (first is None or int(out[0]) < first[0]):
            first = (int(out[0]), j.name, float(q[out[0]]))
    return first


def output_size(mech: Mechanism) -> float:
    """L: the largest distance of the output body's points from its reference point."""
    d = _drive(mech)
    p0 = reference_point(mech)
    size = max((abs(vec(p) - p0) for _, p in mech.body(d.body).points), default=0.0)
    return size if size > 0 else 1.0


def unit_twists(mech: Mechanism, t: R | None = None) -> list[InverseSolution]:
    """The velocity solutions at the drive's poses at times `t` with the output moving at
    unit twist (vx = 1 m/s; vy = 1 m/s; omega = 1/L rad/s), the others still, no
    acceleration: the partial velocities of every body and joint (the motion's velocities
    are linear in the output twist)."""
    return twists_at(mech, target(mech, t))


def twists_at(mech: Mechanism, base: Target, check: bool = False) -> list[InverseSolution]:
    """`unit_twists` at the poses of `base` (its velocities ignored)."""
    n = base.t.shape[0]
    size = output_size(mech)
    out = []
    for v, w in ((1.0 + 0j, 0.0), (1j, 0.0), (0j, 1.0 / size)):
        unit = Target(
            base.body,
            base.t,
            base.position,
            angle=base.angle,
            point=base.point,
            velocity=np.full(n, v, dtype=complex),
            omega=np.full(n, w),
        )
        out.append(closed_form(mech, unit, mech.dyads, check=check))
    return out


def actuation_matrix(mech: Mechanism, t: R | None = None) -> R:
    """J (n, m, 3): the actuated joints' rates per unit output twist (vx, vy, omega L) at
    the drive's poses at times `t`, each row scaled to unit length."""
    jac = np.stack([sol.qd for sol in unit_twists(mech, t)], axis=-1)
    norm = np.linalg.norm(jac, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray(jac / norm)


def pose_conditioning(mech: Mechanism, t: R | None = None) -> R:
    """Signed det of `actuation_matrix` at each pose (0: singular)."""
    jac = actuation_matrix(mech, t)
    if jac.shape[1] != jac.shape[2]:
        raise ValueError(f"{mech.name}: {jac.shape[1]} actuated joints for a pose of 3")
    return np.asarray(np.linalg.det(jac))


def singular_sample(det: R) -> tuple[int, int | None] | None:
    """The first singular sample: (i, None) where |det| < SINGULAR_POSE, or (i, k) where
    det changes sign between samples k and k + 1 (a singular pose crossed between them; i
    the one of the smaller |det|); None if there is none."""
    bad = np.flatnonzero(~(np.abs(det) >= SINGULAR_POSE))
    flips = np.flatnonzero(np.sign(det[:-1]) * np.sign(det[1:]) < 0)
    found: list[tuple[int, int | None]] = [(int(i), None) for i in bad[:1]]
    for k in flips[:1]:
        found.append((int(k) if abs(det[k]) <= abs(det[k + 1]) else int(k) + 1, int(k)))
    return min(found, key=lambda f: f[0]) if found else None
