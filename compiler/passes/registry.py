"""The balancing strategies: each names its synthesis passes and what it claims.

A new strategy is one entry here plus its pass modules; the pipeline, the design record
and `verify` read the claims from here, never the strategy's name.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from compiler.ir.claims import SHAKING_FORCE, SHAKING_MOMENT, Claim
from compiler.passes.base import Pass


@dataclass(frozen=True)
class Strategy:
    name: str
    claims: tuple[Claim, ...]
    passes: Callable[[], tuple[Pass, ...]]  # imported lazily: sympy-heavy modules
    summary: str


def _counterweights() -> tuple[Pass, ...]:
    from compiler.passes.counterweights import CounterweightBalancing

    return (CounterweightBalancing(),)


def _given() -> tuple[Pass, ...]:
    from compiler.passes.counterweights import GivenCounterweights

    return (GivenCounterweights(),)


def _assur() -> tuple[Pass, ...]:
    from compiler.passes.assur import AssurGroupInsertion, MomentBalancing
    from compiler.passes.counterweights import CounterweightBalancing

    return (AssurGroupInsertion(), CounterweightBalancing(), MomentBalancing())


def _counter_rotations() -> tuple[Pass, ...]:
    from compiler.passes.comparison import SolutionComparison
    from compiler.passes.counter_rotations import CounterRotationBalancing

    return (CounterRotationBalancing(), SolutionComparison())


STRATEGIES: dict[str, Strategy] = {
    s.name: s
    for s in (
        Strategy(
            "counterweights",
            (SHAKING_FORCE,),
            _counterweights,
            "complete shaking-force balancing by counterweights",
        ),
        Strategy(
            "given",
            (SHAKING_FORCE,),
            _given,
            "no synthesis: the design as built is checked for shaking-force balance",
        ),
        Strategy(
            "assur-rrr",
            (SHAKING_FORCE, SHAKING_MOMENT),
            _assur,
            "shaking force and moment balancing by an added RRR group",
        ),
        Strategy(
            "assur-rrp",
            (SHAKING_FORCE, SHAKING_MOMENT),
            _assur,
            "shaking force and moment balancing by an added RRP group",
        ),
        Strategy(
            "counter-rotations",
            (SHAKING_FORCE, SHAKING_MOMENT),
            _counter_rotations,
            "shaking force and moment balancing by counterweights and geared counter-rotating "
            "discs",
        ),
    )
}


def strategy(name: str) -> Strategy:
    """The registered strategy (the spec model admits only registered names)."""
    return STRATEGIES[name]
