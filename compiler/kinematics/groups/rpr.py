"""RPR group: two links joined in the middle by a prismatic joint, each pinned to a known
body (the prismatic leg of a parallel robot: base pivot, actuated slide, platform pivot).

The guide link G (body_a of the prismatic joint) is pinned at P_G, the slider S (body_b)
at P_S; S turns with G (its angle is G's plus the joint's axis angle) and its point
slides along G's guide line, coordinate s. In G's frame the vector from G's pin to S's pin
is w = e + s u (e fixed by the points, u the guide direction), and in the world it is
D = P_S - P_G = exp(i phi_G) w. So |e + s u| = |D|: s is a root of a quadratic,

    s = -Re(e conj u) + mode sqrt(|D|^2 - Im(e conj u)^2),

`mode` = +1 the root ahead (along the guide) of the foot of the perpendicular from G's
pin, and phi_G = arg D - arg w. Differentiating D = exp(i phi_G) w gives, for the
unknowns (omega_G, ds/dt), a w_i omega + E u s' = dD/dt with E = exp(i phi_G); the same
matrix with the centripetal and Coriolis terms moved right gives the accelerations. It is
singular where w is perpendicular to the guide (|D| at its smallest, the guide's offset).
"""

from __future__ import annotations

import numpy as np

from compiler.ir.mechanism import Dyad, Mechanism
from compiler.kinematics.groups.base import GroupKind, GroupMotion, KnownPoint
from compiler.kinematics.motion import AssemblyFailure, R, pinned, solve2, vec


def _sides(mech: Mechanism, d: Dyad) -> tuple[str, str, str, str]:
    """(guide body, its outer joint, slider body, its outer joint)."""
    jm = mech.joint(d.middle)
    if jm.body_a == d.link:
        return d.link, d.joint_link, d.other, d.joint_other
    return d.other, d.joint_other, d.link, d.joint_link


def offset(mech: Mechanism, d: Dyad) -> tuple[complex, complex]:
    """(e, u) in the guide body's frame: w = e + s u joins its pin to the slider's pin."""
    jm = mech.joint(d.middle)
    g, jg, s, js = _sides(mech, d)
    u = complex(np.exp(1j * jm.axis_angle))
    g_pin = vec(mech.body(g).point(mech.joint(jg).point_on(g)))
    s_pin = vec(mech.body(s).point(mech.joint(js).point_on(s)))
    p_a = vec(mech.body(g).point(jm.point_a))
    p_b = vec(mech.body(s).point(jm.point_b))
    return p_a + (s_pin - p_b) * u - g_pin, u


def solve(mech: Mechanism, d: Dyad, known_point: KnownPoint, th: R) -> GroupMotion:
    jm = mech.joint(d.middle)
    g, jg, s_body, js = _sides(mech, d)
    PG, vG, aG = known_point(jg, mech.joint(jg).other(g))
    PS, vS, aS = known_point(js, mech.joint(js).other(s_body))
    e, u = offset(mech, d)
    foot = -np.real(e * np.conj(u))
    h = np.imag(e * np.conj(u))  # the guide's offset from G's pin
    D = PS - PG
    dist2 = np.abs(D) ** 2
    disc = dist2 - h**2
    scale = max(abs(e), 1.0) ** 2
    bad = ~(disc >= -1e-12 * scale)
    if bad.any():
        raise AssemblyFailure(d, bad, th)
    s = foot + d.mode * np.sqrt(np.clip(disc, 0.0, None))
    w = e + s * u
    phi = np.angle(D) - np.angle(w)
    E = np.exp(1j * phi)
    Eu = E * u
    a = 1j * D
    om, sd = solve2(a, Eu, vS - vG)
    al, sdd = solve2(a, Eu, aS - aG + om**2 * D - 2j * om * sd * Eu)
    p_g = vec(mech.body(g).point(mech.joint(jg).point_on(g)))
    p_s = vec(mech.body(s_body).point(mech.joint(js).point_on(s_body)))
    with np.errstate(invalid="ignore", divide="ignore"):
        cond = np.abs(np.real(D * np.conj(Eu))) / np.abs(D)
    return GroupMotion(
        bodies={
            g: pinned((PG, vG, aG), p_g, phi, om, al),
            s_body: pinned((PS, vS, aS), p_s, phi + jm.axis_angle, om, al),
        },
        slider={d.middle: (s, sd, sdd)},
        conditioning=cond,
    )


def cannot_close(mech: Mechanism, d: Dyad, where: str) -> str:
    e, u = offset(mech, d)
    h = abs(float(np.imag(e * np.conj(u))))
    g, jg, s, js = _sides(mech, d)
    return (
        f"the group closed at the prismatic joint {d.middle} cannot close for input "
        f"angles {where}: its pins {jg} and {js} come closer than the guide's offset "
        f"from {jg} ({h:.6g} m); "
        f"move the guide of {d.middle} on {g} closer to {jg}"
    )


def singular(mech: Mechanism, d: Dyad, where: str) -> str:
    g, jg, s, js = _sides(mech, d)
    return (
        f"the group closed at the prismatic joint {d.middle} reaches a singular "
        f"configuration at {where} (the line from {jg} to {js} perpendicular to the guide "
        f"of {g}); move the guide or the pins to avoid it"
    )


KIND = GroupKind(solve, cannot_close, singular)
