"""The balancing strategies: each names its synthesis passes and what it claims.

A new strategy is one entry here plus its pass modules; the pipeline, the design record
and `verify` read the claims from here, never the strategy's name.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from compiler.ir.claims import SHAKING_FORCE, SHAKING_MOMENT, SHAKING_MOMENT_ANY_MOTION, Claim
from compiler.ir.config import LoadedSpec
from compiler.passes.base import Pass


@dataclass(frozen=True)
class Strategy:
    name: str
    claims: tuple[Claim, ...]
    # the synthesis passes, their options taken from the spec; imported lazily (sympy)
    passes: Callable[[LoadedSpec], tuple[Pass, ...]]
    summary: str


def _counterweights(spec: LoadedSpec) -> tuple[Pass, ...]:
    from compiler.passes.counterweights import CounterweightBalancing

    return (CounterweightBalancing(spec.balance.counterweights),)


def _given(spec: LoadedSpec) -> tuple[Pass, ...]:
    from compiler.passes.given_counterweights import GivenCounterweights

    return (GivenCounterweights(spec.balance.counterweights),)


def _assur(spec: LoadedSpec) -> tuple[Pass, ...]:
    from compiler.passes.assur_group import AssurGroupInsertion
    from compiler.passes.counterweights import CounterweightBalancing
    from compiler.passes.moment_balancing import MomentBalancing

    group = spec.balance.assur
    assert group is not None  # the loader gives every assur-* spec its group
    return (
        AssurGroupInsertion(group, spec.balance.counterweights, spec.verify.samples),
        CounterweightBalancing(spec.balance.counterweights),
        MomentBalancing(group, spec.balance.strategy),
    )


def _counter_rotations(spec: LoadedSpec) -> tuple[Pass, ...]:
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
            (SHAKING_FORCE, SHAKING_MOMENT, SHAKING_MOMENT_ANY_MOTION),  # H = 0, not only const
            _counter_rotations,
            "shaking force and moment balancing by counterweights and geared counter-rotating "
            "discs",
        ),
    )
}


def strategy(name: str) -> Strategy:
    """The registered strategy (the spec model admits only registered names)."""
    return STRATEGIES[name]
