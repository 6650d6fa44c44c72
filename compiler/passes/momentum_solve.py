"""The numeric core of the momentum synthesis: states, stacked conditions, least squares,
rank and residual, and the search for the element that would remove a residual.

Claims -> conditions on the momentum model L = L0 + Y_L x, H = H0 + Y_H x
(compiler/model/momentum.py), at every state (configuration q, velocity qd):
- shaking_force (for every motion): L(q, qd) = 0;
- shaking_moment_any_motion: H(q, qd) = 0;
- shaking_moment_constant_speed (one input): H(q, qd) = c qd, c a further unknown, so
  that dH/dt = c qdd vanishes at constant speed.
Momentum is linear in the velocities, so the conditions hold for every velocity when they
hold for a basis of them: at each configuration, each input at unit speed and the others
still (or, for a prescribed output pose, each unit twist of the output body). The states
are configurations along the drive plus seeded random ones near it; each condition gives
one row per state and component (L_x, L_y, H_z), rows scaled by the mechanism's gross
momentum (`gross_scale`), columns to unit norm; least squares with one refinement step.
The claims are met when the residual vanishes to round-off (RESIDUAL_TOL of the gross
scale); the unknowns are determined when the stacked matrix has full column rank.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from compiler.ir.claims import (
    SHAKING_FORCE,
    SHAKING_MOMENT_ANY_MOTION,
    SHAKING_MOMENT_CONSTANT_SPEED,
)
from compiler.ir.mechanism import CounterRotation, Mechanism
from compiler.kinematics.drive import cycle
from compiler.kinematics.engine import solve
from compiler.kinematics.inverse import Target, inverse
from compiler.kinematics.motion import AssemblyFailure, Motion, R
from compiler.model.momentum import (
    BodyInertia,
    CounterweightMass,
    DiscInertia,
    FirstMoment,
    Regressor,
    Unknown,
    current_values,
    gross_scale,
    regressor,
)

RESIDUAL_TOL = 1e-9  # of the gross momentum: the claims are met to round-off
FORCE_FIRST = 1e6  # the force rows' weight when the residual is reported
NEGLIGIBLE = 1e-9  # a value whose momentum is below this of the gross momentum is zero
RANK_TOL = 1e-9  # singular values below this fraction of the largest: rank deficient
COMPONENTS = ("L_x", "L_y", "H_z")


@dataclass(frozen=True)
class Conditions:
    force: bool  # L = 0
    moment: str | None  # "any": H = 0; "constant": H = c * speed; None: no condition

    @staticmethod
    def of(claims: Sequence[str]) -> Conditions:
        moment = None
        if SHAKING_MOMENT_ANY_MOTION in claims:
            moment = "any"
        elif SHAKING_MOMENT_CONSTANT_SPEED in claims:
            moment = "constant"
        return Conditions(SHAKING_FORCE in claims, moment)

    @property
    def components(self) -> tuple[str, ...]:
        return (("L_x", "L_y") if self.force else ()) + (("H_z",) if self.moment else ())


@dataclass(frozen=True)
class States:
    """A Motion whose samples are the states; `configurations` of them, each with
    `directions` velocity directions; `statement` says where they come from."""

    motion: Motion
    configurations: int
    directions: int
    statement: str


StateSource = Callable[[Mechanism], States]


def drive_states(mech: Mechanism, along: int = 24, near: int = 12, seed: int = 1) -> States:
    """Configurations along the inputs' motion over their period (compiler/kinematics/
    drive.py) and `near` seeded random ones within 0.3 rad of it (those that assemble),
    each with every input at unit speed and the others still."""
    m = len(mech.inputs)
    q = np.asarray(cycle(mech, along), dtype=float).reshape(along, m)
    rng = np.random.default_rng(seed)
    extra = q[rng.integers(0, along, near)] + rng.uniform(-0.3, 0.3, (near, m))
    try:
        _solve_unit(mech, extra, 0)
    except AssemblyFailure as e:
        extra = extra[~np.asarray(e.bad).reshape(-1)]
    qs = np.vstack([q, extra])
    n = qs.shape[0]
    motions = [_solve_unit(mech, qs, k) for k in range(m)]
    motion = _concatenate(motions) if m > 1 else motions[0]
    return States(
        motion,
        n,
        m,
        f"{along} configurations along the drive and {n - along} random ones near it, "
        f"each input at unit speed in turn ({n * m} states)",
    )


def pose_states(mech: Mechanism, along: int = 24, near: int = 12, seed: int = 1) -> States:
    """States of a mechanism driven by a prescribed pose of its output body (Mechanism.
    drive): poses along the trajectory and `near` seeded random ones within 0.2 of the
    output's size and 0.2 rad of it (those the groups can close, away from singular
    poses), each with the output's three unit twists (kinematics/trajectory.py)."""
    from compiler.kinematics.inverse import InverseFailure, closed_form
    from compiler.kinematics.trajectory import output_size, target

    d = mech.drive
    assert d is not None
    base = target(mech, d.times(along))
    size = output_size(mech)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, along, near)
    pos = base.position[idx] + 0.2 * size * (
        rng.uniform(-1, 1, near) + 1j * rng.uniform(-1, 1, near)
    )
    assert base.angle is not None
    ang = base.angle[idx] + 0.2 * rng.uniform(-1, 1, near)
    keep = np.ones(near, dtype=bool)
    while keep.any():
        t = np.arange(int(keep.sum()), dtype=float)
        try:
            closed_form(
                mech,
                replace(
                    base,
                    t=t,
                    position=pos[keep],
                    angle=ang[keep],
                    velocity=None,
                    acceleration=None,
                    omega=None,
                    alpha=None,
                ),
                mech.dyads,
            )
            break
        except InverseFailure as e:
            keep[np.flatnonzero(keep)[e.sample]] = False
    positions = np.concatenate([base.position, pos[keep]])
    angles = np.concatenate([base.angle, ang[keep]])
    n = positions.shape[0]
    motions = []
    for v, w in ((1.0 + 0j, 0.0), (1j, 0.0), (0j, 1.0 / size)):
        unit = Target(
            d.body,
            np.arange(n, dtype=float),
            positions,
            angle=angles,
            point=base.point,
            velocity=np.full(n, v, dtype=complex),
            omega=np.full(n, w),
        )
        motions.append(closed_form(mech, unit, mech.dyads, check=False).motion)
    return States(
        _concatenate(motions),
        n,
        3,
        f"{along} poses along {d.statement} and {n - along} random ones near them, each "
        f"with the three unit twists of {d.body} ({3 * n} states)",
    )


