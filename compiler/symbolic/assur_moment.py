"""The angular momentum of a four-bar with an added Assur group, derived with sympy:
I3, I4, I5 and the radii of gyration of the added links that make it constant.

Each binary link is dynamically replaced by two point masses at its joints plus a residual
inertia m (k^2 + r^2 - r l) (the identities are checked symbolically); with the
force-balancing counterweights every link pivoted to ground carries a subsystem statically
balanced about its pivot, so the angular momentum about O is the sum of I_k * omega_k over
the pivoted subsystems and the residual inertias. With constant input speed the crank's
term is constant; the kinematic identity of the added group (theta3 - theta4 + theta5 =
const for the anti-parallelogram, theta4 = -theta3 + const for the Scott-Russell mechanism)
turns the rest into I3 (omega3 - omega4 + omega5) or (I3 - I4) omega3, which the radii of
gyration make vanish."""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy as sp

from compiler.ir.config import AssurGroupConfig
from compiler.ir.derivation import (
    Equation,
    Step,
    SymbolInfo,
)
from compiler.ir.mechanism import Counterweight, Mechanism
from compiler.ir.texnames import latex_symbol
from compiler.passes.assur_geometry import FourBar, as_complex
from compiler.passes.base import PassOrderError


@dataclass
class MomentModel:
    symbols: dict[str, SymbolInfo]
    steps: list[Step]
    k_squared: dict[str, sp.Expr]  # added body -> k^2 expression
    inertias: dict[str, sp.Expr]  # I3, I4, I5 expressions
    pendulum: sp.Expr  # k2^2 of eq. (28)


def _sym(
    store: dict[str, SymbolInfo],
    name: str,
    base: str,
    sub: str,
    meaning: str,
    value: float | None,
    unit: str,
) -> sp.Symbol:
    if name not in store:
        store[name] = SymbolInfo(
            sp.Symbol(name, real=True), latex_symbol(base, sub), meaning, value, unit
        )
    return store[name].symbol


def _solve_each(conditions: dict[sp.Symbol, sp.Expr]) -> dict[sp.Symbol, sp.Expr]:
    """Each condition `expr = 0` solved for its own unknown, in which it is linear (the
    unknown k^2 enters its link's inertia as m k^2, and no other condition)."""
    out = {}
    for k, expr in conditions.items():
        a = sp.expand(sp.diff(expr, k))
        if a == 0 or a.has(k) or any(a.has(o) or expr.has(o) for o in conditions if o != k):
            raise PassOrderError(f"the moment condition for {k} is not linear in it alone")
        out[k] = -expr.xreplace({k: sp.Integer(0)}) / a
    return out


