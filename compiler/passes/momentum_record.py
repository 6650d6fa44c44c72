"""The derivation record of the momentum synthesis (compiler/passes/momentum_balancing.py):
symbols for the unknowns, the momentum model, the conditions of each claim with their
states, rank and residual, and the solved values. Prose with ASCII formulas between
backticks and sympy equations only (the emitters typeset them)."""

from __future__ import annotations

import sympy as sp

from compiler.ir.claims import SHAKING_FORCE, SHAKING_MOMENT_ANY_MOTION
from compiler.ir.derivation import Derivation, DesignValue, Equation, Step, SymbolInfo
from compiler.ir.texnames import latex_symbol
from compiler.model.momentum import (
    BodyInertia,
    BodyMass,
    CounterweightMass,
    DiscInertia,
    DiscMass,
    FirstMoment,
    Term,
)
from compiler.passes.momentum_solve import Synthesis

UNITS = {"kg": "kg", "kg m^2": "kg m^2", "kg m": "kg m"}


def _value_name(t: Term) -> str:
    """The design value's name in design.json."""
    if isinstance(t, CounterweightMass):
        return f"counterweight.{t.body}.mass"
    if isinstance(t, DiscInertia):
        return f"disc.{t.disc}.inertia"
    if isinstance(t, DiscMass):
        return f"disc.{t.disc}.mass"
    if isinstance(t, BodyInertia):
        return f"body.{t.body}.inertia"
    if isinstance(t, BodyMass):
        return f"body.{t.body}.mass"
    assert isinstance(t, FirstMoment)
    return f"body.{t.body}.first_moment_{t.axis}"


def _latex(name: str) -> str:
    base, _, sub = name.partition("_")
    return latex_symbol(base, sub)


def _symbols(syn: Synthesis) -> tuple[list[SymbolInfo], dict[str, sp.Symbol]]:
    infos: list[SymbolInfo] = []
    syms: dict[str, sp.Symbol] = {}

    def add(name: str, latex: str, meaning: str, value: float | None, unit: str) -> sp.Symbol:
        s = sp.Symbol(name, real=True)
        syms[name] = s
        infos.append(SymbolInfo(s, latex, meaning, value, unit))
        return s

    for e, v in zip(syn.elements, syn.stacked.x, strict=False):
        add(
            e.unknown.name, _latex(e.unknown.name), f"{e.label} (unknown)", float(v), e.unknown.unit
        )
    add("L", "L", "linear momentum of the mechanism (complex: L_x + i L_y)", None, "kg m/s")
    add("H_O", latex_symbol("H", "O"), "angular momentum about the world origin", None, "kg m^2/s")
    add("L_0", latex_symbol("L", "0"), "linear momentum of the known masses", None, "kg m/s")
    add("H_0", latex_symbol("H", "0"), "angular momentum of the known masses", None, "kg m^2/s")
    for e in syn.elements:
        n = e.unknown.name
        add(f"Y_L_{n}", latex_symbol("Y", f"L,{n}"), f"dL/d{n} (a function of the state)", None, "")
        add(f"Y_H_{n}", latex_symbol("Y", f"H,{n}"), f"dH/d{n} (a function of the state)", None, "")
    if syn.stacked.c is not None:
        add("c", "c", "the constant of H = c * input speed (unknown)", syn.stacked.c, "kg m^2")
        add("omega_in", latex_symbol(r"\omega", "in"), "input speed", None, "rad/s")
    return infos, syms


def _conditions_text(syn: Synthesis, claims: tuple[str, ...]) -> str:
    st = syn.stacked
    parts = []
    if SHAKING_FORCE in claims:
        parts.append("shaking_force: `L = 0` (both components)")
    if SHAKING_MOMENT_ANY_MOTION in claims:
        parts.append("shaking_moment_any_motion: `H_O = 0`")
    elif st.c is not None:
        parts.append("shaking_moment_constant_speed: `H_O = c omega_in`, c a further unknown")
    resid = ", ".join(f"{k} {st.relative(k):.3g}" for k in st.residual)
    return (
        "Conditions of the claims, " + "; ".join(parts) + ". Momentum is linear in the "
        "velocities, so a condition holds for every motion when it holds for a basis of "
        f"the velocities at every configuration: {syn.states.statement}. Stacked: "
        f"{st.rows} rows ({st.states} states), {st.columns} unknowns, rank {st.rank} "
        f"(full: every unknown is determined). Residual at the solution, relative to the "
        f"original's peak: {resid} (the claims are met to round-off)."
    )


def derivation(syn: Synthesis, claims: tuple[str, ...]) -> Derivation:
    infos, s = _symbols(syn)
    names = [e.unknown.name for e in syn.elements]
    lin = s["L_0"] + sp.Add(*(s[f"Y_L_{n}"] * s[n] for n in names))
    ang = s["H_0"] + sp.Add(*(s[f"Y_H_{n}"] * s[n] for n in names))
    conds = []
    if SHAKING_FORCE in claims:
        conds.append(Equation(s["L"], sp.Integer(0)))
    if SHAKING_MOMENT_ANY_MOTION in claims:
        conds.append(Equation(s["H_O"], sp.Integer(0)))
    elif syn.stacked.c is not None:
        conds.append(Equation(s["H_O"], s["c"] * s["omega_in"]))
    solved = [
        Equation(s[n], sp.Float(float(v), 15)) for n, v in zip(names, syn.stacked.x, strict=False)
    ]
    if syn.stacked.c is not None:
        solved.append(Equation(s["c"], sp.Float(syn.stacked.c, 15)))
    steps = (
        Step(
            "Momentum model",
            "The linear momentum `L` and the angular momentum `H_O` about the world origin "
            "of every mass of the mechanism (bodies, counterweights, discs) are linear in "
            "the masses, first moments and inertias, so linear in the unknowns at every "
            "state: " + ", ".join(e.label for e in syn.elements) + ".",
            (Equation(s["L"], lin), Equation(s["H_O"], ang)),
        ),
        Step("Conditions", _conditions_text(syn, claims), tuple(conds)),
        Step(
            "Solved values",
            "The least-squares solution of the stacked conditions (unrounded)."
            + (
                " Needing no counterweight (mass zero to round-off): "
                + ", ".join(syn.unneeded)
                + "."
                if syn.unneeded
                else ""
            ),
            tuple(solved),
        ),
    )
    return Derivation(
        strategy="momentum",
        summary="Momentum balancing: the unknown masses and inertias of the given elements "
        "solved from the claims' conditions on the momentum at sampled states.",
        symbols=tuple(sorted(infos, key=lambda i: i.symbol.name)),
        steps=steps,
        results=_results(syn),
    )


def _results(syn: Synthesis) -> tuple[DesignValue, ...]:
    st = syn.stacked
    out = []
    for j, (e, v) in enumerate(zip(syn.elements, st.x, strict=False)):
        t = e.unknown.terms[0]
        value = 0.0 if st.negligible(j) else max(float(v), 0.0)
        out.append(DesignValue(_value_name(t), value, t.unit, e.label))
    if st.c is not None:
        out.append(DesignValue("momentum.constant", st.c, "kg m^2", "H = c * input speed"))
    out.append(DesignValue("momentum.states", float(st.states), "", syn.states.statement))
    out.append(DesignValue("momentum.rank", float(st.rank), "", "rank of the stacked conditions"))
    for k in st.residual:
        out.append(
            DesignValue(
                f"momentum.residual.{k}",
                st.relative(k),
                "",
                f"largest |{k}| at the solution relative to the original's peak",
            )
        )
    return tuple(out)