def states_of(mech: Mechanism) -> States:
    """The states of the mechanism's drive: its inputs, or its prescribed output pose."""
    return drive_states(mech) if mech.drive is None else pose_states(mech)


def _solve_unit(mech: Mechanism, q: R, k: int) -> Motion:
    m = len(mech.inputs)
    if m == 1:
        return solve(mech, q[:, 0], omega=1.0, alpha=0.0)
    unit = np.zeros((q.shape[0], m))
    unit[:, k] = 1.0
    return solve(mech, q, omega=unit, alpha=0.0)


def _concatenate(motions: Sequence[Motion]) -> Motion:
    first = motions[0]
    bodies = {
        b: type(first.bodies[b])(
            *(np.concatenate([getattr(mo.bodies[b], f) for mo in motions]) for f in _FIELDS)
        )
        for b in first.bodies
    }
    theta = np.concatenate([mo.theta for mo in motions])
    slider = {
        j: tuple(np.concatenate([mo.slider[j][i] for mo in motions]) for i in range(3))
        for j in first.slider
    }
    cond = {j: np.concatenate([mo.conditioning[j] for mo in motions]) for j in first.conditioning}
    return Motion(theta, bodies, slider, cond)  # type: ignore[arg-type]


_FIELDS = ("origin", "velocity", "acceleration", "angle", "omega", "alpha")


