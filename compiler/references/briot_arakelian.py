"""The printed formulas of Briot & Arakelian 2016, evaluated on a design and compared with
the values the compiler derives: counterweights of in-line four-bars and slider-cranks
(eqs. 4-5, 23, 75) and the Assur-group equations (23-26, 30, 33, 34, 47-50, 53, 57). A
disagreement names the misprint that explains it (docs/). These are comparisons only: no
derived value is taken from here."""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import sympy as sp

from compiler.ir.config import AssurGroupConfig, CounterweightRequest
from compiler.ir.derivation import (
    PaperComparison,
)
from compiler.ir.mechanism import Counterweight, Mechanism
from compiler.kinematics.four_bar import FourBar, as_complex
from compiler.symbolic.group_moment import MomentModel
from compiler.symbolic.subs import floats as _floats

# The findings of docs/papers.md ("Findings against the papers", Briot & Arakelian,
# "Misprints") that explain a disagreement, by their numbers there.
M1, M2, M3, M4, M5, M6 = (f"misprint M{k} of docs/papers.md" for k in range(1, 7))


def _cmp(
    ref: str,
    what: str,
    printed: float,
    derived: float,
    unit: str,
    note: str = "",
    printed_form: str = "",
    derived_form: str = "",
) -> PaperComparison:
    agrees = math.isclose(printed, derived, rel_tol=1e-6, abs_tol=1e-12)
    return PaperComparison(
        ref,
        f"`{what} = {printed_form + ' = ' if printed_form else ''}{printed:.6g} {unit}`".replace(
            " `", "`"
        ),
        f"`{what} = {derived_form + ' = ' if derived_form else ''}{derived:.6g} {unit}`".replace(
            " `", "`"
        ),
        agrees,
        note if not agrees else (note + " (same value here)" if note else ""),
    )


def assur_comparisons(
    six: Mechanism,
    fb: FourBar,
    cfg: AssurGroupConfig,
    alpha: float,
    mm: MomentModel,
    values: dict[sp.Symbol, float],
) -> tuple[PaperComparison, ...]:
    """The printed equations of section 2, evaluated on this design, against the derived
    values. A disagreement names the finding of docs/papers.md that explains it, and states
    it. Formulas are between backticks (typeset by the LaTeX emitter)."""
    n = _numbers(six, fb, cfg)
    out = _counterweight_equations(n, alpha)
    i3 = float(mm.inertias["I3"].xreplace(_floats(values)))
    if n.rrr:
        out += _rrr_inertias(n, mm, values, i3)
    else:
        out += _rrp_inertias(n, mm, values, i3)
    return tuple(out)


@dataclass(frozen=True)
class _Numbers:
    """The design's numbers under the paper's names (crank 1, coupler 2, rocker 3, the
    group's links 4 and 5)."""

    six: Mechanism
    fb: FourBar
    cfg: AssurGroupConfig
    cw: dict[str, Counterweight]
    l1: float
    r1: float
    m1: float
    m2: float
    m3: float
    l2: float
    r2: float
    l3: float
    r3: float
    beta: float
    m4: float
    r4: float
    l4: float
    m5: float
    rrr: bool
    l3p: float  # P2 (RRR) or D (RRP) at l3' from C


