"""Inverse kinematics: the input values that put an output body at a prescribed pose (or
one of its points at a prescribed position), sample by sample along a trajectory.

Two routes, both on the closed-form solve of each Assur group:
- *closed form*: a full pose of the output body is prescribed and the other bodies
  decompose into groups from the ground and the output body (the legs of a parallel robot
  are RPR groups between base and platform). The groups give every body; the inputs are
  read off their joints. Velocities and accelerations come with them.
- *Newton*: otherwise (a point target, as the output point of a five-bar), Newton's
  method on the forward kinematics, the inputs as unknowns: the residual is target minus
  output, the Jacobian's column k the output's velocity with input k at unit speed and
  the others still (exact, from the groups' differentiated closures); each sample starts
  from the previous ones (continuation), so the branch stays the same along the path.

A target that cannot be reached (a group cannot close, Newton does not converge) or a
singular configuration (a group's conditioning, or the Jacobian's smallest to largest
singular value, below SINGULAR) raises InverseFailure naming the pose and the time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from compiler.ir.mechanism import GROUND, Dyad, Mechanism
from compiler.kinematics.decompose import find_groups
from compiler.kinematics.engine import solve, solve_groups
from compiler.kinematics.motion import AssemblyFailure, C, Motion, R, fixed, pinned

SINGULAR = 1e-6
MAX_ITERATIONS = 30
TOLERANCE = 1e-13  # relative to the mechanism's size


@dataclass(frozen=True)
class Target:
    """Point `point` (body frame) of `body` at `position` at times `t`; with `angle`, the
    body's angle too (a pose). Derivatives default to zero (a pose held still)."""

    body: str
    t: R
    position: C
    angle: R | None = None
    point: complex = 0j
    velocity: C | None = None
    acceleration: C | None = None
    omega: R | None = None
    alpha: R | None = None

    def describe(self, i: int) -> str:
        z = complex(self.position[i])
        where = f"point ({self.point.real:.6g}, {self.point.imag:.6g}) m of {self.body}"
        pose = f"{where} at ({z.real:.6g}, {z.imag:.6g}) m"
        if self.angle is not None:
            pose += f", angle {math.degrees(float(self.angle[i])):.6g} deg"
        return f"the pose at t = {float(self.t[i]):.6g} s (sample {i}: {pose})"


class InverseFailure(Exception):
    def __init__(self, message: str, sample: int, time: float):
        self.sample = sample
        self.time = time
        super().__init__(message)


@dataclass(frozen=True)
class InverseSolution:
    q: R  # (n, m) input values, in the order of Mechanism.inputs
    qd: R
    qdd: R
    motion: Motion
    route: str  # "closed form" or "Newton"
    iterations: int  # most Newton iterations at one sample (0 in closed form)


def _zeros(x: R | None, n: int, dtype: type = float) -> R:
    return np.zeros(n, dtype=dtype) if x is None else np.asarray(x)


def inverse(mech: Mechanism, target: Target, guess: R | None = None) -> InverseSolution:
    """The inputs along `target` (closed form if the pose decomposes the mechanism, Newton
    on the forward kinematics otherwise). `guess`: the inputs near the first sample
    (default: the inputs' initial values)."""
    if target.angle is not None:
        dyads, problems = find_groups(mech, {GROUND, target.body}, set(), "the output body")
        if not problems:
            return closed_form(mech, target, tuple(dyads))
    with np.errstate(divide="ignore", invalid="ignore"):
        return _newton(mech, target, guess)


