"""The balancing strategies: each names its synthesis passes and what it claims.

A new strategy is one entry here plus its pass modules; the pipeline, the design record
and `verify` read the claims from here, never the strategy's name.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from compiler.ir.claims import (
    DECOUPLED_DYNAMICS,
    SHAKING_FORCE,
    SHAKING_MOMENT,
    SHAKING_MOMENT_ANY_MOTION,
    Claim,
)
from compiler.passes.base import Pass

if TYPE_CHECKING:
    from compiler.passes.arm_state import ArmPass


@dataclass(frozen=True)
class Strategy:
    name: str
    claims: tuple[Claim, ...]
    # imported lazily (sympy-heavy modules); serial-arm strategies run on the arm state
    passes: Callable[[], tuple[Pass, ...]] | Callable[[], tuple[ArmPass, ...]]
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


def _decoupled() -> tuple[ArmPass, ...]:
    from compiler.passes.arm_model import ArmModelPass
    from compiler.passes.arm_realise import ArmRealisationPass
    from compiler.passes.decoupling import DecouplingPass
    from compiler.passes.disc_coupling import DiscCouplingPass
    from compiler.passes.static_balancing import StaticBalancingPass

    return (
        ArmModelPass(),
        StaticBalancingPass(),
        DiscCouplingPass(),
        DecouplingPass(),
        ArmRealisationPass(),
    )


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
        Strategy(
            "decoupled-dynamics",
            (DECOUPLED_DYNAMICS,),
            _decoupled,
            "serial arm: counterweights and counter-rotating discs make tau_i = k_i q_i''",
        ),
    )
}


def strategy(name: str) -> Strategy:
    """The registered strategy (the spec model admits only registered names)."""
    return STRATEGIES[name]