def _numbers(six: Mechanism, fb: FourBar, cfg: AssurGroupConfig) -> _Numbers:
    crank, coupler, rocker = six.body(fb.crank), six.body(fb.coupler), six.body(fb.rocker)
    cw = {c.body: c for c in six.counterweights}
    a_pt = as_complex(crank.point(six.joint(fb.joint_a).point_on(fb.crank)))
    o_pt = as_complex(crank.point(six.joint(fb.joint_o).point_on(fb.crank)))
    l1 = abs(a_pt - o_pt)
    r1 = ((as_complex(crank.com) - o_pt) * (a_pt - o_pt).conjugate() / l1).real
    m1, m2, m3 = crank.mass, coupler.mass, rocker.mass
    l2, r2, l3 = fb.l2, fb.r2, fb.l3
    s3 = (as_complex(rocker.com) - fb.p_c) * fb.u_cb.conjugate()
    r3, beta = abs(s3), cmath.phase(s3) if abs(s3) > 0 else 0.0
    link, other = cfg.link, cfg.other
    m4, r4, l4, m5 = link.mass, link.com, link.length, other.mass
    rrr = cfg.kind == "RRR"
    l3p = other.length if rrr else link.length
    return _Numbers(
        six, fb, cfg, cw, l1, r1, m1, m2, m3, l2, r2, l3, r3, beta, m4, r4, l4, m5, rrr, l3p
    )


def _counterweight_equations(n: _Numbers, alpha: float) -> list[PaperComparison]:
    """Eqs. (23)-(26) (RRR) or (47)-(50) (RRP): the counterweight masses and the angle of
    the rocker's counterweight."""
    fb, cfg, cw, rrr = n.fb, n.cfg, n.cw, n.rrr
    m1, m2, m3, m4, m5 = n.m1, n.m2, n.m3, n.m4, n.m5
    l1, r1, l2, r2, l3, r3, l4, r4, l3p = n.l1, n.r1, n.l2, n.r2, n.l3, n.r3, n.l4, n.r4, n.l3p
    link, other = cfg.link, cfg.other
    beta = n.beta
    out: list[PaperComparison] = []
    eq = ("(23)", "(24)", "(25)", "(26)") if rrr else ("(47)", "(48)", "(49)", "(50)")
    if fb.crank in cw:
        r_cw1 = -cw[fb.crank].radius
        printed = -(l1 / r_cw1) * (m1 * r1 / l1 + m2 * (l2 - r2) / l2)
        out.append(_cmp(f"eq. {eq[0]}", "m_cw1", printed, cw[fb.crank].mass, "kg"))
    load = m4 * (1 - r4 / l4) if rrr else m4 + m5  # printed load of link 3 at P2 / D
    if fb.rocker in cw:
        c2 = cw[fb.rocker]
        pos = (as_complex(c2.position) - fb.p_c) * fb.u_cb.conjugate()
        gamma = cmath.phase(pos)
        num = m3 * r3 * math.sin(beta) + load * l3p * math.sin(alpha)
        den_printed = m2 * l3 * r2 / l2 + m3 * r3 * math.cos(beta) + load * l3p * math.sin(alpha)
        note = f"{M1}: the denominator's last term has `cos(alpha)`, not `sin(alpha)`"
        if not rrr:
            note += f"; {M2}: the load at D is `m4 + m5 + m_cw3`"
        out.append(_cmp(f"eq. {eq[1]}", "tan(gamma)", num / den_printed, math.tan(gamma), "", note))
        v = complex(
            m2 * l3 * r2 / l2 + m3 * r3 * math.cos(beta) + load * l3p * math.cos(alpha), num
        )
        out.append(
            _cmp(
                f"eq. {eq[2]}",
                "m_cw2",
                abs(v) / c2.radius,
                c2.mass,
                "kg",
                "" if rrr else f"{M2}: the load at D is `m4 + m5 + m_cw3`",
            )
        )
    third = other.name if rrr else link.name
    if third in cw:
        c3 = cw[third]
        r_cw3 = -c3.radius
        printed = (
            -(other.length / r_cw3) * (m4 * r4 / l4 + m5 * other.com / other.length)
            if rrr
            else -(l4 / r_cw3) * (m4 * r4 / l4 + m5)
        )
        out.append(_cmp(f"eq. {eq[3]}", "m_cw3", printed, c3.mass, "kg"))
    return out


