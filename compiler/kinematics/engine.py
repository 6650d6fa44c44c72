"""The one entry of the kinematics: mechanism + drive samples -> Motion.

The mechanism is solved as its input link followed by its class-two Assur groups (dyads),
each in closed form by its group module (compiler/kinematics/groups/), for many input
values at once. Velocities and accelerations come from the differentiated loop closure of
each group, a real 2x2 linear system solved by Cramer's rule: no iteration, no loops over
samples, and the assembly mode fixed by the group's sign stays continuous.
"""

from __future__ import annotations

import numpy as np

from compiler.ir.mechanism import GROUND, Mechanism
from compiler.kinematics.groups import GROUPS
from compiler.kinematics.motion import BodyMotion, C, Motion, R, fixed, vec


def solve(
    mech: Mechanism,
    theta: R | float,
    omega: R | float | None = None,
    alpha: R | float = 0.0,
) -> Motion:
    """Positions, velocities and accelerations for input angles `theta` (rad).

    `omega` and `alpha` are the input link's angular speed and acceleration (default: the
    spec's constant speed and zero). Raises AssemblyFailure where a dyad cannot close.
    At a singular configuration velocities and accelerations are inf or nan, silently:
    `Motion.conditioning` says where, and the passes report it as a design error.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        return _solve(mech, theta, omega, alpha)


def _solve(
    mech: Mechanism,
    theta: R | float,
    omega: R | float | None,
    alpha: R | float,
) -> Motion:
    th = np.atleast_1d(np.asarray(theta, dtype=np.float64))
    n = th.shape[0]
    w_in = np.broadcast_to(np.asarray(mech.input.speed if omega is None else omega, float), (n,))
    a_in = np.broadcast_to(np.asarray(alpha, float), (n,))

    bodies: dict[str, BodyMotion] = {GROUND: fixed(n)}
    slider: dict[str, tuple[R, R, R]] = {}
    conditioning: dict[str, R] = {}

    def known_point(joint_name: str, body_known: str) -> tuple[C, C, C]:
        j = mech.joint(joint_name)
        return bodies[body_known].point(vec(mech.body(body_known).point(j.point_on(body_known))))

    # Input link: pinned to ground at the input joint, angle theta relative to ground.
    inp = mech.joint(mech.input.joint)
    ib = mech.input.body
    g_pos = vec(mech.body(GROUND).point(inp.point_on(GROUND)))
    p_in = vec(mech.body(ib).point(inp.point_on(ib)))
    rot = np.exp(1j * th)
    rp = p_in * rot
    bodies[ib] = BodyMotion(
        origin=g_pos - rp,
        velocity=-1j * w_in * rp,
        acceleration=-(1j * a_in - w_in**2) * rp,
        angle=th.copy(),
        omega=np.array(w_in, dtype=float),
        alpha=np.array(a_in, dtype=float),
    )

    for d in mech.dyads:
        g = GROUPS[d.kind].solve(mech, d, known_point, th)
        bodies.update(g.bodies)
        slider.update(g.slider)
        conditioning[d.middle] = g.conditioning
    return Motion(th, bodies, slider, conditioning)