def closed_form(
    mech: Mechanism, target: Target, dyads: tuple[Dyad, ...], check: bool = True
) -> InverseSolution:
    """The groups `dyads` (solved from the ground and the target body, in order) along the
    target pose; InverseFailure where one cannot close or (`check`) is singular."""
    n = target.t.shape[0]
    ang = np.asarray(target.angle, float)
    out = pinned(
        (
            np.asarray(target.position, complex),
            _zeros(target.velocity, n, complex),
            _zeros(target.acceleration, n, complex),
        ),
        target.point,
        ang,
        _zeros(target.omega, n),
        _zeros(target.alpha, n),
    )
    try:
        with np.errstate(divide="ignore", invalid="ignore"):
            motion = solve_groups(mech, dyads, {GROUND: fixed(n), target.body: out}, target.t, {})
    except AssemblyFailure as e:
        i = int(np.argmax(e.bad))
        d = e.dyad
        raise InverseFailure(
            f"{target.describe(i)} is unreachable: the {d.kind} group closed at joint "
            f"{d.middle} (bodies {d.link}, {d.other}) cannot close there "
            f"({int(e.bad.sum())} of {n} samples)",
            i,
            float(target.t[i]),
        ) from None
    for d in dyads if check else ():
        c = motion.conditioning[d.middle]
        i = int(np.argmin(c))
        if not c[i] >= SINGULAR:
            raise InverseFailure(
                f"{target.describe(i)} is singular: the {d.kind} group closed at joint "
                f"{d.middle} (bodies {d.link}, {d.other}) has conditioning {c[i]:.3g} "
                f"< {SINGULAR:g}",
                i,
                float(target.t[i]),
            )
    cols = [_joint_coordinate(mech, motion, k) for k in range(len(mech.inputs))]
    q, qd, qdd = (np.stack([c[j] for c in cols], axis=1) for j in range(3))
    inputs = {im.joint: cols[k] for k, im in enumerate(mech.inputs)}
    motion = Motion(q, motion.bodies, motion.slider, motion.conditioning, inputs)
    return InverseSolution(q, qd, qdd, motion, "closed form", 0)


def _joint_coordinate(mech: Mechanism, motion: Motion, k: int) -> tuple[R, R, R]:
    im = mech.inputs[k]
    j = mech.joint(im.joint)
    if j.kind == "prismatic":
        return motion.slider[j.name]
    a, b = motion[j.body_a], motion[j.body_b]
    sign = 1.0 if im.body == j.body_b else -1.0
    q = np.unwrap(sign * (b.angle - a.angle))
    q = q + 2 * math.pi * round((im.angle0 - q[0]) / (2 * math.pi))
    return q, sign * (b.omega - a.omega), sign * (b.alpha - a.alpha)


def _output(mech: Mechanism, target: Target, mo: Motion) -> tuple[C, C, C, R, R, R]:
    bm = mo[target.body]
    x, v, a = bm.point(target.point)
    return x, v, a, bm.angle, bm.omega, bm.alpha


def _newton(mech: Mechanism, target: Target, guess: R | None) -> InverseSolution:
    """Newton on the inputs, sample by sample (each started from the last two solutions),
    then the input velocities and accelerations from the output's."""
    m = len(mech.inputs)
    pose = target.angle is not None
    neq = 3 if pose else 2
    if neq != m:
        kind = "pose (3 coordinates)" if pose else "point (2 coordinates)"
        raise InverseFailure(
            f"{target.describe(0)}: a target {kind} does not fix the {m} inputs "
            f"({', '.join(mech.input_joints)}) of {mech.name}",
            0,
            float(target.t[0]),
        )
    size = max(abs(complex(z)) for b in mech.bodies for _, p in b.points for z in [complex(*p)])
    tol = TOLERANCE * max(size, 1.0)
    n = target.t.shape[0]
    q_all = np.zeros((n, m))
    jac = np.zeros((n, neq, m))
    most = 0
    res = _Residual(mech, target, np.eye(m))
    q = np.array(
        [im.angle0 for im in mech.inputs] if guess is None else guess, dtype=float
    ).reshape(m)
    for i in range(n):
        if i >= 2:
            q = 2 * q_all[i - 1] - q_all[i - 2]
        elif i == 1:
            q = q_all[0].copy()
        try:
            r, J = res(q, i)
        except AssemblyFailure:
            if i == 0:
                raise _unreachable(
                    target, i, "the mechanism does not assemble at the guess"
                ) from None
            q = q_all[i - 1].copy()
            r, J = res(q, i)
        q, J, it = _converge(res, i, q, r, J, tol)
        most = max(most, it)
        sv = np.linalg.svd(J, compute_uv=False)
        if not sv[-1] >= SINGULAR * sv[0]:
            raise InverseFailure(
                f"{target.describe(i)} is singular: the Jacobian of the output with respect "
                f"to the inputs has singular values {sv[0]:.3g} and {sv[-1]:.3g} "
                f"(ratio below {SINGULAR:g})",
                i,
                float(target.t[i]),
            )
        q_all[i] = q
        jac[i] = J
    qd, qdd = _rates(mech, target, q_all, jac)
    motion = solve(mech, q_all, omega=qd, alpha=qdd)
    return InverseSolution(q_all, qd, qdd, motion, "Newton", most)


