"""The shaking-force linear system of the counterweight synthesis
(compiler/passes/counterweights.py): the mass moment's coefficients, each counterweight's
unknown mass moment about its body's pivot, the exact solve and its feasibility checks
(reachable radius, finite masses)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy as sp

from compiler.errors import DesignError
from compiler.ir.config import CounterweightRequest
from compiler.ir.derivation import (
    Equation,
)
from compiler.ir.mechanism import Mechanism
from compiler.ir.texnames import latex_symbol
from compiler.model.planar_symbolic import mass_moment
from compiler.passes.base import PassOrderError
from compiler.passes.counterweight_mass import (
    MassOrderCycle,
    least_radius,
    mass_for_radius,
    solve_masses,
    solve_order,
)
from compiler.symbolic.planar import PlanarModel as _Model
from compiler.symbolic.planar import Symbols as _Symbols
from compiler.symbolic.planar import body_point as _point
from compiler.symbolic.planar import build_model as _model
from compiler.symbolic.subs import floats as _floats

ZERO_TOL = 1e-12  # |w| below this times moment_scale (kg m) needs no counterweight


def _c(p: tuple[float, float]) -> complex:
    return complex(p[0], p[1])


class _Underdetermined(Exception):
    def __init__(self, free: list[sp.Symbol]):
        self.free = free


def _solve_linear(eqs: list[sp.Expr], unk: list[sp.Symbol]) -> list[dict[sp.Symbol, sp.Expr]]:
    """The unique solution of the linear system, or [] (none). Redundant equations are
    fine as long as the solution satisfies all of them; unknowns left free raise
    _Underdetermined with them."""
    if not unk:
        return []
    a, b = sp.linear_eq_to_matrix(eqs, unk)
    sols = sp.linsolve((a, b), unk)
    if not sols:
        return []
    (vec,) = tuple(sols)
    free = sorted({s for v in vec for s in v.free_symbols & set(unk)}, key=str)
    if free:
        raise _Underdetermined(free)
    return [dict(zip(unk, vec, strict=True))]


def _coefficient_equations(
    sy: _Symbols, variables: list[sp.Symbol], coeffs: list[sp.Expr]
) -> tuple[Equation, ...]:
    """K_v = (coefficient of the independent quantity v in the total mass moment)."""
    return tuple(
        Equation(
            sy.get(
                f"K_{v}",
                latex_symbol("K", str(v)),
                f"coefficient of `{v}` in the mass moment",
                None,
                "kg m",
                real=False,
            ),
            c,
        )
        for v, c in zip(variables, coeffs, strict=True)
    )


def _mass_symbols(mech: Mechanism, sy: _Symbols) -> dict[str, tuple[sp.Symbol, sp.Expr]]:
    out: dict[str, tuple[sp.Symbol, sp.Expr]] = {}
    for b in mech.moving_bodies:
        m = sy.get(f"m_{b.name}", latex_symbol("m", b.name), f"mass of {b.name}", b.mass, "kg")
        com = sy.planar(
            b.com,
            f"S_{b.name}",
            (latex_symbol("x^{S}", b.name), latex_symbol("y^{S}", b.name)),
            f"the centre of mass of {b.name} (body frame)",
        )
        out[b.name] = (m, com)
    return out


@dataclass
class ForceSolution:
    """The solved force-balancing conditions, symbolic and numeric (for sweeps that vary
    geometry without re-deriving: lambdify `sol` over the symbols kept symbolic)."""

    sy: _Symbols
    model: _Model
    total: sp.Expr
    variables: list[sp.Symbol]
    coeffs: list[sp.Expr]
    unknowns: dict[str, tuple[sp.Symbol, sp.Symbol]]
    cw_mass: dict[str, sp.Symbol]
    sol: dict[sp.Symbol, sp.Expr]
    values: dict[sp.Symbol, float]  # every numeric value, solved counterweight masses included
    numeric: dict[str, complex]  # counterweight mass moment per body (body frame)


def solve_force(
    mech: Mechanism,
    requests: tuple[CounterweightRequest, ...],
    symbolic: frozenset[str] = frozenset(),
) -> ForceSolution:
    """Derive and solve the force-balancing conditions. `symbolic` names symbols (e.g.
    "x_P2_rocker") that stay symbols even where their value is zero."""
    sy = _Symbols(symbolic)
    model = _model(mech, sy)
    _mass_symbols(mech, sy)  # the bodies' symbols first (their order in the record)
    unknowns, cw_mass = _unknowns(sy, model, requests)
    sy.get("M", "M", "total mass of the moving links", None, "kg")
    sy.get(
        "r_G",
        r"\mathbf{r}_{G}",
        "world position of the total centre of mass",
        None,
        "m",
        real=False,
    )
    terms = _mass_moment_terms(mech, sy, model, unknowns, cw_mass)
    total = sp.expand(sp.Add(*terms))
    variables = [v for v, _ in model.independent]
    coeffs = [sp.expand(sp.diff(total, v)) for v in variables]
    constant = sp.expand(total.xreplace({v: sp.Integer(0) for v in variables}))
    residual = sp.expand(
        total - constant - sum(c * v for c, v in zip(coeffs, variables, strict=True))
    )
    if residual != 0:
        raise PassOrderError("mass moment is not linear in the independent vectors")
    sol = _solve_conditions(mech, sy, model, coeffs, unknowns)
    values = sy.values()
    masses_now, numeric = _counterweight_masses(
        mech, model, requests, unknowns, cw_mass, sol, values
    )
    for bn in unknowns:
        values[cw_mass[bn]] = masses_now[bn]
    _check_cancelled(
        mech, model, coeffs, sol, values, moment_scale(mech, masses_now, numeric), unknowns
    )
    return ForceSolution(
        sy, model, total, variables, coeffs, unknowns, cw_mass, sol, values, numeric
    )


Unknowns = dict[str, tuple[sp.Symbol, sp.Symbol]]


def _unknowns(
    sy: _Symbols, model: _Model, requests: tuple[CounterweightRequest, ...]
) -> tuple[Unknowns, dict[str, sp.Symbol]]:
    """Per requested counterweight its mass moment (w_x, w_y) about its body's pivot and
    its mass, as symbols."""
    unknowns: dict[str, tuple[sp.Symbol, sp.Symbol]] = {}
    cw_mass: dict[str, sp.Symbol] = {}
    for r in requests:
        about = f"about its point {model.pivot[r.body]}"
        unknowns[r.body] = (
            sy.get(
                f"wx_{r.body}",
                latex_symbol("w^{x}", r.body),
                f"x of the counterweight mass moment on {r.body} {about} (body frame)",
                None,
                "kg m",
            ),
            sy.get(
                f"wy_{r.body}",
                latex_symbol("w^{y}", r.body),
                f"y of the counterweight mass moment on {r.body} {about} (body frame)",
                None,
                "kg m",
            ),
        )
        # The counterweight's mass rides with its body's pivot P (a point of the bodies
        # placed before): m_cw (z_b + p_P e_b) + w_b e_b, w_b its mass moment about P.
        cw_mass[r.body] = sy.get(
            f"mcw_{r.body}",
            latex_symbol("m^{cw}", r.body),
            f"mass of the counterweight on {r.body}",
            None,
            "kg",
        )
    return unknowns, cw_mass


def _mass_moment_terms(
    mech: Mechanism,
    sy: _Symbols,
    model: _Model,
    unknowns: Unknowns,
    cw_mass: dict[str, sp.Symbol],
) -> list[sp.Expr]:
    """The terms of the total mass moment M r_G: the mechanism's (compiler/model/
    planar_symbolic.py) and the unknown counterweights'."""
    if any(b.counterweights for b in mech.moving_bodies if b.name in unknowns):
        raise PassOrderError("a body asked for a counterweight already carries one")
    terms = [mass_moment(mech, sy, model)]
    for b in mech.moving_bodies:
        if b.name in unknowns:
            wx, wy = unknowns[b.name]
            p_pivot = _point(sy, mech, b.name, model.pivot[b.name])
            terms.append(cw_mass[b.name] * (model.origin[b.name] + p_pivot * model.orient[b.name]))
            terms.append((wx + sp.I * wy) * model.orient[b.name])
    return terms