def _rrr_inertias(
    n: _Numbers, mm: MomentModel, values: dict[sp.Symbol, float], i3: float
) -> list[PaperComparison]:
    """Eqs. (30), (33), (34): I3 and the radii of gyration of the RRR group's links."""
    fb, cw, link, other = n.fb, n.cw, n.cfg.link, n.cfg.other
    m2, m3, m4, m5 = n.m2, n.m3, n.m4, n.m5
    l2, r2, l3, r3, l4, r4 = n.l2, n.r2, n.l3, n.r3, n.l4, n.r4
    out: list[PaperComparison] = []
    k3sq = n.six.body(fb.rocker).inertia / m3
    icw2 = cw[fb.rocker].mass * cw[fb.rocker].radius ** 2 if fb.rocker in cw else 0.0
    printed_i3 = m3 * (k3sq + r3**2) + m2 * r2 / l2 * l3**2 + icw2 + m4 * (l4 - r4) / l4 * l3**2
    out.append(
        _cmp(
            "eq. (30)",
            "I3",
            printed_i3,
            i3,
            "kg m^2",
            f"{M4}: the last term has `l3'^2` (P2 lies at `l3'` from C)",
        )
    )
    k4 = float(mm.k_squared[link.name].xreplace(_floats(values)))
    out.append(
        _cmp(
            "eq. (33)",
            "k4^2",
            (-i3 - r4**2 + r4 * l4) / m4,
            k4,
            "m^2",
            f"{M3}: only `I3` is divided by `m4`",
            "(-I3 - r4^2 + r4 l4)/m4",
            "-I3/m4 - r4^2 + r4 l4",
        )
    )
    k5 = float(mm.k_squared[other.name].xreplace(_floats(values)))
    if other.name in cw:
        r5, l5 = other.com, other.length
        r_cw3 = -cw[other.name].radius
        printed = (m5 * (-(r5**2) + r_cw3 * r5) + m4 * r4 / l4 * l5 * (l5 - r_cw3) + i3) / m5
        out.append(
            _cmp(
                "eq. (34)",
                "k5^2",
                printed,
                k5,
                "m^2",
                f"{M6}: from `I5 = I3` with eq. (32), the terms other than `I3` "
                "enter with a minus sign: `k5^2 = (I3 - m5 (r5^2 - r_cw3 r5) - m4 (r4/l4) "
                "l5 (l5 - r_cw3))/m5`",
            )
        )
    return out


def _rrp_inertias(
    n: _Numbers, mm: MomentModel, values: dict[sp.Symbol, float], i3: float
) -> list[PaperComparison]:
    """Eqs. (53), (57): I3 and the radius of gyration of the RRP group's link."""
    fb, cw, link = n.fb, n.cw, n.cfg.link
    m2, m3, m4, m5 = n.m2, n.m3, n.m4, n.m5
    l2, r2, l3, r3, l4, r4, l3p = n.l2, n.r2, n.l3, n.r3, n.l4, n.r4, n.l3p
    out: list[PaperComparison] = []
    k3sq = n.six.body(fb.rocker).inertia / m3
    icw2 = cw[fb.rocker].mass * cw[fb.rocker].radius ** 2 if fb.rocker in cw else 0.0
    mcw3 = cw[link.name].mass if link.name in cw else 0.0
    printed_i3 = m3 * (k3sq + r3**2) + m2 * r2**2 / l2 * l3**2 + icw2 + (m4 + m5 + mcw3) * l3p**2
    out.append(
        _cmp(
            "eq. (53)",
            "I3",
            printed_i3,
            i3,
            "kg m^2",
            f"{M5}: `m2 (r2/l2) l3^2`, not `m2 r2^2/l2 l3^2`",
        )
    )
    k4 = float(mm.k_squared[link.name].xreplace(_floats(values)))
    rcw3 = cw[link.name].radius if link.name in cw else 0.0
    printed = (i3 - m4 * r4**2 - m5 * l4**2 - mcw3 * rcw3**2) / m4
    out.append(_cmp("eq. (57)", "k4^2", printed, k4, "m^2"))
    return out