def moment_model(
    six: Mechanism, fb: FourBar, cfg: AssurGroupConfig, cw: dict[str, Counterweight]
) -> MomentModel:
    """I3, I4, I5 and the radii of gyration of the added links, symbolically."""
    st: dict[str, SymbolInfo] = {}
    rrr = cfg.kind == "RRR"
    link, other = cfg.link, cfg.other
    coupler, rocker = six.body(fb.coupler), six.body(fb.rocker)

    def m(body: str, value: float) -> sp.Symbol:
        return _sym(st, f"m_{body}", "m", body, f"mass of {body}", value, "kg")

    m2, m3 = m(fb.coupler, coupler.mass), m(fb.rocker, rocker.mass)
    m4, m5 = m(link.name, link.mass), m(other.name, other.mass)
    l2 = _sym(st, f"l_{fb.coupler}", "l", fb.coupler, "length A-B of the coupler", fb.l2, "m")
    r2 = _sym(
        st,
        f"r_{fb.coupler}",
        "r",
        fb.coupler,
        "distance A to the coupler's centre of mass",
        fb.r2,
        "m",
    )
    l3 = _sym(st, f"l_{fb.rocker}", "l", fb.rocker, "length C-B of the rocker", fb.l3, "m")
    s3 = abs(as_complex(rocker.com) - fb.p_c)
    r3 = _sym(
        st, f"r_{fb.rocker}", "r", fb.rocker, "distance C to the rocker's centre of mass", s3, "m"
    )
    k3 = _sym(
        st,
        f"k_{fb.rocker}",
        "k",
        fb.rocker,
        "radius of gyration of the rocker",
        rocker.radius_of_gyration,
        "m",
    )
    l4 = _sym(st, f"l_{link.name}", "l", link.name, f"length of {link.name}", link.length, "m")
    r4 = _sym(
        st,
        f"r_{link.name}",
        "r",
        link.name,
        f"centre of mass of {link.name} from its joint on the rocker",
        link.com,
        "m",
    )
    k4s = _sym(
        st,
        f"ksq_{link.name}",
        "k^{2}",
        link.name,
        f"squared radius of gyration of {link.name} (unknown)",
        None,
        "m^2",
    )
    ks = {link.name: k4s}
    l3p = _sym(
        st,
        "l3p",
        "l",
        "3'",
        "arm C-P2 (or C-D) on the rocker",
        other.length if rrr else link.length,
        "m",
    )

    def cw_terms(body: str, label: str) -> tuple[sp.Expr, sp.Expr]:
        c = cw.get(body)
        mc = _sym(
            st,
            f"mcw_{body}",
            "m^{cw}",
            body,
            f"counterweight mass on {body}",
            c.mass if c else 0.0,
            "kg",
        )
        rc = _sym(
            st,
            f"rcw_{body}",
            "r^{cw}",
            body,
            f"counterweight radius on {body}",
            c.radius if c else 0.0,
            "m",
        )
        kc = _sym(
            st,
            f"kcw_{body}",
            "k^{cw}",
            body,
            f"counterweight radius of gyration on {body}",
            math.sqrt(c.inertia / c.mass) if c else 0.0,
            "m",
        )
        return mc, mc * (rc**2 + kc**2)

    steps: list[Step] = []
    # Dynamic substitution of a binary link by two point masses plus a residual inertia.
    mm, ll, rr, kk = sp.symbols("m l r k", positive=True)
    m_p, m_q = mm * (ll - rr) / ll, mm * rr / ll
    checks = (
        sp.cancel(m_p + m_q - mm),
        sp.cancel(m_q * ll - mm * rr),
        sp.cancel(m_p * rr**2 + m_q * (ll - rr) ** 2 + mm * (kk**2 + rr**2 - rr * ll) - mm * kk**2),
    )
    if any(c != 0 for c in checks):
        raise PassOrderError("dynamic substitution identities failed")
    steps.append(
        Step(
            "Dynamic substitution",
            "A link of mass m, length l, centre of mass at r from its first joint and radius of "
            "gyration k is replaced by m (l - r)/l at its first joint and m r/l at its second, "
            "which keep its mass, centre of mass and (with the residual inertia "
            "m (k^2 + r^2 - r l)) its inertia; sympy checks the three identities (all zero).",
            (
                Equation(sp.Symbol("m_P"), m_p),
                Equation(sp.Symbol("m_Q"), m_q),
                Equation(sp.Symbol("I_res"), mm * (kk**2 + rr**2 - rr * ll)),
            ),
        )
    )
    pend = r2 * (l2 - r2)
    steps.append(
        Step(
            "Physical pendulum coupler",
            "With k2^2 = r2 (l2 - r2) (eq. 28) the coupler's residual inertia vanishes: it is "
            "exactly two point masses at A (carried by the crank, whose angular momentum is "
            "constant at constant input speed) and at B (carried by the rocker).",
            (Equation(sp.Symbol(f"ksq_{fb.coupler}"), pend, "eq. (28)"),),
        )
    )
    mcw2, icw2 = cw_terms(fb.rocker, "2")
    if rrr:
        mcw3, icw3 = cw_terms(other.name, "3")
        r5 = _sym(
            st,
            f"r_{other.name}",
            "r",
            other.name,
            f"centre of mass of {other.name} from P3",
            other.com,
            "m",
        )
        l5 = _sym(
            st, f"l_{other.name}", "l", other.name, f"length of {other.name}", other.length, "m"
        )
        k5s = _sym(
            st,
            f"ksq_{other.name}",
            "k^{2}",
            other.name,
            f"squared radius of gyration of {other.name} (unknown)",
            None,
            "m^2",
        )
        ks[other.name] = k5s
        i3 = m3 * (k3**2 + r3**2) + icw2 + m2 * r2 / l2 * l3**2 + m4 * (l4 - r4) / l4 * l3p**2
        i4 = m4 * (k4s + r4**2 - r4 * l4)
        i5 = m5 * (k5s + r5**2) + icw3 + m4 * r4 / l4 * l5**2
        sol = _solve_each({k4s: i4 + i3, k5s: i5 - i3})
        text = (
            "Angular momentum about O: H = I1 w1 + I3 w3 + I4 w4 + I5 w5 (subsystems "
            "balanced about O, C and P3; I4 the residual inertia of link 4). The "
            "anti-parallelogram gives w3 - w4 + w5 = 0 (eq. 36), so H is constant when "
            "I4 = -I3 and I5 = I3."
        )
        inertias = {"I3": i3, "I4": i4, "I5": i5}
        _ = mcw3
    else:
        mcw3, icw3 = cw_terms(link.name, "3")
        i3 = m3 * (k3**2 + r3**2) + icw2 + m2 * r2 / l2 * l3**2 + (m4 + m5 + mcw3) * l3p**2
        i4 = m4 * (k4s + r4**2) + m5 * l4**2 + icw3
        sol = _solve_each({k4s: i4 - i3})
        text = (
            "Angular momentum about O: H = I1 w1 + I3 w3 + I4 w4 (link 4, slider and "
            "counterweight 3 balanced about D, whose mass m4 + m5 + m_cw3 rides on the "
            "rocker: ERRATA item 1b). The Scott-Russell mechanism gives w4 = -w3 "
            "(eq. 39), so H is constant when I4 = I3 (eq. 56)."
        )
        inertias = {"I3": i3, "I4": i4}
    steps.append(
        Step(
            "Angular momentum", text, tuple(Equation(sp.Symbol(k), v) for k, v in inertias.items())
        )
    )
    k_sq = {b: sp.expand(sol[s]) for b, s in ks.items()}
    steps.append(
        Step(
            "Radii of gyration of the added links",
            "Solved with sympy from the conditions above.",
            tuple(Equation(ks[b], e) for b, e in k_sq.items()),
        )
    )
    return MomentModel(st, steps, k_sq, inertias, pend)