def _solve_conditions(
    mech: Mechanism, sy: _Symbols, model: _Model, coeffs: list[sp.Expr], unknowns: Unknowns
) -> dict[sp.Symbol, sp.Expr]:
    """The mass moments that make every coefficient vanish (real and imaginary parts), or
    the located error naming what the counterweights cannot cancel."""
    eqs: list[sp.Expr] = []
    for c in coeffs:
        re_c, im_c = sp.expand_complex(c).as_real_imag()
        eqs.extend([sp.expand(re_c), sp.expand(im_c)])
    unk = [s for pair in unknowns.values() for s in pair]
    try:
        solution = _solve_linear(eqs, unk)
    except _Underdetermined as e:
        free_bodies = sorted({b for b, pair in unknowns.items() if set(pair) & set(e.free)})
        raise DesignError(
            [
                mech.diagnostic(
                    f"balance.counterweights.{free_bodies[0]}",
                    "the counterweights are not determined: the shaking-force conditions "
                    f"leave the one(s) on {', '.join(free_bodies)} free (more counterweights "
                    "than independent conditions: "
                    + ", ".join(desc for _, desc in model.independent)
                    + "); remove the counterweight on a body whose orientation is not "
                    "listed",
                )
            ]
        ) from None
    if len(solution) != 1 or any(s not in solution[0] for s in unk):
        # Blame the independent quantities that no counterweight acts on, if any.
        unacted = [
            desc
            for c, (_v, desc) in zip(coeffs, model.independent, strict=True)
            if not (c.free_symbols & set(unk)) and c.xreplace(_floats(sy.values())) != 0
        ]
        why = (
            "no counterweight acts on the " + " or the ".join(unacted) + ", whose coefficient "
            "in the mass moment must vanish; put a counterweight on the body named there"
            if unacted
            else "the coefficients of "
            + ", ".join(desc for _, desc in model.independent)
            + " must all vanish; put a counterweight on each body listed"
            " (or on the links that carry them)"
        )
        raise DesignError(
            [
                mech.diagnostic(
                    "balance.counterweights",
                    "the counterweights on "
                    + (", ".join(unknowns) or "no body")
                    + f" cannot cancel the shaking force: {why}",
                )
            ]
        )
    return solution[0]


