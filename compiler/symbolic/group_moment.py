"""The shaking moment of a force-balanced mechanism with an added Assur group, derived on
the angular-momentum builder (`compiler.model.planar_symbolic`): the radii of gyration
of the group's links that make the angular momentum constant.

H about the world origin is built from the IR, H = sum_k C_k omega_k, with the inertia of
each of the group's links written m k^2 and k^2 an unknown. The group's kinematic
identity (a relation between body angles that holds over its whole motion, so between
their angular velocities too; `KINEMATIC_IDENTITIES`, one entry per group kind) removes
the dependent angular velocity; what remains are angular velocities that vary
independently of each other over a motion. At constant input speed the input's term is
constant, so H is constant when the coefficient of every other independent angular
velocity vanishes: a linear system in the k^2, solved exactly (sympy). The coefficients
that carry no unknown (the coupler of the four-bar, a physical pendulum by eq. (28)) and
the configuration-dependent parts of every coefficient (the mass moments the
counterweights cancel) must vanish as well: they are evaluated, not assumed."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

from compiler.errors import PassOrderError
from compiler.ir.config import AssurGroupConfig
from compiler.ir.derivation import Equation, Step, SymbolInfo
from compiler.ir.mechanism import Mechanism
from compiler.ir.texnames import latex_symbol
from compiler.kinematics.four_bar import FourBar
from compiler.model.planar_symbolic import (
    AngularMomentum,
    angular_momentum,
    largest_varying,
    split_identity_residual,
)
from compiler.symbolic.planar import Symbols
from compiler.symbolic.subs import floats as _floats

# group kind -> the dependent body ("link" or "other") and its angular velocity from
# those of the rocker, the link and the other link of the group
Identity = tuple[str, Callable[[sp.Expr, sp.Expr, sp.Expr], sp.Expr]]

KINEMATIC_IDENTITIES: dict[str, Identity] = {
    # anti-parallelogram C-P2-P3-P1: theta3 - theta4 + theta5 = const (eq. 36)
    "RRR": ("link", lambda rocker, link, other: rocker + other),
    # Scott-Russell mechanism: theta4 = -theta3 + const (eq. 39)
    "RRP": ("link", lambda rocker, link, other: -rocker),
}

IDENTITY_TEXT = {
    "RRR": "the anti-parallelogram keeps `theta3 - theta4 + theta5` constant (eq. 36)",
    "RRP": "the Scott-Russell mechanism keeps `theta4 + theta3` constant (eq. 39)",
}

VARYING_REL = 1e-9  # configuration-dependent residue allowed after force balancing


@dataclass
class MomentModel:
    symbols: dict[str, SymbolInfo]
    steps: list[Step]
    k_squared: dict[str, sp.Expr]  # added body -> k^2 expression
    inertias: dict[str, sp.Expr]  # I3, I4 (, I5): coefficients of omega3, omega4 (, omega5)
    pendulum: sp.Expr  # k2^2 of eq. (28)
    momentum: AngularMomentum


def _dependent(
    cfg: AssurGroupConfig, rocker: str, omegas: dict[str, sp.Symbol]
) -> tuple[sp.Symbol, sp.Expr]:
    """The group's dependent angular velocity and its expression in the others."""
    if cfg.kind not in KINEMATIC_IDENTITIES:
        raise PassOrderError(f"no kinematic identity for an added {cfg.kind} group")
    dep, rule = KINEMATIC_IDENTITIES[cfg.kind]
    names = {"rocker": rocker, "link": cfg.link.name, "other": cfg.other.name}
    w = {k: omegas.get(v, sp.Integer(0)) for k, v in names.items()}
    return omegas[names[dep]], rule(w["rocker"], w["link"], w["other"])


