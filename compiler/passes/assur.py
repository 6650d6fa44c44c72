"""Synthesis passes: complete shaking force and shaking moment balancing of an in-line
four-bar by an added class-two Assur group (Briot & Arakelian 2016, section 2).

- `AssurGroupInsertion` adds the group to the rocker at the free angle alpha (given, or
  chosen by the alpha study): an RRR group forming with the rocker the anti-parallelogram
  C-P2-P2'-P3 (l3' = l5, e = l4, eqs. 12-13, crossed assembly: ERRATA item 5), or an RRP
  group forming the Scott-Russell mechanism C-D-E (l3' = l4, eq. 38).
- The generic counterweight pass then cancels the shaking force (eqs. 21-26, 45-50).
- `MomentBalancing` makes the coupler a physical pendulum (eq. 28) and solves the radii of
  gyration of the added links so that the angular momentum is constant (eqs. 29-37, 52-57).

Angular momentum, as derived here with sympy: each binary link is dynamically replaced by
two point masses at its joints plus a residual inertia m (k^2 + r^2 - r l) (the identities
are checked symbolically); with the force-balancing counterweights every link pivoted to
ground carries a subsystem statically balanced about its pivot, so the angular momentum
about O is the sum of I_k * omega_k over the pivoted subsystems and the residual inertias.
With constant input speed the crank's term is constant; the kinematic identity of the added
group (theta3 - theta4 + theta5 = const for the anti-parallelogram, theta4 = -theta3 + const
for the Scott-Russell mechanism) turns the rest into I3 (omega3 - omega4 + omega5) or
(I3 - I4) omega3, which the radii of gyration make vanish.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import sympy as sp

from compiler.emit.escape import latex_symbol
from compiler.errors import DesignError
from compiler.ir.derivation import (
    Derivation,
    DesignValue,
    Equation,
    PaperComparison,
    Step,
    SymbolInfo,
)
from compiler.ir.mechanism import GROUND, AssemblyHint, Body, Counterweight, Joint, Mechanism
from compiler.ir.names import fresh
from compiler.ir.study import AlphaStudy
from compiler.kinematics import AssemblyFailure, drive, input_torque, solve
from compiler.passes.assembly import check_motion
from compiler.passes.base import PassOrderError, State
from compiler.passes.counterweights import _floats, moment_scale, solve_force
from compiler.passes.topology import decompose
from compiler.spec.config import AssurGroupConfig, CounterweightRequest

STUDY_GRID = 20001  # fine alpha grid for the admissible ranges (vectorised, cheap)
SINGULAR_MARGIN = 1e-6


def _c(p: tuple[float, float]) -> complex:
    return complex(p[0], p[1])


@dataclass(frozen=True)
class FourBar:
    """The base four-bar as the paper names it: crank 1 (O-A), coupler 2 (A-B), rocker 3
    (C-B), located in the IR."""

    crank: str
    coupler: str
    rocker: str
    joint_o: str
    joint_a: str
    joint_b: str
    joint_c: str
    c_world: complex  # C in the ground frame
    p_c: complex  # C in the rocker frame
    u_cb: complex  # unit C->B in the rocker frame
    u_base: complex  # unit O->C in the ground frame
    l2: float
    r2: float
    l3: float


def four_bar(mech: Mechanism, rocker: str) -> FourBar:
    if len(mech.dyads) != 1 or mech.dyads[0].kind != "RRR":
        raise DesignError(
            [
                mech.diagnostic(
                    "balance.strategy",
                    "the assur-* strategies balance an in-line four-bar: expected "
                    "one crank and one RRR loop (crank, coupler, rocker)",
                )
            ]
        )
    d = mech.dyads[0]
    jo = mech.joint(d.joint_other)
    if d.other != rocker or jo.other(rocker) != GROUND:
        raise DesignError(
            [
                mech.diagnostic(
                    "balance.group.attach_to",
                    f"must name the rocker of the four-bar ({d.other}), got {rocker}",
                )
            ]
        )
    coupler = mech.body(d.link)
    rk = mech.body(rocker)
    ground = mech.body(GROUND)
    a = _c(coupler.point(mech.joint(d.joint_link).point_on(d.link)))
    b = _c(coupler.point(mech.joint(d.middle).point_on(d.link)))
    l2 = abs(b - a)
    r2_vec = (_c(coupler.com) - a) * (b - a).conjugate() / l2
    if abs(r2_vec.imag) > 1e-12 * l2:
        raise DesignError(
            [
                mech.diagnostic(
                    f"mechanism.bodies.{d.link}.com",
                    "the coupler's centre of mass must lie on the "
                    "line A-B for the physical-pendulum condition (eq. 28)",
                )
            ]
        )
    p_c = _c(rk.point(jo.point_on(rocker)))
    p_b = _c(rk.point(mech.joint(d.middle).point_on(rocker)))
    inp = mech.joint(mech.input.joint)
    o = _c(ground.point(inp.point_on(GROUND)))
    c = _c(ground.point(jo.point_on(GROUND)))
    if abs(c - o) == 0:
        raise DesignError([mech.diagnostic("mechanism.bodies.ground", "O and C coincide")])
    return FourBar(
        crank=mech.input.body,
        coupler=d.link,
        rocker=rocker,
        joint_o=inp.name,
        joint_a=d.joint_link,
        joint_b=d.middle,
        joint_c=jo.name,
        c_world=c,
        p_c=p_c,
        u_cb=(p_b - p_c) / abs(p_b - p_c),
        u_base=(c - o) / abs(c - o),
        l2=l2,
        r2=r2_vec.real,
        l3=abs(p_b - p_c),
    )


@dataclass(frozen=True)
class GroupNames:
    attach_point: str  # P2 (RRR) or D (RRP), on the rocker
    middle: str  # P2' or E
    ground_point: str  # P3 or the guide point (at C)
    joint_attach: str
    joint_middle: str
    joint_ground: str


def insert_group(
    mech: Mechanism,
    fb: FourBar,
    cfg: AssurGroupConfig,
    alpha: float,
    inertia: dict[str, float] | None = None,
) -> tuple[Mechanism, GroupNames]:
    """The six-bar: `mech` plus the Assur group at `alpha`, decomposed. Radii of gyration of
    the added links come from `inertia` (body -> kg m^2, default 0 until solved)."""
    inertia = inertia or {}
    link, other = cfg.link, cfg.other
    # links and joints share one SDFormat namespace: the new joints avoid both
    jnames = {j.name for j in mech.joints} | {b.name for b in mech.bodies} | {link.name, other.name}
    pnames_r = {n for n, _ in mech.body(fb.rocker).points}
    pnames_g = {n for n, _ in mech.body(GROUND).points}
    rrr = cfg.kind == "RRR"
    names = GroupNames(
        attach_point=fresh(pnames_r, "P2" if rrr else "D"),
        middle="P2p" if rrr else "E",
        ground_point=fresh(pnames_g, "P3" if rrr else "G5"),
        joint_attach=fresh(jnames, "P2" if rrr else "D"),
        joint_middle=fresh(jnames, "P2p" if rrr else "E"),
        joint_ground=fresh(jnames, "P3" if rrr else "guide5"),
    )
    arm = other.length if rrr else link.length  # l3' = l5 (eq. 12) or l3' = l4 (eq. 38)
    p2 = fb.p_c + arm * fb.u_cb * cmath.exp(1j * alpha)
    bodies = []
    for b in mech.bodies:
        if b.name == fb.rocker:
            b = replace(b, points=b.points + ((names.attach_point, (p2.real, p2.imag)),))
        if b.is_ground:
            g = fb.c_world + (link.length * fb.u_base if rrr else 0)
            b = replace(b, points=b.points + ((names.ground_point, (g.real, g.imag)),))
        bodies.append(b)
    # the group's two revolute joints: to the rocker, and between its two links
    common = (
        Joint(
            names.joint_attach,
            "revolute",
            fb.rocker,
            names.attach_point,
            link.name,
            names.attach_point,
        ),
        Joint(names.joint_middle, "revolute", link.name, names.middle, other.name, names.middle),
    )
    bodies.append(
        Body(
            link.name,
            link.mass,
            (link.com, 0.0),
            inertia.get(link.name, 0.0),
            ((names.attach_point, (0.0, 0.0)), (names.middle, (link.length, 0.0))),
        )
    )
    if rrr:
        bodies.append(
            Body(
                other.name,
                other.mass,
                (other.com, 0.0),
                inertia.get(other.name, 0.0),
                ((names.ground_point, (0.0, 0.0)), (names.middle, (other.length, 0.0))),
            )
        )
        joints = (
            *common,
            Joint(
                names.joint_ground,
                "revolute",
                GROUND,
                names.ground_point,
                other.name,
                names.ground_point,
            ),
        )
    else:
        bodies.append(
            Body(
                other.name,
                other.mass,
                (0.0, 0.0),
                inertia.get(other.name, 0.0),
                ((names.middle, (0.0, 0.0)),),
            )
        )
        guide_dir = cmath.phase(fb.u_base) + cfg.guide_angle
        joints = (
            *common,
            Joint(
                names.joint_ground,
                "prismatic",
                GROUND,
                names.ground_point,
                other.name,
                names.middle,
                guide_dir,
            ),
        )
    # Closure of the added loop at the initial configuration: the crossed assembly for RRR
    # (ERRATA item 5), the Scott-Russell branch (E away from C) for RRP.
    base = solve(mech, drive.initial(mech))
    p2w = complex(base[fb.rocker].point(p2)[0][0])
    if rrr:
        p3w = fb.c_world + link.length * fb.u_base
        parallel = p2w + (p3w - fb.c_world)
        side_par = np.sign((np.conj(p3w - p2w) * (parallel - p2w)).imag)
        hint = AssemblyHint(
            names.joint_middle, int(-side_par) or 1, (names.joint_attach, names.joint_ground)
        )
    else:
        u = cmath.exp(1j * guide_dir)
        along = ((p2w - fb.c_world) * u.conjugate()).real
        hint = AssemblyHint(names.joint_middle, 1 if along >= 0 else -1)
    six = replace(
        mech,
        bodies=tuple(bodies),
        joints=mech.joints + joints,
        dyads=(),
        assembly=mech.assembly + (hint,),
    )
    return decompose(six), names


# ---- angular momentum: symbolic derivation ----------------------------------------------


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
    s3 = abs(_c(rocker.com) - fb.p_c)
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
        conds = [sp.Eq(i4, -i3), sp.Eq(i5, i3)]
        sol = sp.solve(conds, [k4s, k5s], dict=True, simplify=False, rational=False)[0]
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
        conds = [sp.Eq(i4, i3)]
        sol = sp.solve(conds, [k4s], dict=True, simplify=False, rational=False)[0]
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


# ---- the alpha study ---------------------------------------------------------------------


def _band(fb: FourBar, cfg: AssurGroupConfig, mech: Mechanism) -> tuple[tuple[float, float], ...]:
    """Alpha intervals (rad, in [0, 2 pi)) where the added group stays at least the
    spec's singularity margin away from its change point over the motion: RRR: C, P2, P3
    collinear; RRP: C-D perpendicular to the guide."""
    th = drive.cycle(mech, 3600)
    mo = solve(mech, th)
    phi = np.unwrap(mo[fb.rocker].angle) + cmath.phase(fb.u_cb)  # world angle of C->B
    lo, hi = float(phi.min()), float(phi.max())
    base = cmath.phase(fb.u_base)
    forbidden = base if cfg.kind == "RRR" else base + cfg.guide_angle + math.pi / 2
    margin = cfg.singularity_margin
    width = math.pi - (hi - lo) - 2 * margin
    if width <= 0:
        return ()
    out = []
    for k in (0, 1):
        a = (forbidden - lo + k * math.pi + margin) % (2 * math.pi)
        out.append((a, a + width))
    return tuple(sorted(out))


def _in_band(alpha: np.ndarray, band: tuple[tuple[float, float], ...]) -> np.ndarray:
    a = np.mod(alpha, 2 * np.pi)
    ok = np.zeros(a.shape, dtype=bool)
    for lo, hi in band:
        for shift in (0.0, 2 * np.pi, -2 * np.pi):
            ok |= (a + shift > lo + 1e-9) & (a + shift < hi - 1e-9)
    return ok


@dataclass
class Study:
    """Vectorised design functions of alpha for one spec (no sympy after construction)."""

    mech: Mechanism
    fb: FourBar
    cfg: AssurGroupConfig
    requests: tuple[CounterweightRequest, ...]
    names: GroupNames
    w: dict[str, Callable[..., Any]]  # body -> complex w(alpha)
    ksq: dict[str, Callable[..., Any]]  # body -> k^2(alpha)
    band: tuple[tuple[float, float], ...]

    def masses(self, alpha: np.ndarray) -> dict[str, np.ndarray]:
        out = {}
        for r in self.requests:
            wa = self.w[r.body](alpha)
            out[r.body] = (
                np.full(np.shape(alpha), r.mass)
                if r.mass is not None
                else np.abs(wa) / float(r.radius or 1.0)
            )
        return out

    def k_squared(self, alpha: np.ndarray) -> dict[str, np.ndarray]:
        ms = self.masses(alpha)
        return {b: f(alpha, ms) for b, f in self.ksq.items()}

    def design(self, alpha: float) -> Mechanism:
        """The balanced six-bar at `alpha` (counterweights and inertias from the closed forms)."""
        a = np.array([alpha])
        ks = {b: float(v[0]) for b, v in self.k_squared(a).items()}
        ms = {b: float(v[0]) for b, v in self.masses(a).items()}
        bodies = {self.cfg.link.name: self.cfg.link, self.cfg.other.name: self.cfg.other}
        inertia = {b: bodies[b].mass * ks[b] for b in ks}
        six, _ = insert_group(self.mech, self.fb, self.cfg, alpha, inertia)
        cws = []
        for r in self.requests:
            wv = complex(self.w[r.body](a)[0])
            if abs(wv) <= 1e-12 * moment_scale(self.mech):  # relative: scale invariance
                continue
            radius = abs(wv) / ms[r.body]
            d = wv / abs(wv)
            cws.append(
                Counterweight(
                    f"{r.body}__cw",
                    r.body,
                    (radius * d.real, radius * d.imag),
                    ms[r.body],
                    ms[r.body] * r.radius_of_gyration**2,
                    radius,
                )
            )
        return six.with_counterweights(tuple(cws), f"{self.mech.name}_balanced")

    def peak_torque(self, alpha: float, samples: int) -> float:
        m = self.design(alpha)
        th = drive.cycle(m, samples)
        try:
            mo = solve(m, th)
        except AssemblyFailure:
            return math.nan
        if any(c.min() < SINGULAR_MARGIN for c in mo.conditioning.values()):
            return math.nan
        return float(np.max(np.abs(input_torque(m, mo))))


def build_study(
    mech: Mechanism, cfg: AssurGroupConfig, requests: tuple[CounterweightRequest, ...]
) -> Study:
    fb = four_bar(mech, cfg.attach_to)
    band = _band(fb, cfg, mech)
    probe_alpha = (band[0][0] + band[0][1]) / 2 if band else math.pi / 2
    six, names = insert_group(mech, fb, cfg, probe_alpha)
    xs, ys = f"x_{names.attach_point}_{fb.rocker}", f"y_{names.attach_point}_{fb.rocker}"
    fs = solve_force(six, requests, frozenset({xs, ys}))
    arm = cfg.other.length if cfg.kind == "RRR" else cfg.link.length
    sx, sy_ = fs.sy.info[xs].symbol, fs.sy.info[ys].symbol
    cw_syms = [fs.cw_mass[r.body] for r in requests]
    fixed = {k: v for k, v in fs.values.items() if k not in (sx, sy_, *cw_syms)}
    w_fn: dict[str, Callable[..., Any]] = {}
    raw = {}
    for r in requests:
        wx, wy = fs.unknowns[r.body]
        expr = (fs.sol[wx] + sp.I * fs.sol[wy]).xreplace(_floats(fixed))
        raw[r.body] = sp.lambdify((sx, sy_, *cw_syms), expr, "numpy")

    req = {r.body: r for r in requests}

    def make_w(body: str) -> Callable[..., Any]:
        def w_of(alpha: np.ndarray) -> np.ndarray:
            p = fb.p_c + arm * fb.u_cb * np.exp(1j * np.asarray(alpha, dtype=float))
            masses = {b: np.zeros(np.shape(alpha)) + (req[b].mass or 0.0) for b in req}
            out = np.zeros(np.shape(alpha), dtype=complex)
            for _ in range(len(req) + 2):  # fixed point of the counterweight masses
                vals = {
                    b: np.asarray(raw[b](p.real, p.imag, *[masses[c] for c in req])) + 0j
                    for b in req
                }
                for b in req:
                    if req[b].mass is None:
                        masses[b] = np.abs(vals[b]) / float(req[b].radius or 1.0)
                out = vals[body]
            return np.broadcast_to(out, np.shape(alpha)).copy()

        return w_of

    for r in requests:
        w_fn[r.body] = make_w(r.body)
    cw_probe = {c.body: c for c in _probe_cws(fs, requests)}
    mm = moment_model(six, fb, cfg, cw_probe)
    ksq_fn: dict[str, Callable[..., Any]] = {}
    cw_mass_names = {f"mcw_{r.body}": r.body for r in requests}
    for body, expr in mm.k_squared.items():
        free = sorted(expr.free_symbols, key=lambda s: s.name)
        dyn = [s for s in free if s.name in cw_mass_names]
        consts = {s: float(mm.symbols[s.name].value or 0.0) for s in free if s not in dyn}
        f = sp.lambdify(dyn, expr.xreplace(_floats(consts)), "numpy")

        def k_of(
            alpha: np.ndarray, masses: dict[str, np.ndarray], f: Any = f, dyn: list[sp.Symbol] = dyn
        ) -> np.ndarray:
            v = f(*[masses[cw_mass_names[s.name]] for s in dyn])
            return np.broadcast_to(np.asarray(v, dtype=float), np.shape(alpha)).copy()

        ksq_fn[body] = k_of
    return Study(mech, fb, cfg, requests, names, w_fn, ksq_fn, band)


def _probe_cws(fs: Any, requests: tuple[CounterweightRequest, ...]) -> list[Counterweight]:
    out = []
    for r in requests:
        w = fs.numeric[r.body]
        mass = fs.values[fs.cw_mass[r.body]]
        if mass <= 0:
            continue
        radius = abs(w) / mass
        out.append(
            Counterweight(
                f"{r.body}__cw", r.body, (radius, 0.0), mass, mass * r.radius_of_gyration**2, radius
            )
        )
    return out


def _intervals(alpha: np.ndarray, ok: np.ndarray) -> list[tuple[int, int]]:
    runs, start = [], None
    for i, v in enumerate(ok):
        if v and start is None:
            start = i
        if not v and start is not None:
            runs.append((start, i - 1))
            start = None
    if start is not None:
        runs.append((start, len(ok) - 1))
    return runs


@dataclass(frozen=True)
class Sweep:
    alpha: np.ndarray
    geometric: np.ndarray
    admissible: np.ndarray
    k_squared: dict[str, np.ndarray]
    masses: dict[str, np.ndarray]
    peak_torque: np.ndarray


def run_study(
    study: Study,
    samples: int,
    points: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> Sweep:
    """Sweep `points` alpha values over [0, 2 pi): admissibility and peak input torque."""
    n = points or study.cfg.sweep_points
    alpha = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    geometric = _in_band(alpha, study.band)
    ks = study.k_squared(alpha)
    ms = study.masses(alpha)
    admissible = geometric.copy()
    for v in ks.values():
        admissible &= v > 0
    for v in ms.values():
        admissible &= v > 0
    torque = np.full(n, np.nan)
    for i in range(n):
        if admissible[i]:
            torque[i] = study.peak_torque(float(alpha[i]), samples)
            if not math.isfinite(torque[i]):
                admissible[i] = False
        if progress is not None:
            progress(1)
    return Sweep(alpha, geometric, admissible, ks, ms, torque)


def admissible_ranges(study: Study) -> tuple[tuple[float, float], ...]:
    """Admissible alpha intervals (rad) on a fine grid; an interval through 0 is returned
    as (lo, hi) with hi > 2 pi."""
    alpha = np.linspace(0.0, 2 * np.pi, STUDY_GRID)
    ok = _in_band(alpha, study.band)
    for v in study.k_squared(alpha).values():
        ok &= v > 0
    for v in study.masses(alpha).values():
        ok &= v > 0
    runs = [
        (float(alpha[max(i - 1, 0)]), float(alpha[min(j + 1, len(alpha) - 1)]))
        for i, j in _intervals(alpha, ok)
    ]
    if len(runs) > 1 and ok[0] and ok[-1]:
        first, last = runs[0], runs[-1]
        runs = [*runs[1:-1], (last[0], first[1] + 2 * np.pi)]
    return tuple(sorted(runs))


def _golden(f: Callable[[float], float], a: float, b: float, iters: int = 22) -> float:
    """Minimum of a unimodal f on [a, b]: 22 golden steps shrink a 4 deg bracket below
    0.001 deg, finer than the 0.01 deg the optimum is rounded to."""
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(iters):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    return (a + b) / 2


def fmt_ranges(ranges: tuple[tuple[float, float], ...]) -> str:
    if not ranges:
        return "none"

    def one(a: float, b: float) -> str:
        lo, hi = math.degrees(a), math.degrees(b)
        if hi > 360.0:
            return f"{lo:.1f} deg to {hi - 360.0:.1f} deg (through 0 deg)"
        return f"{lo:.1f} deg to {hi:.1f} deg"

    return " or ".join(one(a, b) for a, b in ranges)


def refine_optimum(study: Study, sw: Sweep, samples: int) -> float | None:
    """Alpha of lowest peak input torque: the best grid value of the sweep, refined by a
    golden-section search between its neighbours (inadmissible alpha counts as +inf),
    rounded to 0.01 deg."""
    alpha, admissible, torque = sw.alpha, sw.admissible, sw.peak_torque
    if not admissible.any():
        return None
    i = int(np.nanargmin(np.where(admissible, torque, np.nan)))
    lo = float(alpha[i - 1]) if i > 0 else float(alpha[i]) - (alpha[1] - alpha[0])
    hi = float(alpha[i + 1]) if i + 1 < len(alpha) else float(alpha[i]) + (alpha[1] - alpha[0])

    def f(a: float) -> float:
        if not _admissible_at(study, a):
            return math.inf
        v = study.peak_torque(a, samples)
        return v if math.isfinite(v) else math.inf

    optimum = _golden(f, lo, hi)
    # A designer builds alpha to a hundredth of a degree; rounding also keeps the
    # emitted design free of the search's last digits.
    rounded = math.radians(round(math.degrees(optimum), 2))
    if math.isfinite(f(rounded)):
        optimum = rounded
    if not math.isfinite(f(optimum)) or f(optimum) > torque[i]:
        optimum = float(alpha[i])
    return optimum % (2 * math.pi)


def alpha_study(
    study: Study, samples: int, progress: Callable[[int], None] | None = None
) -> AlphaStudy:
    cfg = study.cfg
    sw = run_study(study, samples, progress=progress)
    alpha, admissible, torque = sw.alpha, sw.admissible, sw.peak_torque
    ranges = admissible_ranges(study)
    optimum = refine_optimum(study, sw, samples)
    chosen = cfg.alpha if cfg.alpha is not None else optimum
    if chosen is None:
        chosen = math.nan
    return AlphaStudy(
        cfg.kind,
        alpha,
        sw.geometric,
        admissible,
        sw.k_squared,
        sw.masses,
        torque,
        ranges,
        study.band,
        float(chosen),
        optimum,
    )


def _admissible_at(study: Study, alpha: float) -> bool:
    a = np.array([alpha])
    if not _in_band(a, study.band)[0]:
        return False
    return all(v[0] > 0 for v in study.k_squared(a).values()) and all(
        v[0] > 0 for v in study.masses(a).values()
    )


def check_alpha(
    mech: Mechanism, study: Study, ranges: tuple[tuple[float, float], ...], alpha: float
) -> None:
    """DesignError naming the violated condition and the admissible range."""
    a = np.array([alpha])
    deg = math.degrees(alpha)
    where = "balance.group.alpha"
    admissible = f"admissible alpha: {fmt_ranges(ranges)}"
    if not _in_band(a, study.band)[0]:
        margin = math.degrees(study.cfg.singularity_margin)
        what = (
            f"C, P2 and P3 come within {margin:g} deg of collinear (the change point of the "
            "anti-parallelogram)"
            if study.cfg.kind == "RRR"
            else f"C-D comes within {margin:g} deg of perpendicular to the slider guide (the "
            "singular configuration of the Scott-Russell mechanism)"
        )
        raise DesignError(
            [
                mech.diagnostic(
                    where, f"alpha = {deg:.2f} deg: during the motion {what}; {admissible}"
                )
            ]
        )
    eqn = {
        study.cfg.link.name: "eq. (33)" if study.cfg.kind == "RRR" else "eq. (57)",
        study.cfg.other.name: "eq. (34)",
    }
    for body, v in study.k_squared(a).items():
        if v[0] <= 0:
            raise DesignError(
                [
                    mech.diagnostic(
                        where,
                        (
                            f"alpha = {deg:.2f} deg gives k^2 = {v[0]:.6g} m^2 <= 0 for {body} "
                            f"({eqn.get(body, '')}): no radius of gyration balances the moment; "
                            f"{admissible}, or change the mass or length of {body}"
                        ),
                    )
                ]
            )
    for body, v in study.masses(a).items():
        if v[0] <= 0:
            raise DesignError(
                [
                    mech.diagnostic(
                        where,
                        (f"alpha = {deg:.2f} deg needs no counterweight on {body}; {admissible}"),
                    )
                ]
            )


# ---- passes ------------------------------------------------------------------------------


def prepare_four_bar(mech: Mechanism, cfg: AssurGroupConfig) -> Mechanism:
    """The four-bar with its coupler a physical pendulum (eq. 28): set, or required."""
    if cfg.coupler_pendulum == "set":
        fb = four_bar(mech, cfg.attach_to)
        if not 0 < fb.r2 < fb.l2:
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.bodies.{fb.coupler}.com",
                        "the coupler cannot be a physical pendulum "
                        "(eq. 28: k2^2 = r2 (l2 - r2)) with its centre of mass at "
                        f"r2 = {fb.r2:.6g} m outside A-B "
                        f"(l2 = {fb.l2:.6g} m)",
                    )
                ]
            )
        k2sq = fb.r2 * (fb.l2 - fb.r2)
        bodies = tuple(
            replace(b, inertia=b.mass * k2sq) if b.name == fb.coupler else b for b in mech.bodies
        )
        mech = replace(mech, bodies=bodies)
    else:
        fb = four_bar(mech, cfg.attach_to)
        c = mech.body(fb.coupler)
        need = fb.r2 * (fb.l2 - fb.r2)
        if not math.isclose(c.inertia / c.mass, need, rel_tol=1e-9, abs_tol=1e-15 * fb.l2**2):
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.bodies.{fb.coupler}",
                        f"the coupler is not a physical pendulum (eq. 28): k2^2 = "
                        f"{c.inertia / c.mass:.6g} m^2, needs r2 (l2 - r2) = {need:.6g} m^2 "
                        f"(k2 = {math.sqrt(max(need, 0)):.6g} m)",
                    )
                ]
            )
    return mech


@dataclass(frozen=True)
class AssurGroupInsertion:
    name: str = "assur-group"

    def apply(self, state: State) -> State:
        if not state.assembled or state.original is not None:
            raise PassOrderError("the Assur group is added to the assembled original four-bar")
        cfg = state.spec.balance.assur
        if cfg is None:
            raise PassOrderError("assur strategy without a group")
        mech = prepare_four_bar(state.mechanism, cfg)
        study_obj = build_study(mech, cfg, state.spec.balance.counterweights)
        samples = state.spec.verify.samples
        st = alpha_study(study_obj, samples)
        if cfg.alpha is None and st.optimum is None:
            raise DesignError(
                [
                    mech.diagnostic(
                        "balance.group.alpha",
                        "no admissible alpha: every alpha reaches a singular "
                        "configuration or needs a negative radius of gyration squared; change the "
                        "group's masses or lengths",
                    )
                ]
            )
        check_alpha(mech, study_obj, st.ranges, st.chosen)
        # The six-bar with the added group, inertias of the added links still unknown.
        six, _ = insert_group(mech, study_obj.fb, cfg, st.chosen)
        check_motion(six)
        return replace(state, mechanism=six, original=state.mechanism, study=st)


@dataclass(frozen=True)
class MomentBalancing:
    name: str = "moment-balancing"

    def apply(self, state: State) -> State:
        if state.derivation is None or state.study is None or state.original is None:
            raise PassOrderError("moment balancing runs after the group and counterweights")
        cfg = state.spec.balance.assur
        assert cfg is not None
        six = state.mechanism
        fb = four_bar(state.original, cfg.attach_to)
        cw = {c.body: c for c in six.counterweights}
        mm = moment_model(six, fb, cfg, cw)
        values = {i.symbol: i.value for i in mm.symbols.values() if i.value is not None}
        ksq = {b: float(e.xreplace(_floats(values))) for b, e in mm.k_squared.items()}
        for b, v in ksq.items():
            if not (v > 0 and math.isfinite(v)):
                raise DesignError(
                    [
                        six.diagnostic(
                            "balance.group.alpha",
                            (
                                f"k^2 = {v:.6g} m^2 <= 0 for {b}: no radius of gyration balances "
                                "the "
                                f"moment; admissible alpha: {fmt_ranges(state.study.ranges)}"
                            ),
                        )
                    ]
                )
        bodies = tuple(
            replace(b, inertia=b.mass * ksq[b.name]) if b.name in ksq else b for b in six.bodies
        )
        # the coupler's inertia as set (eq. 28) is already in the mechanism
        balanced = replace(six, bodies=bodies)
        deriv = state.derivation
        st = state.study
        results = (
            list(deriv.results)
            + [
                DesignValue(
                    f"radius_of_gyration.{b}",
                    math.sqrt(v),
                    "m",
                    f"radius of gyration of {b} (moment balance)",
                )
                for b, v in ksq.items()
            ]
            + [
                DesignValue(f"radius_of_gyration_squared.{b}", v, "m^2", f"k^2 of {b}")
                for b, v in ksq.items()
            ]
            + [
                DesignValue(
                    "alpha",
                    math.degrees(st.chosen),
                    "deg",
                    "free angle of the added group",
                    paper=None,
                ),
                DesignValue(
                    "inertia.I3",
                    float(mm.inertias["I3"].xreplace(_floats(values))),
                    "kg m^2",
                    "equivalent inertia of the rocker subsystem about C",
                ),
            ]
        )
        if st.optimum is not None:
            results.append(
                DesignValue(
                    "alpha.optimum",
                    math.degrees(st.optimum),
                    "deg",
                    "alpha of lowest peak input torque",
                )
            )
        coupler = balanced.body(fb.coupler)
        given = state.original.body(fb.coupler)
        results.append(
            DesignValue(
                f"radius_of_gyration.{fb.coupler}",
                coupler.radius_of_gyration,
                "m",
                f"radius of gyration of the coupler {fb.coupler}: physical pendulum, eq. (28)"
                + (
                    f" (set; the spec gave {given.radius_of_gyration:.6g} m)"
                    if not math.isclose(coupler.inertia, given.inertia, rel_tol=1e-12)
                    else " (as given)"
                ),
            )
        )
        for n, (lo, hi) in enumerate(st.ranges):
            results.append(
                DesignValue(
                    f"alpha.admissible.{n}.from",
                    round(math.degrees(lo), 3),
                    "deg",
                    "admissible alpha interval: start",
                )
            )
            results.append(
                DesignValue(
                    f"alpha.admissible.{n}.to",
                    round(math.degrees(hi), 3),
                    "deg",
                    "admissible alpha interval: end (> 360: through 0)",
                )
            )
        ranges_text = fmt_ranges(st.ranges)
        steps = (
            deriv.steps
            + tuple(mm.steps)
            + (
                Step(
                    "Admissible free angle",
                    f"The added group stays away from its singular configuration for alpha in "
                    f"{fmt_ranges(st.band)}; with every radius of gyration squared and every "
                    f"counterweight mass positive as well, the admissible alpha is {ranges_text}.",
                ),
            )
        )
        symbols = {i.symbol.name: i for i in deriv.symbols}
        for name, info in mm.symbols.items():
            symbols.setdefault(name, info)
        derivation = Derivation(
            strategy=state.spec.balance.strategy,
            summary=(
                "Complete shaking force and shaking moment balancing by an added "
                f"{cfg.kind} Assur group (Briot & Arakelian 2016, section 2)."
            ),
            symbols=tuple(symbols[k] for k in sorted(symbols)),
            steps=steps,
            results=tuple(results),
            comparisons=deriv.comparisons
            + _paper_comparisons(balanced, fb, cfg, st.chosen, mm, values),
        )
        return replace(state, mechanism=balanced, derivation=derivation)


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
        f"{what} = {printed_form + ' = ' if printed_form else ''}{printed:.6g} {unit}".strip(),
        f"{what} = {derived_form + ' = ' if derived_form else ''}{derived:.6g} {unit}".strip(),
        agrees,
        note if not agrees else (note + " (same value here)" if note else ""),
    )


def _paper_comparisons(
    six: Mechanism,
    fb: FourBar,
    cfg: AssurGroupConfig,
    alpha: float,
    mm: MomentModel,
    values: dict[sp.Symbol, float],
) -> tuple[PaperComparison, ...]:
    """The printed equations of section 2, evaluated on this design, against the derived
    values. A disagreement names the ERRATA item that explains it."""
    crank, coupler, rocker = six.body(fb.crank), six.body(fb.coupler), six.body(fb.rocker)
    cw = {c.body: c for c in six.counterweights}
    a_pt = _c(crank.point(six.joint(fb.joint_a).point_on(fb.crank)))
    o_pt = _c(crank.point(six.joint(fb.joint_o).point_on(fb.crank)))
    l1 = abs(a_pt - o_pt)
    r1 = ((_c(crank.com) - o_pt) * (a_pt - o_pt).conjugate() / l1).real
    m1, m2, m3 = crank.mass, coupler.mass, rocker.mass
    l2, r2, l3 = fb.l2, fb.r2, fb.l3
    s3 = (_c(rocker.com) - fb.p_c) * fb.u_cb.conjugate()
    r3, beta = abs(s3), cmath.phase(s3) if abs(s3) > 0 else 0.0
    link, other = cfg.link, cfg.other
    m4, r4, l4, m5 = link.mass, link.com, link.length, other.mass
    rrr = cfg.kind == "RRR"
    l3p = other.length if rrr else link.length
    out: list[PaperComparison] = []
    eq = ("(23)", "(24)", "(25)", "(26)") if rrr else ("(47)", "(48)", "(49)", "(50)")
    if fb.crank in cw:
        r_cw1 = -cw[fb.crank].radius
        printed = -(l1 / r_cw1) * (m1 * r1 / l1 + m2 * (l2 - r2) / l2)
        out.append(_cmp(f"eq. {eq[0]}", "m_cw1", printed, cw[fb.crank].mass, "kg"))
    load = m4 * (1 - r4 / l4) if rrr else m4 + m5  # printed load of link 3 at P2 / D
    if fb.rocker in cw:
        c2 = cw[fb.rocker]
        pos = (_c(c2.position) - fb.p_c) * fb.u_cb.conjugate()
        gamma = cmath.phase(pos)
        num = m3 * r3 * math.sin(beta) + load * l3p * math.sin(alpha)
        den_printed = m2 * l3 * r2 / l2 + m3 * r3 * math.cos(beta) + load * l3p * math.sin(alpha)
        note = "ERRATA item 1: the denominator's last term has cos(alpha), not sin(alpha)"
        if not rrr:
            note += "; item 1b: the load at D is m4 + m5 + m_cw3"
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
                "" if rrr else "ERRATA item 1b: the load at D is m4 + m5 + m_cw3",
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
    i3 = float(mm.inertias["I3"].xreplace(_floats(values)))
    k3sq = rocker.inertia / m3
    icw2 = cw[fb.rocker].mass * cw[fb.rocker].radius ** 2 if fb.rocker in cw else 0.0
    if rrr:
        printed_i3 = m3 * (k3sq + r3**2) + m2 * r2 / l2 * l3**2 + icw2 + m4 * (l4 - r4) / l4 * l3**2
        out.append(
            _cmp(
                "eq. (30)",
                "I3",
                printed_i3,
                i3,
                "kg m^2",
                "ERRATA item 3: the last term has l3'^2 (P2 lies at l3' from C)",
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
                "ERRATA item 2: I3 is divided by m4",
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
                    "not in ERRATA.md: from I5 = I3 with eq. (32), the terms other than I3 "
                    "enter with a minus sign: k5^2 = (I3 - m5 (r5^2 - r_cw3 r5) - m4 (r4/l4) "
                    "l5 (l5 - r_cw3))/m5",
                )
            )
    else:
        mcw3 = cw[link.name].mass if link.name in cw else 0.0
        printed_i3 = (
            m3 * (k3sq + r3**2) + m2 * r2**2 / l2 * l3**2 + icw2 + (m4 + m5 + mcw3) * l3p**2
        )
        out.append(
            _cmp(
                "eq. (53)",
                "I3",
                printed_i3,
                i3,
                "kg m^2",
                "ERRATA item 4: m2 (r2/l2) l3^2, not m2 r2^2/l2 l3^2",
            )
        )
        k4 = float(mm.k_squared[link.name].xreplace(_floats(values)))
        rcw3 = cw[link.name].radius if link.name in cw else 0.0
        printed = (i3 - m4 * r4**2 - m5 * l4**2 - mcw3 * rcw3**2) / m4
        out.append(_cmp("eq. (57)", "k4^2", printed, k4, "m^2"))
    return tuple(out)