def trajectory_states(
    mech: Mechanism,
    body: str,
    position: complex,
    angle: float,
    near: int = 32,
    spread: float = 0.02,
    seed: int = 1,
) -> States:
    """States of a mechanism driven by the pose of its output `body` (inverse kinematics):
    `near` seeded random poses within `spread` (m; 10 spread rad) of (position, angle),
    each with the body's three unit twists (x, y, rotation) as its velocities."""
    rng = np.random.default_rng(seed)
    p = position + spread * (rng.uniform(-1, 1, near) + 1j * rng.uniform(-1, 1, near))
    phi = angle + 10 * spread * rng.uniform(-1, 1, near)
    twists = ((1.0 + 0j, 0.0), (1j, 0.0), (0j, 1.0))
    motions = []
    for v, w in twists:
        target = Target(
            body,
            np.arange(near, dtype=float),
            p,
            angle=phi,
            velocity=np.full(near, v, dtype=complex),
            omega=np.full(near, w),
        )
        motions.append(inverse(mech, target).motion)
    return States(
        _concatenate(motions),
        near,
        3,
        f"{near} random poses of {body} near its initial pose, each with its three unit "
        f"twists ({3 * near} states)",
    )


@dataclass(frozen=True)
class Stacked:
    """The stacked least-squares problem and its solution."""

    regressor: Regressor
    x: R  # the unknowns' values (then c, for the constant-speed claim)
    c: float | None  # H = c * speed, for the constant-speed claim
    rank: int
    columns: int
    undetermined: tuple[str, ...]  # unknowns the conditions leave free
    residual: dict[str, float]  # component -> largest |residual| (kg m/s, kg m^2/s)
    original: dict[str, float]  # component -> largest |momentum| of the mechanism as given
    scale: dict[str, float]  # component -> the gross momentum (round-off reference)
    rows: int
    states: int

    @property
    def failing(self) -> tuple[str, ...]:
        return tuple(k for k, v in self.residual.items() if not v <= RESIDUAL_TOL * self.scale[k])

    def negligible(self, j: int) -> bool:
        """Unknown j's value changes the momentum by round-off only (NEGLIGIBLE of the
        gross momentum): it is zero (a counterweight not needed, not a negative mass)."""
        col = max(
            float(np.max(np.abs(self.regressor.Y_L[:, j]), initial=0.0)),
            float(np.max(np.abs(self.regressor.Y_H[:, j]), initial=0.0)),
        )
        size = max(self.scale.values(), default=1.0)
        return abs(float(self.x[j])) * col <= NEGLIGIBLE * size

    def relative(self, component: str) -> float:
        """The residual of `component` relative to the original's peak (or, for a
        component the original does not have, to the gross momentum)."""
        ref = self.original[component]
        if ref <= RESIDUAL_TOL * self.scale[component]:
            ref = self.scale[component]
        return self.residual[component] / ref


def meets(st: Stacked, x: Sequence[float], components: Sequence[str]) -> bool:
    """Values `x` of the stacked unknowns meet the conditions of `components` (L_x, L_y,
    H_z) to round-off at every finite state: how an exact solution is checked where the
    conditions leave unknowns free (a degenerate geometry), so that least squares picked
    one of many solutions."""
    lin, ang = st.regressor.momentum(np.asarray(x, dtype=float))
    parts = {"L_x": np.real(lin), "L_y": np.imag(lin), "H_z": ang}
    for name in components:
        v = parts[name][np.isfinite(parts[name])]
        if not float(np.max(np.abs(v), initial=0.0)) <= RESIDUAL_TOL * st.scale[name]:
            return False
    return True