def _counterweight_masses(
    mech: Mechanism,
    model: _Model,
    requests: tuple[CounterweightRequest, ...],
    unknowns: Unknowns,
    cw_mass: dict[str, sp.Symbol],
    sol: dict[sp.Symbol, sp.Expr],
    values: dict[sp.Symbol, float],
) -> tuple[dict[str, float], dict[str, complex]]:
    """Each counterweight's mass and mass moment (body frame), numerically."""
    # The w_b (about each body's pivot) depend only on the masses of counterweights on
    # bodies placed later: solve body by body, each mass in closed form
    # (passes/counterweight_mass.py).
    req = {r.body: r for r in requests}
    mass_of = {cw_mass[bn]: bn for bn in unknowns}
    deps = {
        bn: {mass_of[s] for s in (sol[wx].free_symbols | sol[wy].free_symbols) if s in mass_of}
        for bn, (wx, wy) in unknowns.items()
    }
    try:
        order = solve_order(deps)
    except MassOrderCycle as e:
        raise PassOrderError(f"counterweight masses depend on each other: {e}") from None
    pivot = {bn: _c(mech.body(bn).point(model.pivot[bn])) for bn in unknowns}

    def v_of(bn: str, known: dict[str, Any]) -> Any:
        subs = dict(values)
        subs.update({cw_mass[k]: float(m) for k, m in known.items()})
        wx, wy = unknowns[bn]
        v = complex(float(sol[wx].xreplace(_floats(subs))), float(sol[wy].xreplace(_floats(subs))))
        if req[bn].radius is not None and pivot[bn] != 0:
            _require_reachable(mech, req[bn], v, pivot[bn], model.pivot[bn])
        return v

    solved, moments = solve_masses(
        order,
        v_of,
        pivot,
        {bn: req[bn].radius for bn in unknowns},
        {bn: req[bn].mass for bn in unknowns},
    )
    masses_now = {bn: float(solved[bn]) for bn in unknowns}
    numeric = {bn: complex(moments[bn]) for bn in unknowns}
    for bn in unknowns:
        mag = abs(numeric[bn])
        given_mass = req[bn].mass
        derived = masses_now[bn] if given_mass is None else mag / given_mass
        _require_finite(mech, req[bn], mag, derived)
    return masses_now, numeric


