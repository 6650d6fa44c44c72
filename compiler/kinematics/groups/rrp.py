"""RRP group: a link pinned to a known body and, at the middle joint, to a slider that a
prismatic joint guides along a line of the ground.

The middle pin moves on a line; it lies at distance `len_l` from the link's outer joint A,
so its guide coordinate s is a root of a quadratic; `mode` = +1 takes the root ahead of
the foot of the perpendicular from A, along the guide direction.
"""

from __future__ import annotations

import numpy as np

from compiler.ir.mechanism import Dyad, Mechanism
from compiler.kinematics.groups.base import GroupKind, GroupMotion, KnownPoint, length
from compiler.kinematics.motion import AssemblyFailure, BodyMotion, R, pinned, solve2, vec


def solve(mech: Mechanism, d: Dyad, known_point: KnownPoint, th: R) -> GroupMotion:
    n = th.shape[0]
    jl, jm, jo = mech.joint(d.joint_link), mech.joint(d.middle), mech.joint(d.joint_other)
    link = mech.body(d.link)
    A, vA, aA = known_point(d.joint_link, jl.other(d.link))
    p_l = vec(link.point(jl.point_on(d.link)))
    m_l = vec(link.point(jm.point_on(d.link)))
    d_l = m_l - p_l
    len_l = abs(d_l)
    other = mech.body(d.other)
    guide = mech.body(jo.body_a)
    p_g = vec(guide.point(jo.point_a))
    u = complex(np.exp(1j * jo.axis_angle))
    p_o = vec(other.point(jo.point_b))
    m_o = vec(other.point(jm.point_on(d.other)))
    p_line = p_g + (m_o - p_o) * u  # the middle pin moves on this line
    w = (A - p_line) * np.conj(u)
    disc = len_l**2 - np.imag(w) ** 2
    bad = ~(disc >= -1e-12 * len_l**2)
    if bad.any():
        raise AssemblyFailure(d, bad, th)
    s = np.real(w) + d.mode * np.sqrt(np.clip(disc, 0.0, None))
    B = p_line + s * u
    u_l = (B - A) / len_l
    a = 1j * len_l * u_l
    b = np.full(n, -u, dtype=np.complex128)
    w_l, sd = solve2(a, b, -vA)
    al_l, sdd = solve2(a, b, -aA + len_l * w_l**2 * u_l)
    phi_o = np.full(n, jo.axis_angle)
    slider_motion = BodyMotion(
        origin=p_g + (s - p_o) * u,
        velocity=sd * u,
        acceleration=sdd * u,
        angle=phi_o,
        omega=np.zeros(n),
        alpha=np.zeros(n),
    )
    phi_l = np.angle(u_l) - np.angle(d_l)
    return GroupMotion(
        bodies={d.other: slider_motion, d.link: pinned((A, vA, aA), p_l, phi_l, w_l, al_l)},
        slider={d.joint_other: (s, sd, sdd)},
        conditioning=np.abs(np.real(u_l * np.conj(u))),
    )


def cannot_close(mech: Mechanism, d: Dyad, where: str) -> str:
    reach = length(mech, d.link, d.joint_link, d.middle)
    return (
        f"the input cannot turn a full revolution: link {d.link} "
        f"({reach:.6g} m) cannot reach the guide {d.joint_other} for input angles "
        f"{where}; lengthen {d.link} or move the guide closer"
    )


def singular(mech: Mechanism, d: Dyad, where: str) -> str:
    return (
        f"the loop closed at joint {d.middle} reaches a singular (change-point) "
        f"configuration at input angle {where} (links {d.link} and {d.other} perpendicular "
        "to the guide); change their lengths to avoid it"
    )


KIND = GroupKind(solve, cannot_close, singular)