def stack(
    mech: Mechanism,
    states: States,
    unknowns: Sequence[Unknown],
    cond: Conditions,
    force_weight: float = 1.0,
) -> Stacked:
    """Solve the conditions of `cond` for `unknowns` at `states` (module docstring).
    `force_weight` > 1 weights the force rows: with FORCE_FIRST, the force is met first
    where it can be and the moment's residual is what remains with it met."""
    motion = states.motion
    reg = regressor(mech, motion, unknowns)
    ok = _finite(reg)
    cur_l, cur_h = reg.momentum(current_values(mech, tuple(reg.unknowns)))
    s_l, s_h = gross_scale(mech, motion)
    k = len(reg.unknowns)
    blocks: list[tuple[str, R, R, float]] = []  # component, A, b, scale
    extra = 1 if cond.moment == "constant" else 0
    if cond.force:
        for name, f in (("L_x", np.real), ("L_y", np.imag)):
            blocks.append((name, f(reg.Y_L[ok]), -f(reg.L0[ok]), s_l / force_weight))
    if cond.moment:
        blocks.append(("H_z", reg.Y_H[ok], -reg.H0[ok], s_h))
    a = np.vstack(
        [
            np.hstack([y, np.full((y.shape[0], extra), -1.0 if n == "H_z" else 0.0)]) / s
            for n, y, _, s in blocks
        ]
    )
    b = np.concatenate([r / s for _, _, r, s in blocks])
    x, rank, free = _lstsq(a, b)
    names = [u.name for u in reg.unknowns] + (["c"] if extra else [])
    resid, orig, scale = {}, {}, {}
    lin, ang = reg.momentum(x[:k])
    for n, _, _, _ in blocks:
        val = {"L_x": np.real(lin), "L_y": np.imag(lin), "H_z": ang - (x[k] if extra else 0.0)}[n]
        ref = {"L_x": np.real(cur_l), "L_y": np.imag(cur_l), "H_z": cur_h}[n]
        resid[n] = float(np.max(np.abs(val[ok]), initial=0.0))
        orig[n] = float(np.max(np.abs(ref[ok]), initial=0.0))
        scale[n] = s_h if n == "H_z" else s_l
    return Stacked(
        reg,
        x,
        float(x[k]) if extra else None,
        rank,
        a.shape[1],
        tuple(names[i] for i in free),
        resid,
        orig,
        scale,
        a.shape[0],
        int(ok.sum()),
    )


def _finite(reg: Regressor) -> R:
    """States where every momentum column is finite (not at a singular configuration)."""
    ok = np.isfinite(reg.L0) & np.isfinite(reg.H0)
    ok &= np.all(np.isfinite(reg.Y_L), axis=1) & np.all(np.isfinite(reg.Y_H), axis=1)
    return np.asarray(ok)


def _lstsq(a: R, b: R) -> tuple[R, int, tuple[int, ...]]:
    """Least squares with unit-norm columns and one refinement step; the rank and the
    columns a null vector of the scaled matrix involves (the undetermined unknowns)."""
    if a.shape[1] == 0:
        return np.zeros(0), 0, ()
    norms = np.linalg.norm(a, axis=0)
    norms = np.where(norms > 0, norms, 1.0)
    an = a / norms
    y, *_ = np.linalg.lstsq(an, b, rcond=None)
    dy, *_ = np.linalg.lstsq(an, b - an @ y, rcond=None)
    _, sv, vt = np.linalg.svd(an, full_matrices=False)
    big = sv[0] if sv.size and sv[0] > 0 else 1.0
    rank = int(np.sum(sv > RANK_TOL * big))
    null = vt[rank:] if rank < an.shape[1] else np.zeros((0, an.shape[1]))
    if rank < an.shape[1] and sv.size < an.shape[1]:  # fewer rows than unknowns
        null = np.linalg.svd(an)[2][rank:]
    free = tuple(int(i) for i in np.flatnonzero(np.max(np.abs(null), axis=0, initial=0) > 1e-6))
    return (y + dy) / norms, rank, free


# ---- which element would remove a residual -------------------------------------------------
@dataclass(frozen=True)
class Candidate:
    """An element the design does not have, tried alone: its unknowns, the body or joint
    it goes on (a spec field to locate the message), and what it is, in prose."""

    label: str
    field: str
    unknowns: tuple[Unknown, ...]
    disc: CounterRotation | None = None
    mass: float = 0.0  # of the body whose centre of mass is moved


