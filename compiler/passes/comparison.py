"""Pass: the complete solutions of one mechanism side by side.

For the design just synthesised, the original mechanism and every alternative the spec
lists under `balance.compare` (compiled in-process from the same mechanism with that
balance section): added mass (counterweights, added links, discs), added inertia (the
own inertias of those parts about their centres), gear pairs, peak input torque and peak
joint reaction over one input turn at the spec's constant speed (the kinematics engine,
discs included, and the inverse dynamics of `compiler.model.reactions`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from compiler.ir.config import BalanceConfig
from compiler.ir.derivation import SolutionFigures
from compiler.ir.mechanism import Mechanism
from compiler.kinematics import solve
from compiler.model.dynamics import input_torque
from compiler.model.reactions import reactions
from compiler.passes.base import PassOrderError, State
from compiler.passes.counter_rotations import gear_pairs

SAMPLES = 360


def figures(label: str, strategy: str, original: Mechanism, design: Mechanism) -> SolutionFigures:
    before = {b.name: b for b in original.bodies}
    added = [b for b in design.moving_bodies if b.name not in before]
    mass = math.fsum(
        [c.mass for c in design.counterweights]
        + [b.mass for b in added]
        + [d.mass for d in design.counter_rotations]
    )
    inertia = math.fsum(
        [c.inertia for c in design.counterweights]
        + [b.inertia for b in added]
        + [d.inertia for d in design.counter_rotations]
        + [
            b.inertia - before[b.name].inertia
            for b in design.moving_bodies
            if b.name in before and b.inertia != before[b.name].inertia
        ]
    )
    th = design.input.angle0 + np.linspace(0.0, 2 * math.pi, SAMPLES, endpoint=False)
    motion = solve(design, th)
    torque = float(np.max(np.abs(input_torque(design, motion))))
    joint, peak = reactions(design, motion).peak()
    return SolutionFigures(
        label,
        strategy,
        mass,
        inertia,
        sum(gear_pairs(d) for d in design.counter_rotations),
        torque,
        peak,
        joint,
    )


@dataclass(frozen=True)
class SolutionComparison:
    """The design of strategy `strategy` against the original and each alternative
    (label, balance settings), which `compile_alternative` synthesises from the same
    mechanism (the registry gives it the whole pipeline)."""

    strategy: str
    alternatives: tuple[tuple[str, BalanceConfig], ...]
    compile_alternative: Callable[[BalanceConfig], State]
    name: str = "comparison"

    def apply(self, state: State) -> State:
        if state.derivation is None or state.original is None:
            raise PassOrderError("the comparison needs a balanced design")
        if not self.alternatives:
            return state
        rows = [
            figures("original", "none", state.original, state.original),
            figures(self.strategy, self.strategy, state.original, state.mechanism),
        ]
        for label, balance in self.alternatives:
            alt = self.compile_alternative(balance)
            assert alt.original is not None
            rows.append(figures(label, balance.strategy, alt.original, alt.mechanism))
        deriv = replace(state.derivation, solutions=tuple(rows))
        return replace(state, derivation=deriv)
