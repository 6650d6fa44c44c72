"""The one entry of the kinematics: mechanism + drive samples -> Motion.

The mechanism is solved as its input link followed by its class-two Assur groups (dyads),
each in closed form by its group module (compiler/kinematics/groups/), for many input
values at once. Velocities and accelerations come from the differentiated loop closure of
each group, a real 2x2 linear system solved by Cramer's rule: no iteration, no loops over
samples, and the assembly mode fixed by the group's sign stays continuous.
"""

from __future__ import annotations

import numpy as np

from compiler.ir.mechanism import GROUND, Dyad, Mechanism
from compiler.kinematics.groups import GROUPS
from compiler.kinematics.motion import BodyMotion, C, Motion, R, fixed, vec


def solve(
    mech: Mechanism,
    theta: R | float,
    omega: R | float | None = None,
    alpha: R | float = 0.0,
) -> Motion:
    """Positions, velocities and accelerations for input values `theta` (rad): one column
    per input, shape (n, m) (a 1-D array for a one-input mechanism, as before).

    `omega` and `alpha` are the inputs' speeds and accelerations, broadcast to the shape of
    `theta` (default: each input's constant speed and zero). Raises AssemblyFailure where a
    group cannot close. At a singular configuration velocities and accelerations are inf
    or nan, silently: `Motion.conditioning` says where, and the passes report it as a
    design error.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        return _solve(mech, theta, omega, alpha)


def input_columns(
    mech: Mechanism, theta: R | float, omega: R | float | None, alpha: R | float
) -> tuple[R, R, R]:
    """theta, omega, alpha as (n, m) arrays, one column per input."""
    m = len(mech.inputs)
    speeds = np.array([i.speed for i in mech.inputs], dtype=float)

    def columns(x: R | float) -> R:
        arr = np.asarray(x, dtype=np.float64)
        if m == 1 and arr.ndim == 1:
            return arr[:, None]
        return arr

    q = columns(np.atleast_1d(np.asarray(theta, dtype=np.float64)) if m == 1 else theta)
    if q.ndim == 1 and q.shape[0] == m:
        q = q[None, :]
    if q.ndim != 2 or q.shape[1] != m:
        raise ValueError(f"{mech.name}: input values of shape {q.shape}, {m} inputs")
    w = np.broadcast_to(columns(speeds if omega is None else omega), q.shape)
    a = np.broadcast_to(columns(alpha), q.shape)
    return q, w, a


def _solve(
    mech: Mechanism,
    theta: R | float,
    omega: R | float | None,
    alpha: R | float,
) -> Motion:
    q, w, a = input_columns(mech, theta, omega, alpha)
    n = q.shape[0]
    th = q[:, 0].copy() if len(mech.inputs) == 1 else q
    bodies: dict[str, BodyMotion] = {GROUND: fixed(n)}
    inputs: dict[str, tuple[R, R, R]] = {}
    for k, im in enumerate(mech.inputs):
        # Input link: pinned to ground at the input joint, angle q relative to ground.
        inp = mech.joint(im.joint)
        ib = im.body
        g_pos = vec(mech.body(GROUND).point(inp.point_on(GROUND)))
        p_in = vec(mech.body(ib).point(inp.point_on(ib)))
        qk = q[:, k].copy()
        w_in, a_in = w[:, k], a[:, k]
        rp = p_in * np.exp(1j * qk)
        bodies[ib] = BodyMotion(
            origin=g_pos - rp,
            velocity=-1j * w_in * rp,
            acceleration=-(1j * a_in - w_in**2) * rp,
            angle=qk,
            omega=np.array(w_in, dtype=float),
            alpha=np.array(a_in, dtype=float),
        )
        inputs[im.joint] = (qk, bodies[ib].omega, bodies[ib].alpha)
    return solve_groups(mech, mech.dyads, bodies, th, inputs)


def solve_groups(
    mech: Mechanism,
    dyads: tuple[Dyad, ...],
    bodies: dict[str, BodyMotion],
    th: R,
    inputs: dict[str, tuple[R, R, R]],
) -> Motion:
    """The groups `dyads`, in order, from the known `bodies` (a drive: input links, or an
    output body whose pose is prescribed)."""
    bodies = dict(bodies)
    slider: dict[str, tuple[R, R, R]] = {}
    conditioning: dict[str, R] = {}

    def known_point(joint_name: str, body_known: str) -> tuple[C, C, C]:
        j = mech.joint(joint_name)
        return bodies[body_known].point(vec(mech.body(body_known).point(j.point_on(body_known))))

    for d in dyads:
        g = GROUPS[d.kind].solve(mech, d, known_point, th)
        bodies.update(g.bodies)
        slider.update(g.slider)
        conditioning[d.middle] = g.conditioning
    return Motion(th, bodies, slider, conditioning, inputs)
