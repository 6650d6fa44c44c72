"""The balancing strategies: each names its synthesis passes and what it claims.

A new strategy is one entry here plus its pass modules; the pipeline, the design record
and `verify` read the claims from here, never the strategy's name.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from compiler.ir.claims import (
    ALL_CLAIMS,
    DECOUPLED_DYNAMICS,
    SHAKING_FORCE,
    SHAKING_MOMENT_ANY_MOTION,
    SHAKING_MOMENT_CONSTANT_SPEED,
    Claim,
)
from compiler.ir.config import BalanceConfig, LoadedSpec
from compiler.passes.base import Pass, State

if TYPE_CHECKING:
    from compiler.ir.arm_config import LoadedArmSpec
    from compiler.passes.arm_state import ArmPass

# The whole pass sequence on a spec (compiler.pipeline.run), handed to a linkage strategy's
# pass factory by the pipeline: a strategy that compares alternative designs compiles them
# with it (the passes layer does not import the pipeline above it).
Runner = Callable[[LoadedSpec], State]


@dataclass(frozen=True)
class Strategy:
    name: str
    claims: tuple[Claim, ...]
    # the synthesis passes, their options taken from the spec; imported lazily (sympy);
    # serial-arm strategies run on the arm state
    passes: (
        Callable[[LoadedSpec, Runner], tuple[Pass, ...]]
        | Callable[[LoadedArmSpec], tuple[ArmPass, ...]]
    )
    summary: str
    # `balance.any_motion` (a disc geared to the crank) adds shaking_moment_any_motion
    any_motion_option: bool = False

    def claims_of(self, balance: object) -> tuple[Claim, ...]:
        """The claims of a design of this strategy with the spec's `balance` settings
        (strategy momentum: the spec's claims; H = 0 implies H = c * speed, c = 0)."""
        momentum = getattr(balance, "momentum", None)
        if self.name == MOMENTUM and momentum is not None:
            claims = tuple(c for c in ALL_CLAIMS if c in momentum.claims)
            if SHAKING_MOMENT_ANY_MOTION in claims and SHAKING_MOMENT_CONSTANT_SPEED not in claims:
                claims = tuple(
                    c for c in ALL_CLAIMS if c in claims or c == SHAKING_MOMENT_CONSTANT_SPEED
                )
            return claims
        if self.any_motion_option and getattr(balance, "any_motion", None) is not None:
            return (*self.claims, SHAKING_MOMENT_ANY_MOTION)
        return self.claims


def _counterweights(spec: LoadedSpec, run: Runner) -> tuple[Pass, ...]:
    from compiler.passes.counterweights import CounterweightBalancing

    return (CounterweightBalancing(spec.balance.counterweights),)


def _given(spec: LoadedSpec, run: Runner) -> tuple[Pass, ...]:
    from compiler.passes.given_counterweights import GivenCounterweights

    return (GivenCounterweights(spec.balance.counterweights),)


def _assur(spec: LoadedSpec, run: Runner) -> tuple[Pass, ...]:
    from compiler.passes.any_motion import AnyMotion
    from compiler.passes.assur_group import AssurGroupInsertion
    from compiler.passes.counterweights import CounterweightBalancing
    from compiler.passes.moment_balancing import MomentBalancing

    group = spec.balance.assur
    assert group is not None  # the loader gives every assur-* spec its group
    return (
        AssurGroupInsertion(group, spec.balance.counterweights, spec.verify.samples),
        CounterweightBalancing(spec.balance.counterweights),
        MomentBalancing(group, spec.balance.strategy),
        AnyMotion(spec.balance.any_motion),
    )


def _counter_rotations(spec: LoadedSpec, run: Runner) -> tuple[Pass, ...]:
    from compiler.passes.comparison import SolutionComparison
    from compiler.passes.counter_rotations import CounterRotationBalancing

    cfg = spec.balance.counter_rotation
    assert cfg is not None  # the loader gives every counter-rotations spec its settings

    def compile_alternative(balance: BalanceConfig) -> State:
        return run(replace(spec, balance=balance))  # the alternatives run the whole pipeline

    return (
        CounterRotationBalancing(cfg, spec.balance.counterweights),
        SolutionComparison(spec.balance.strategy, cfg.compare, compile_alternative),
    )


MOMENTUM = "momentum"


def _momentum(spec: LoadedSpec, run: Runner) -> tuple[Pass, ...]:
    from compiler.passes.momentum_balancing import MomentumBalancing

    cfg = spec.balance.momentum
    assert cfg is not None  # the loader gives every momentum spec its settings
    return (MomentumBalancing(cfg),)


def _decoupled(spec: LoadedArmSpec) -> tuple[ArmPass, ...]:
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
            (SHAKING_FORCE, SHAKING_MOMENT_CONSTANT_SPEED),  # H = c * crank speed
            _assur,
            "shaking force and moment balancing by an added RRR group (the moment at "
            "constant speed; for any motion with balance.any_motion)",
            any_motion_option=True,
        ),
        Strategy(
            "assur-rrp",
            (SHAKING_FORCE, SHAKING_MOMENT_CONSTANT_SPEED),  # H = c * crank speed
            _assur,
            "shaking force and moment balancing by an added RRP group (the moment at "
            "constant speed; for any motion with balance.any_motion)",
            any_motion_option=True,
        ),
        Strategy(
            "counter-rotations",
            (SHAKING_FORCE, SHAKING_MOMENT_CONSTANT_SPEED, SHAKING_MOMENT_ANY_MOTION),  # H = 0
            _counter_rotations,
            "shaking force and moment balancing by counterweights and geared counter-rotating "
            "discs",
        ),
        Strategy(
            MOMENTUM,
            (),  # the spec's own: Strategy.claims_of
            _momentum,
            "the unknown masses and inertias of the given elements solved so that the momentum "
            "meets the spec's claims at every state",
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