@dataclass(frozen=True)
class _Residual:
    """The output's residual against sample i of the target, and its Jacobian with respect
    to the inputs (the output's velocity under unit input rates)."""

    mech: Mechanism
    target: Target
    eye: R

    def __call__(self, q: R, i: int) -> tuple[R, R]:
        m, target = len(self.mech.inputs), self.target
        mo = solve(self.mech, np.repeat(q[None, :], m, axis=0), omega=self.eye, alpha=0.0)
        x, v, _, ang, om, _ = _output(self.mech, target, mo)
        r = [np.real(x[0] - target.position[i]), np.imag(x[0] - target.position[i])]
        cols = [np.real(v), np.imag(v)]
        if target.angle is not None:
            r.append(math.remainder(float(ang[0] - target.angle[i]), 2 * math.pi))
            cols.append(om)
        return np.array(r), np.stack(cols)


def _converge(res: _Residual, i: int, q: R, r: R, J: R, tol: float) -> tuple[R, R, int]:
    """Newton steps from q until the position (and angle) residual is within tolerance,
    each step halved while the loop cannot close or the residual grows; returns the
    inputs, the Jacobian there and the number of steps."""
    target, mech = res.target, res.mech
    pose = target.angle is not None
    it = 0
    while np.max(np.abs(r[:2])) > tol or (pose and abs(r[2]) > TOLERANCE):
        it += 1
        if it > MAX_ITERATIONS:
            raise _unreachable(
                target,
                i,
                f"Newton on the inputs {', '.join(mech.input_joints)} did not converge in "
                f"{MAX_ITERATIONS} iterations (residual {np.max(np.abs(r)):.3g})",
            )
        step = np.linalg.lstsq(J, -r, rcond=None)[0]
        for _ in range(30):  # backtrack while the loop cannot close or r grows
            try:
                r1, J1 = res(q + step, i)
            except AssemblyFailure:
                step = step / 2
                continue
            if np.linalg.norm(r1) < np.linalg.norm(r) or np.linalg.norm(r1) <= tol:
                break
            step = step / 2
        else:
            raise _unreachable(
                target,
                i,
                f"no Newton step reduces the residual ({np.max(np.abs(r)):.3g}) "
                "without opening a loop",
            )
        q, r, J = q + step, r1, J1
    return q, J, it


def _rates(mech: Mechanism, target: Target, q_all: R, jac: R) -> tuple[R, R]:
    """Input velocities, then accelerations: J qd = output velocity, J qdd = a - a(qdd = 0)."""
    n = target.t.shape[0]
    pose = target.angle is not None
    vel = [
        np.real(_zeros(target.velocity, n, complex)),
        np.imag(_zeros(target.velocity, n, complex)),
    ]
    if pose:
        vel.append(_zeros(target.omega, n))
    qd = np.linalg.solve(jac, np.stack(vel, axis=1)[..., None])[..., 0]
    _, _, a0, _, _, al0 = _output(mech, target, solve(mech, q_all, omega=qd, alpha=0.0))
    acc_t = _zeros(target.acceleration, n, complex) - a0
    acc = [np.real(acc_t), np.imag(acc_t)]
    if pose:
        acc.append(_zeros(target.alpha, n) - al0)
    qdd = np.linalg.solve(jac, np.stack(acc, axis=1)[..., None])[..., 0]
    return qd, qdd


def _unreachable(target: Target, i: int, why: str) -> InverseFailure:
    return InverseFailure(f"{target.describe(i)} is unreachable: {why}", i, float(target.t[i]))