def _inline(mech: Mechanism) -> bool:
    """All centres of mass and points on the body x-axes (the papers' in-line links)."""
    return all(b.com[1] == 0 and all(p[1] == 0 for _, p in b.points) for b in mech.moving_bodies)


def counterweight_comparisons(
    mech: Mechanism, requests: tuple[CounterweightRequest, ...], w: dict[str, complex]
) -> tuple[PaperComparison, ...]:
    """Evaluate the printed formulas on this mechanism where they apply (in-line four-bar
    and slider-crank with the standard frames) and compare with the derived values."""
    out: list[PaperComparison] = []
    if not _inline(mech) or len(mech.dyads) != 1 or len(mech.inputs) != 1:
        return ()
    d = mech.dyads[0]
    crank = mech.body(mech.input.body)
    l1 = (
        abs(crank.point(mech.joint(d.joint_link).point_on(crank.name))[0])
        if mech.joint(d.joint_link).other(d.link) == crank.name
        else None
    )
    if l1 is None:
        return ()
    link = mech.body(d.link)
    l2 = abs(link.point(mech.joint(d.middle).point_on(d.link))[0])
    r2 = link.com[0]
    m1, m2 = crank.mass, link.mass
    r1 = crank.com[0]
    rq = {r.body: r for r in requests}
    if d.kind == "RRR" and crank.name in rq and rq[crank.name].radius is not None:
        rcw1 = -float(rq[crank.name].radius or 0.0)
        printed = -(l1 / rcw1) * (m1 * r1 / l1 + m2 * (l2 - r2) / l2)
        derived = abs(w[crank.name]) / -rcw1
        out.append(
            PaperComparison(
                "eq. (23)",
                f"`m_cw1 = -(l1/r_cw1)(m1 r1/l1 + m2 (l2 - r2)/l2) = {printed:.6g} kg`",
                f"`m_cw1 = {derived:.6g} kg`",
                math.isclose(printed, derived, rel_tol=1e-9),
            )
        )
        rocker = mech.body(d.other)
        l3 = abs(rocker.point(mech.joint(d.middle).point_on(d.other))[0])
        if rocker.name in rq and rq[rocker.name].radius is not None:
            rcw3 = float(rq[rocker.name].radius or 0.0)
            printed3 = (m2 * r2 * l3 / l2 + rocker.mass * rocker.com[0]) / rcw3
            derived3 = abs(w[rocker.name]) / rcw3
            out.append(
                PaperComparison(
                    "eqs. (4)-(5)",
                    f"`m3 r3 = m2 r2 l3/l2` with the counterweight in `m3 r3`: "
                    f"`m_cw3 = {printed3:.6g} kg`",
                    f"`m_cw3 = {derived3:.6g} kg`",
                    math.isclose(printed3, derived3, rel_tol=1e-9),
                )
            )
    if d.kind == "RRP" and crank.name in rq and d.link in rq:
        slider = mech.body(d.other)
        rq2, rq1 = rq[d.link], rq[crank.name]
        if rq2.radius is not None and rq1.radius is not None:
            rcw2 = -rq2.radius / l2
            mcw2 = -(m2 * r2 / l2 + slider.mass) / rcw2
            rcw1 = -rq1.radius / l1
            mcw1 = -(m1 * r1 / l1 + m2 + mcw2 + slider.mass) / rcw1
            for ref, printed, body, name in (
                ("eq. (75)", mcw2, d.link, "m_cw2"),
                ("eq. (75)", mcw1, crank.name, "m_cw1"),
            ):
                derived = abs(w[body]) / float(rq[body].radius or 1.0)
                out.append(
                    PaperComparison(
                        ref,
                        f"`{name} = {printed:.6g} kg`",
                        f"`{name} = {derived:.6g} kg`",
                        math.isclose(printed, derived, rel_tol=1e-9),
                    )
                )
    return tuple(out)