def moment_model(
    six: Mechanism, fb: FourBar, cfg: AssurGroupConfig, check: bool = True
) -> MomentModel:
    """The k^2 of the group's links (symbolic in the design's numbers) that make H constant;
    `check`: the coefficients without unknowns and the configuration-dependent parts
    must vanish at the design's numbers (the alpha study probes without checking)."""
    if split_identity_residual() != 0:
        raise PassOrderError("split-link identity failed")
    sy = Symbols()
    group = (cfg.link.name, cfg.other.name)
    ksq = {
        b: sy.get(
            f"ksq_{b}",
            latex_symbol("k^{2}", b),
            f"squared radius of gyration of {b} (unknown)",
            None,
            "m^2",
        )
        for b in group
    }
    am = angular_momentum(six, sy)
    rep = {}
    for b in group:
        if f"I_{b}" in sy.info:
            rep[sy.info[f"I_{b}"].symbol] = sy.info[f"m_{b}"].symbol * ksq[b]
    for b in group:
        sy.info.pop(f"I_{b}", None)  # written m k^2: not a number of the design
    coeff = {b: c.xreplace(rep) for b, c in am.coefficients.items()}
    omegas = dict(am.omegas)
    w_dep, w_expr = _dependent(cfg, fb.rocker, omegas)
    dep = next(b for b, w in omegas.items() if w == w_dep)
    inputs = {im.body for im in six.inputs}
    independent = [b for b in omegas if b != dep and b not in inputs]
    # H = sum_k C_k omega_k with omega_dep = w_expr: the coefficient of each remaining omega
    conditions = {
        b: sp.expand(coeff[b] + coeff[dep] * sp.diff(w_expr, omegas[b])) for b in independent
    }
    unknowns = [ksq[b] for b in group if any(c.has(ksq[b]) for c in conditions.values())]
    eqs = [c for c in conditions.values() if c.has(*unknowns)]
    a, rhs = sp.linear_eq_to_matrix(eqs, unknowns)
    if a.shape[0] != a.shape[1] or a.det() == 0:
        raise PassOrderError("the moment conditions do not determine the radii of gyration")
    sol = dict(zip(unknowns, a.LUsolve(rhs), strict=True))
    values = _floats(sy.values())
    if check:
        scale = max(abs(float(c.xreplace(sol).xreplace(values))) for c in coeff.values())
        _check_vanishing(conditions, unknowns, am, values, scale)
    k_sq = {b: sp.expand(sol[ksq[b]]) for b in group if ksq[b] in sol}
    names = {fb.rocker: "I3", cfg.link.name: "I4"}
    if cfg.other.name in omegas:
        names[cfg.other.name] = "I5"
    inertias = {n: coeff[b] for b, n in names.items()}
    pend = _pendulum(sy, six, fb)
    steps = _steps(
        cfg, fb, pend, inertias, (w_dep, w_expr), [*sorted(inputs), *independent], conditions
    )
    steps.append(
        Step(
            "Radii of gyration of the added links",
            "Solved with sympy (a linear system in the `k^2`) from the conditions above.",
            tuple(Equation(ksq[b], e) for b, e in k_sq.items()),
        )
    )
    return MomentModel(sy.info, steps, k_sq, inertias, pend, am)


def _check_vanishing(
    conditions: dict[str, sp.Expr],
    unknowns: list[sp.Symbol],
    am: AngularMomentum,
    values: dict[sp.Symbol, float],
    scale: float,
) -> None:
    """At the design's numbers, the coefficients without unknowns and the configuration-
    dependent parts of H vanish (relative to `scale`): else the force balancing is wrong."""
    for b, c in conditions.items():
        if not c.has(*unknowns):
            left = abs(float(c.xreplace(values)))
            if left > VARYING_REL * scale:
                raise PassOrderError(
                    f"the coefficient of omega_{b} ({left:.3g} kg m^2) does not vanish"
                )
    vary = largest_varying(am, values)
    for b, v in vary.items():
        if v > VARYING_REL * scale:
            raise PassOrderError(
                f"the angular momentum keeps a configuration-dependent coefficient of "
                f"omega_{b} ({v:.3g} kg m^2) after force balancing"
            )


def _steps(
    cfg: AssurGroupConfig,
    fb: FourBar,
    pend: sp.Expr,
    inertias: dict[str, sp.Expr],
    dep: tuple[sp.Symbol, sp.Expr],
    omega_order: list[str],
    conditions: dict[str, sp.Expr],
) -> list[Step]:
    """The derivation's steps up to the solved radii: the pendulum coupler, H by
    coefficient, the group's kinematic identity and the conditions it leaves."""
    return [
        Step(
            "Physical pendulum coupler",
            "With `k2^2 = r2 (l2 - r2)` (eq. 28) the coupler's own coefficient vanishes: a "
            "floating link's momentum is that of masses `m (1 - lambda)` and `m lambda` at its "
            "joints plus `(I - m lambda (1 - lambda) l^2) omega`, `lambda = r/l` (an identity "
            "sympy checks), so the coupler is exactly two point masses at A (carried by the "
            "crank) and at B (carried by the rocker).",
            (Equation(sp.Symbol(f"ksq_{fb.coupler}"), pend, "eq. (28)"),),
        ),
        Step(
            "Angular momentum",
            "Angular momentum about the world origin of every mass of the design (links, "
            "counterweights), built from the mechanism: `H = sum_k C_k omega_k` (the "
            "configuration-dependent parts of the `C_k` carry the mass moments that the "
            "counterweights cancel, and vanish at the design's numbers). The coefficients "
            "of the rocker and of the group's links, with `I = m k^2` for the latter:",
            tuple(Equation(sp.Symbol(n), inertias[n]) for n in sorted(inertias)),
        ),
        Step(
            "Kinematic identity of the group",
            f"The {cfg.kind} group: {IDENTITY_TEXT.get(cfg.kind, '')}, so `{dep[0]} = {dep[1]}`. "
            "With it `H = "
            + " + ".join(f"C'_{b} omega_{b}" for b in omega_order)
            + "`; the input turns at constant speed, so H is constant when every other "
            "coefficient vanishes:",
            tuple(Equation(sp.Symbol(f"C'_{b}"), conditions[b]) for b in conditions),
        ),
    ]


def _pendulum(sy: Symbols, six: Mechanism, fb: FourBar) -> sp.Expr:
    """k2^2 = r2 (l2 - r2) of eq. (28), in symbols of the coupler's geometry."""
    l2 = sy.get(
        f"l_{fb.coupler}", latex_symbol("l", fb.coupler), "length A-B of the coupler", fb.l2, "m"
    )
    r2 = sy.get(
        f"r_{fb.coupler}",
        latex_symbol("r", fb.coupler),
        "distance A to the coupler's centre of mass",
        fb.r2,
        "m",
    )
    return r2 * (l2 - r2)
