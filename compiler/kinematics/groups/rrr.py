"""RRR group: two links pinned together at the middle joint, each pinned to a known body.

The middle joint B is the intersection of two circles, about the link's outer joint A
(radius the link length) and the other's outer joint C; `mode` = +1 puts B left of A -> C.
"""

from __future__ import annotations

import numpy as np

from compiler.ir.mechanism import Dyad, Mechanism
from compiler.kinematics.groups.base import GroupKind, GroupMotion, KnownPoint
from compiler.kinematics.motion import AssemblyFailure, R, pinned, solve2, vec


def solve(mech: Mechanism, d: Dyad, known_point: KnownPoint, th: R) -> GroupMotion:
    jl, jm, jo = mech.joint(d.joint_link), mech.joint(d.middle), mech.joint(d.joint_other)
    link = mech.body(d.link)
    A, vA, aA = known_point(d.joint_link, jl.other(d.link))
    p_l = vec(link.point(jl.point_on(d.link)))
    m_l = vec(link.point(jm.point_on(d.link)))
    d_l = m_l - p_l
    len_l = abs(d_l)
    other = mech.body(d.other)
    Cp, vC, aC = known_point(d.joint_other, jo.other(d.other))
    p_o = vec(other.point(jo.point_on(d.other)))
    m_o = vec(other.point(jm.point_on(d.other)))
    d_o = m_o - p_o
    len_o = abs(d_o)
    dv = Cp - A
    dist = np.abs(dv)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos_psi = (len_l**2 + dist**2 - len_o**2) / (2.0 * len_l * dist)
    bad = ~(np.abs(cos_psi) <= 1.0 + 1e-12)
    if bad.any():
        raise AssemblyFailure(d, bad, th)
    psi = np.arccos(np.clip(cos_psi, -1.0, 1.0))
    u_l = np.exp(1j * (np.angle(dv) + d.mode * psi))
    B = A + len_l * u_l
    u_o = (B - Cp) / len_o
    a = 1j * len_l * u_l
    b = -1j * len_o * u_o
    w_l, w_o = solve2(a, b, vC - vA)
    r2 = aC - aA + len_l * w_l**2 * u_l - len_o * w_o**2 * u_o
    al_l, al_o = solve2(a, b, r2)
    phi_o = np.angle(u_o) - np.angle(d_o)
    phi_l = np.angle(u_l) - np.angle(d_l)
    return GroupMotion(
        bodies={
            d.other: pinned((Cp, vC, aC), p_o, phi_o, w_o, al_o),
            d.link: pinned((A, vA, aA), p_l, phi_l, w_l, al_l),
        },
        slider={},
        conditioning=np.abs(np.imag(u_l * np.conj(u_o))),
    )


def cannot_close(mech: Mechanism, d: Dyad, where: str) -> str:
    return (
        f"the input cannot turn a full revolution: the loop closed at joint {d.middle} "
        f"(links {d.link}, {d.other}) cannot close for input angles {where}; change the "
        "lengths of these links"
    )


def singular(mech: Mechanism, d: Dyad, where: str) -> str:
    return (
        f"the loop closed at joint {d.middle} reaches a singular (change-point) "
        f"configuration at input angle {where} (links {d.link} and {d.other} aligned); "
        "change their lengths to avoid it"
    )


KIND = GroupKind(solve, cannot_close, singular)