def _check_cancelled(
    mech: Mechanism,
    model: _Model,
    coeffs: list[sp.Expr],
    sol: dict[sp.Symbol, sp.Expr],
    values: dict[sp.Symbol, float],
    scale: float,
    unknowns: Unknowns,
) -> None:
    """Every coefficient vanishes with the solution substituted, else a located error
    names the one that stays."""
    # The remaining coefficients must vanish identically once the solution is substituted
    # (a check of the linear algebra, exact in sympy).
    # Their round-off is relative to the mass moments in them (scale invariance): a mass
    # moment is at most the total mass times the largest distance in the mechanism.
    for c, (_, desc) in zip(coeffs, model.independent, strict=True):
        left = complex(c.xreplace(sol).xreplace(_floats(values)))
        if abs(left) > 1e-9 * scale:
            raise DesignError(
                [
                    mech.diagnostic(
                        "balance.counterweights",
                        f"the counterweights on {', '.join(unknowns) or 'no body'} cannot cancel "
                        f"the shaking force: the coefficient of the {desc} stays "
                        f"{abs(left):.6g} kg m; add a counterweight on that body",
                    )
                ]
            )


def _require_reachable(
    mech: Mechanism, r: CounterweightRequest, v: complex, pivot: complex, point: str
) -> None:
    """DesignError unless a counterweight at the requested radius from the frame origin
    can have the mass moment `v` about the body's pivot `point` (at `pivot`)."""
    assert r.radius is not None
    if abs(v) < ZERO_TOL * moment_scale(mech) or math.isfinite(
        float(mass_for_radius(v, pivot, r.radius))
    ):
        return
    least = least_radius(v, pivot)
    raise DesignError(
        [
            mech.diagnostic(
                f"balance.counterweights.{r.body}.radius",
                f"the counterweight on {r.body} needs a mass moment of {abs(v):.6g} kg m about "
                f"{point}, which lies {abs(pivot):.6g} m from the frame origin of {r.body}: no "
                f"counterweight at {r.radius:.6g} m from the frame origin has it (the line from "
                f"{point} along it keeps {least:.6g} m away); give a radius above {least:.6g} m, "
                "or its mass",
            )
        ]
    )


def moment_scale(
    mech: Mechanism,
    masses: dict[str, float] | None = None,
    moments: dict[str, complex] | None = None,
) -> float:
    """Total mass (with the counterweights `masses`, mass moments `moments`) times the largest
    distance of a point, centre of mass or counterweight from its body's origin: a bound on
    the size of any mass moment of the mechanism (kg m), the scale its round-off is relative
    to (a design scaled in mass or length is judged the same)."""
    masses, moments = masses or {}, moments or {}
    total = sum(b.mass for b in mech.bodies) + sum(masses.values())
    reach = max(
        [abs(complex(*p)) for b in mech.bodies for _, p in (*b.points, ("com", b.com))]
        + [abs(moments[bn]) / m for bn, m in masses.items() if m > 0 and bn in moments]
    )
    return total * reach if total * reach > 0 else 1.0


def _require_finite(mech: Mechanism, r: CounterweightRequest, mag: float, derived: float) -> None:
    """DesignError unless the counterweight's derived mass (radius given) or radius (mass
    given), `derived` = mag / given, is a finite number."""
    if math.isfinite(derived):
        return
    given, other, units = (
        ("radius", "mass", ("m", "kg")) if r.radius is not None else ("mass", "radius", ("kg", "m"))
    )
    raise DesignError(
        [
            mech.diagnostic(
                f"balance.counterweights.{r.body}.{given}",
                f"the counterweight on {r.body} needs m r = {mag:.6g} kg m: with {given} "
                f"{getattr(r, given):.6g} {units[0]} its {other} would be {derived:.6g} "
                f"{units[1]}, not a finite number; give a larger {given}",
            )
        ]
    )
