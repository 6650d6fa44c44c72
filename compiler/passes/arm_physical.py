"""Whether the bodies as the decoupling builds them have inertias a mass distribution has.

A link carries the requirements' change of its lumped inertia (its counterweights'
parallel-axis terms stay), a disc the required value itself. Each principal inertia must
be positive and at most the sum of the other two. A failure is reported for the inertia
the decoupling solved (the requirement), with the condition it comes from and what to
change: a negative or zero solved value (the condition asks for the impossible: change
what it relates), a solved value above the sum of the body's other two (raise them), or a
solved value so small that one of the body's specified inertias exceeds the sum of the
other two (lower that one, or change what the condition relates).
"""

from __future__ import annotations

import sympy as sp

from compiler.errors import DesignError, diagnostic
from compiler.ir.arm_design import Requirement
from compiler.ir.multibody import Inertia
from compiler.passes.arm_roundoff import show
from compiler.passes.arm_state import ArmState
from compiler.symbolic.arm import SymbolicArm

_ORDER = ("inertia.ixx", "inertia.iyy", "inertia.izz")
_AXES = "xyz"


def _built(
    state: ArmState,
    model: SymbolicArm,
    values: dict[sp.Symbol, float],
    lumped: dict[str, Inertia],
) -> list[tuple[str, str, list[float]]]:
    """(body, `links` or `discs`, its own principal inertias as built)."""
    arm = state.spec.arm
    out: list[tuple[str, str, list[float]]] = []
    for lk in arm.links:
        t = lumped[lk.name]
        now = [values[model.symbol(lk.name, f)] for f in _ORDER]
        own = [m + a - b for m, a, b in zip(lk.moments, now, (t.ixx, t.iyy, t.izz), strict=True)]
        out.append((lk.name, "links", own))
    for d in arm.discs:
        out.append((d.name, "discs", [values[model.symbol(d.name, f)] for f in _ORDER]))
    return out


def _violation(j: list[float]) -> int | None:
    """The first principal inertia that is not positive, else the first above the sum of
    the other two; None when a mass distribution has them."""
    for i in range(3):
        if j[i] <= 0:
            return i
    for i in range(3):
        if j[i] > (sum(j) - j[i]) * (1 + 1e-12):
            return i
    return None


def check_physical(
    state: ArmState,
    model: SymbolicArm,
    values: dict[sp.Symbol, float],
    lumped: dict[str, Inertia],
    requirements: tuple[Requirement, ...] | list[Requirement],
) -> None:
    for body, where, j in _built(state, model, values, lumped):
        bad = _violation(j)
        if bad is None:
            continue
        solved = {
            _AXES[_ORDER.index(model.info(r.symbol).field)]: r
            for r in requirements
            if model.info(r.symbol).body == body
        }
        raise DesignError(
            [
                diagnostic(
                    state.spec.path,
                    state.spec.source_map,
                    f"mechanism.{where}.{body}.inertia",
                    _message(body, j, bad, solved),
                )
            ]
        )


def _message(body: str, j: list[float], bad: int, solved: dict[str, Requirement]) -> str:
    given = ", ".join(f"J_{a} = {v:.6g}" for a, v in zip(_AXES, j, strict=True))
    axis = _AXES[bad]
    others = sum(j) - j[bad]
    rest = " + ".join(f"J_{a}" for a in _AXES if a != axis)
    if not solved:  # the check of a body the decoupling left as specified
        return (
            f"{body}'s J_{axis} = {j[bad]:.6g} kg m^2 ({given}): no mass distribution has it "
            "(each principal inertia must be positive and at most the sum of the other two)"
        )
    name = next(iter(solved)) if axis not in solved else axis
    req = solved[name]
    head = (
        f"the decoupling requires {body}'s own J_{name} = {j[_AXES.index(name)]:.6g} kg m^2 "
        f"(from {req.symbol} = {show(req.value, scaled=False)}; its inertias as built "
        f"would be {given}): no mass distribution has it"
    )
    if j[bad] <= 0:
        return (
            f"{head} (a principal inertia must be positive); change what the condition "
            "relates (the gear ratios, the discs' inertias, the masses and lengths)"
        )
    if axis == name:
        return (
            f"{head} (it exceeds {rest} = {others:.6g} kg m^2); raise the other inertias "
            f"of {body} (by at least {j[bad] - others:.6g} kg m^2) or change the masses and "
            "lengths"
        )
    return (
        f"{head}: with it, the specified J_{axis} = {j[bad]:.6g} kg m^2 exceeds {rest} = "
        f"{others:.6g} kg m^2; lower J_{axis} of {body} (by at least {j[bad] - others:.6g} "
        "kg m^2) or change what the condition relates (the gear ratios, the discs' "
        "inertias, the masses and lengths)"
    )
