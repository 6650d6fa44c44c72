"""Structural rules: passes that add bodies and joints to the mechanism (one module per
rule), run in the order the spec lists them (`balance.rules`), after the topology and
assembly passes and before the strategy's synthesis. Each is generic in geometry and leg
count; its output is decomposed again (when the input was) and its motion checked."""

from __future__ import annotations

from compiler.ir.rules import IdlerDyad, Rule, ScottRussellDyad
from compiler.passes.base import Pass
from compiler.passes.rules.common import RulePass


def rule_passes(rules: tuple[Rule, ...]) -> tuple[Pass, ...]:
    from compiler.passes.rules.idler_dyad import add_idler_dyad
    from compiler.passes.rules.scott_russell_dyad import add_scott_russell_dyads

    out: list[Pass] = []
    for r in rules:
        if isinstance(r, IdlerDyad):
            out.append(RulePass(r, add_idler_dyad, "idler-dyad"))
        elif isinstance(r, ScottRussellDyad):
            out.append(RulePass(r, add_scott_russell_dyads, "scott-russell-dyad"))
    return tuple(out)


__all__ = ["rule_passes"]