def candidates(mech: Mechanism) -> list[Candidate]:
    """On each moving body: its centre of mass moved, a counterweight at its centre of
    mass and at each of its points, its own inertia; on each joint: a disc on the joint's
    first body at the joint, geared to it with ratio -1."""
    out: list[Candidate] = []
    for b in mech.moving_bodies:
        fld = f"mechanism.bodies.{b.name}"
        moments = tuple(Unknown(f"h_{a}", (FirstMoment(b.name, a),)) for a in ("x", "y"))
        out.append(
            Candidate(f"the centre of mass of {b.name} moved", f"{fld}.com", moments, mass=b.mass)
        )
        for pn, p in (("its centre of mass", b.com), *b.points):
            where = pn if pn == "its centre of mass" else f"its point {pn}"
            out.append(
                Candidate(
                    f"a counterweight on {b.name} at {where}",
                    fld,
                    (Unknown("m", (CounterweightMass(b.name, p),)),),
                )
            )
        out.append(
            Candidate(
                f"a chosen inertia of {b.name}",
                f"{fld}.inertia",
                (Unknown("I", (BodyInertia(b.name),)),),
            )
        )
    taken = {d.name for d in mech.counter_rotations}
    for j in mech.joints:
        name = "candidate_disc"
        while name in taken:
            name += "_"
        carrier = j.body_a
        d = CounterRotation(
            name, carrier, mech.body(carrier).point(j.point_a), -1.0, 0.0, 0.0, drive_joint=j.name
        )
        out.append(
            Candidate(
                f"a disc on {carrier} at joint {j.name} geared to it (ratio -1)",
                f"mechanism.joints.{j.name}",
                (Unknown("I", (DiscInertia(name),)),),
                d,
            )
        )
    return out


def removers(
    mech: Mechanism, states: States, unknowns: Sequence[Unknown], cond: Conditions
) -> list[tuple[Candidate, Stacked]]:
    """The candidates that, added alone to the unknowns, make every residual vanish with
    every mass and inertia of the solution >= 0."""
    found = []
    for cand in candidates(mech):
        m = mech
        if cand.disc is not None:
            m = replace(mech, counter_rotations=mech.counter_rotations + (cand.disc,))
        st = stack(m, states, tuple(unknowns) + cand.unknowns, cond)
        if not st.failing and feasible(m, st):
            found.append((cand, st))
    return found


def feasible(mech: Mechanism, st: Stacked) -> bool:
    """Masses and inertias >= 0 (to round-off), and a body whose centre of mass moves
    keeps a nonnegative inertia about it."""
    tol = 1e-9 * max(1.0, float(np.max(np.abs(st.x), initial=0.0)))
    moments: dict[str, dict[str, float]] = {}
    for u, v in zip(st.regressor.unknowns, st.x, strict=False):
        t = u.terms[0]
        if isinstance(t, FirstMoment):
            moments.setdefault(t.body, {})[t.axis] = float(v)
        elif v < -tol:
            return False
    for body, h in moments.items():
        b = mech.body(body)
        j = b.inertia + b.mass * (b.com[0] ** 2 + b.com[1] ** 2)
        cx, cy = h.get("x", b.mass * b.com[0]) / b.mass, h.get("y", b.mass * b.com[1]) / b.mass
        if j - b.mass * (cx * cx + cy * cy) < -tol:
            return False
    return True


@dataclass(frozen=True)
class Element:
    """One design unknown as the spec names it: the spec field of its value and prose."""

    unknown: Unknown
    field: str
    label: str


@dataclass(frozen=True)
class Synthesis:
    """What the momentum synthesis found: the design with its values, the stacked
    conditions, the states, the elements and the counterweights left out."""

    design: Mechanism
    stacked: Stacked
    states: States
    elements: tuple[Element, ...]
    unneeded: tuple[str, ...]  # counterweights solved to zero mass, left out
