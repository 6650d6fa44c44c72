"""Strategy `given`: no synthesis. The counterweights are taken as the spec gives them
(mass, position, radius of gyration), and the mass-moment analysis of the method of
linearly independent vectors (passes/counterweights.py) is evaluated on the design: the
coefficient of each independent quantity, all zero for a force-balanced design."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import sympy as sp

from compiler.ir.config import CounterweightRequest
from compiler.ir.derivation import Derivation, DesignValue, Equation, Step
from compiler.ir.mechanism import Counterweight, Mechanism
from compiler.model.planar_symbolic import mass_moment
from compiler.passes.base import PassOrderError, State
from compiler.passes.force_system import _coefficient_equations, _mass_symbols
from compiler.passes.given_driven import evaluate_driven, given_counterweight_values
from compiler.symbolic.planar import PlanarModel
from compiler.symbolic.planar import Symbols as _Symbols
from compiler.symbolic.planar import build_model as _model
from compiler.symbolic.subs import floats as _floats


def evaluate(mech: Mechanism) -> Derivation:
    """The mass-moment analysis of a design whose counterweights are given: the
    coefficient of each independent quantity, evaluated. All zero = force-balanced. A
    mechanism driven by a prescribed output pose is evaluated along its trajectory."""
    if mech.drive is not None:
        return evaluate_driven(mech)
    sy = _Symbols()
    model = _model(mech, sy)
    _mass_symbols(mech, sy)  # the bodies' symbols first, as the counterweight pass
    total = mass_moment(mech, sy, model)
    variables = [v for v, _ in model.independent]
    coeffs = [sp.expand(sp.diff(total, v)) for v in variables]
    values = _floats(sy.values())
    results = []
    for (v, desc), c in zip(model.independent, coeffs, strict=True):
        k = complex(c.xreplace(values))
        results.append(
            DesignValue(
                f"unbalance.{v}", abs(k), "kg m", f"|coefficient| of the {desc} in the mass moment"
            )
        )
    results += given_counterweight_values(mech)
    steps = _steps(sy, model, total, variables, coeffs)
    return Derivation(
        strategy="given",
        summary="Check of a design with given counterweights (no synthesis).",
        symbols=tuple(sy.info[k] for k in sorted(sy.info)),
        steps=steps,
        results=tuple(results),
    )


@dataclass(frozen=True)
class GivenCounterweights:
    counterweights: tuple[CounterweightRequest, ...]  # mass and position given
    name: str = "given-counterweights"

    def apply(self, state: State) -> State:
        if not state.mechanism.dyads or not state.assembled:
            raise PassOrderError("given counterweights need the topology and assembly passes")
        cws = []
        for r in self.counterweights:
            assert r.position is not None and r.mass is not None
            cws.append(
                Counterweight(
                    f"{r.body}__cw",
                    r.body,
                    r.position,
                    r.mass,
                    r.mass * r.radius_of_gyration**2,
                    math.hypot(*r.position),
                )
            )
        design = state.mechanism.with_counterweights(tuple(cws), f"{state.mechanism.name}_balanced")
        return replace(
            state, mechanism=design, original=state.mechanism, derivation=evaluate(design)
        )


def _steps(
    sy: _Symbols,
    model: PlanarModel,
    total: sp.Expr,
    variables: list[sp.Expr],
    coeffs: list[sp.Expr],
) -> tuple[Step, ...]:
    """The derivation: body poses, the total mass moment, its coefficients."""
    return (
        Step(
            "Body poses",
            "Complex form of every body frame; loop closures eliminate the "
            "orientation of one link per Assur group.",
            tuple(model.closures),
        ),
        Step(
            "Total mass moment",
            "With the counterweights as given.",
            (
                Equation(
                    sy.get("M", "M", "total mass of the moving links", None, "kg")
                    * sy.get(
                        "r_G",
                        r"\mathbf{r}_{G}",
                        "world position of the total centre of mass",
                        None,
                        "m",
                        real=False,
                    ),
                    total,
                ),
            ),
        ),
        Step(
            "Coefficients of the independent quantities",
            "The design is force-balanced when every coefficient vanishes; their values "
            "are listed in the design table.",
            _coefficient_equations(sy, variables, coeffs),
        ),
    )
