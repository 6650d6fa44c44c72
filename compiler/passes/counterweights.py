"""Synthesis pass: complete shaking-force balancing by counterweights.

Method of linearly independent vectors (Briot & Arakelian 2016, section 2, after [18]):
the total mass moment  M r_G = sum_b (m_b r_Sb) + sum_cw (m_cw r_cw)  is written with
sympy in complex form (x + i y) from the body poses; each loop closure eliminates the
orientation of one link of its Assur group, so that M r_G becomes a constant plus a
linear combination of independent time-varying quantities: the unit vectors e_b of the
links pivoted to ground and the travels s_j of sliders on ground guides. The shaking force
f = d^2(M r_G)/dt^2 vanishes for every motion when every coefficient vanishes. Each
counterweight adds its unknown mass moment w_b about its body's pivot P (the body's point
at the joint that places it), w_b = m_cw (c - p_P), to the coefficient of its body's
orientation, and its mass m_cw, riding with P, to the bodies placed before: a linear
system in the w_b, solved exactly. The designer fixes each counterweight's distance r
from the body's frame origin (or its mass); the mass solves |p_P + w_b / m_cw| = r in
closed form (passes/counterweight_mass.py; m_cw = |w_b| / r with the frame origin at P)
and the direction is that of p_P + w_b / m_cw.

For in-line four-bars this reproduces eqs. (4)-(5) and (23); for slider-cranks eqs.
(72)-(75). Nothing here reads spec text: symbols are built from IR names (identifiers).
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, replace

import sympy as sp

from compiler.ir.config import CounterweightRequest
from compiler.ir.derivation import (
    Derivation,
    DesignValue,
    Equation,
    Step,
)
from compiler.ir.mechanism import Counterweight, Mechanism
from compiler.ir.texnames import latex_symbol
from compiler.model.momentum import CounterweightMass, Unknown
from compiler.passes.base import PassOrderError, State
from compiler.passes.force_system import (
    ZERO_TOL,
    ForceSolution,
    _coefficient_equations,
    _require_finite,
    moment_scale,
    solve_force,
)
from compiler.passes.momentum_solve import Conditions, meets, stack, states_of
from compiler.references.briot_arakelian import counterweight_comparisons
from compiler.symbolic.planar import PlanarModel as _Model
from compiler.symbolic.planar import orientation_symbol as _orientation_symbol

AGREE_REL = 1e-9  # the synthesis' and the symbolic counterweight masses, relative


def check_by_synthesis(
    mech: Mechanism, requests: tuple[CounterweightRequest, ...], placed: list[Counterweight]
) -> None:
    """The exact (symbolic) counterweight masses against the momentum synthesis: the masses
    of the counterweights whose radius the spec gives, solved by compiler/passes/
    momentum_solve.py (L = 0 for every motion, stacked at the drive's sampled states,
    CounterweightMass unknowns of the momentum model at the positions the rule chose, least
    squares), must be the symbolic ones to AGREE_REL of the largest, with no residual and
    no free unknown. The design keeps the exact values: where the model is symbolic the
    synthesis is solved exactly (issue 16 item 4); the least-squares values differ from
    them in the last bits."""
    radius_given = {r.body for r in requests if r.radius is not None}
    free = [c for c in placed if c.body in radius_given]
    if not free:
        return
    known = mech.with_counterweights(
        tuple(c for c in placed if c.body not in radius_given), mech.name
    )
    us = tuple(Unknown(c.name, (CounterweightMass(c.body, c.position),)) for c in free)
    st = stack(known, states_of(known), us, Conditions(force=True, moment=None))
    if st.undetermined and not st.failing and meets(st, [c.mass for c in free], ["L_x", "L_y"]):
        return  # the geometry leaves masses free: the exact ones are one of many solutions
    worst = max(abs(float(x) - c.mass) for c, x in zip(free, st.x, strict=True))
    if st.failing or st.undetermined or not worst <= AGREE_REL * max(c.mass for c in free):
        raise PassOrderError(
            f"the momentum synthesis and the symbolic solution of the counterweight masses "
            f"differ ({worst:.3g} kg; residual {st.residual}, free {st.undetermined})"
        )


def synthesize(
    mech: Mechanism,
    requests: tuple[CounterweightRequest, ...],
    symbolic: frozenset[str] = frozenset(),
) -> tuple[Mechanism, Derivation]:
    fs = solve_force(mech, requests, symbolic)
    counterweights: list[Counterweight] = []
    results: list[DesignValue] = []
    negligible = ZERO_TOL * moment_scale(mech)
    for r in requests:
        cw, values = _placed(mech, fs, r, negligible)
        counterweights += [cw] if cw is not None else []
        results += values
    check_by_synthesis(mech, requests, counterweights)
    balanced = mech.with_counterweights(tuple(counterweights), f"{mech.name}_balanced")
    steps = _steps(mech, fs)
    comparisons = counterweight_comparisons(mech, requests, fs.numeric)
    deriv = Derivation(
        strategy="counterweights",
        summary="Complete shaking-force balancing by counterweights (method of linearly "
        "independent vectors).",
        symbols=tuple(fs.sy.info[k] for k in sorted(fs.sy.info)),
        steps=steps,
        results=tuple(results),
        comparisons=comparisons,
    )
    return balanced, deriv


def _placed(
    mech: Mechanism, fs: ForceSolution, r: CounterweightRequest, negligible: float
) -> tuple[Counterweight | None, list[DesignValue]]:
    """The counterweight a request gets from its solved mass moment (none when the moment
    is negligible) and its design values: mass, radius, angle."""
    w = fs.numeric[r.body]
    mag = abs(w)
    if mag < negligible:
        return None, [
            DesignValue(
                f"counterweight.{r.body}.mass", 0.0, "kg", f"{r.body} needs no counterweight"
            )
        ]
    if r.radius is not None:
        radius, mass = r.radius, fs.values[fs.cw_mass[r.body]]
    else:
        assert r.mass is not None
        mass, radius = r.mass, mag / r.mass
    _require_finite(mech, r, mag, mass if r.radius is not None else radius)
    direction = cmath.phase(w)
    pos = (radius * math.cos(direction), radius * math.sin(direction))
    cw = Counterweight(
        name=f"{r.body}__cw",
        body=r.body,
        position=pos,
        mass=mass,
        inertia=mass * r.radius_of_gyration**2,
        radius=radius,
    )
    return cw, [
        DesignValue(
            f"counterweight.{r.body}.mass", mass, "kg", f"mass of the counterweight on {r.body}"
        ),
        DesignValue(
            f"counterweight.{r.body}.radius",
            radius,
            "m",
            f"distance of the counterweight from the frame origin of {r.body}",
        ),
        DesignValue(
            f"counterweight.{r.body}.angle",
            math.degrees(direction),
            "deg",
            f"direction of the counterweight in the frame of {r.body}",
        ),
    ]


def _steps(mech: Mechanism, fs: ForceSolution) -> tuple[Step, ...]:
    """The derivation: body poses, loop closures, the total mass moment, its coefficients
    and the solved mass moments."""
    sy, model, total, variables, coeffs = fs.sy, fs.model, fs.total, fs.variables, fs.coeffs
    unk = [s for pair in fs.unknowns.values() for s in pair]
    sol = fs.sol
    big_m, r_g = sy.info["M"].symbol, sy.info["r_G"].symbol
    return (
        Step(
            "Body poses",
            "Each body frame is written in complex form: a body point `p` is at `z + p e` in the "
            "world, where `z` is the frame origin and `e` the unit vector of the orientation. "
            "Links pivoted to ground and slider travels are the independent quantities.",
            tuple(
                Equation(
                    sy.get(
                        f"z_{b.name}",
                        latex_symbol("z", b.name),
                        f"world position of the frame origin of {b.name}",
                        None,
                        "m",
                        real=False,
                    ),
                    model.origin[b.name],
                )
                for b in mech.moving_bodies
            ),
        ),
        Step(
            "Loop closures",
            "Each class-two Assur group closes one loop; the closure gives the orientation "
            "of one of its links in terms of the independent quantities.",
            tuple(model.closures)
            + tuple(
                Equation(_orientation_symbol(sy, b), model.orient[b])
                for b in _eliminated(mech, model)
            ),
        ),
        Step(
            "Total mass moment",
            "The mass moment of the whole mechanism with a counterweight of unknown mass "
            "moment `w` on each chosen body.",
            (Equation(big_m * r_g, total),),
        ),
        Step(
            "Linearly independent vectors",
            "The shaking force is the second time derivative of the mass moment. It vanishes "
            "for every motion when the coefficient of each independent quantity vanishes: "
            + "; ".join(desc for _, desc in model.independent)
            + ".",
            _coefficient_equations(sy, variables, coeffs),
        ),
        Step(
            "Solved conditions",
            "The linear system solved for the counterweight mass moments (body frames).",
            tuple(Equation(s, sp.factor_terms(sp.together(sol[s]))) for s in unk),
        ),
    )


def _eliminated(mech: Mechanism, model: _Model) -> list[str]:
    """Links whose orientation a loop closure expressed through the independent ones."""
    indep = {str(v) for v, _ in model.independent}
    return [
        b.name
        for b in mech.moving_bodies
        if f"e_{b.name}" not in indep and not model.orient[b.name].is_number
    ]


@dataclass(frozen=True)
class CounterweightBalancing:
    counterweights: tuple[CounterweightRequest, ...]
    name: str = "counterweights"

    def apply(self, state: State) -> State:
        if not state.mechanism.dyads or not state.assembled:
            raise PassOrderError("counterweight balancing needs the topology and assembly passes")
        if state.derivation is not None:
            raise PassOrderError("the mechanism is already balanced")
        balanced, deriv = synthesize(state.mechanism, self.counterweights)
        # An earlier pass (an added Assur group) may already have kept the original.
        original = state.original or state.mechanism
        return replace(state, mechanism=balanced, original=original, derivation=deriv)
