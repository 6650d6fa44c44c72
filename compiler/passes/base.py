"""Passes and the pipeline state they transform.

A pass is a small frozen dataclass with a `name` and one `apply(state) -> state`
method. The pipeline runs passes in order and verifies the IR after each one, so a broken
pass is caught where it breaks. A pass refuses to run out of order (it checks what the
state already holds) instead of producing nonsense.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from compiler.errors import PassOrderError
from compiler.ir.config import LoadedSpec
from compiler.ir.derivation import Derivation
from compiler.ir.mechanism import Mechanism
from compiler.ir.simulation import SimulationChoices
from compiler.ir.stages import Stage
from compiler.ir.study import AlphaStudy

__all__ = ["Pass", "PassOrderError", "State"]  # PassOrderError: compiler/errors.py


@dataclass(frozen=True)
class State:
    spec: LoadedSpec
    mechanism: Mechanism  # the design being transformed
    original: Mechanism | None = None  # the decomposed mechanism before balancing
    derivation: Derivation | None = None
    assembled: bool = False  # the assembly pass has checked the full motion
    study: AlphaStudy | None = None  # the free-angle study of an added Assur group
    # design stages a strategy's passes add between the original and the final design
    # (compiler/ir/stages.py), in order; the pipeline adds the first and the last
    stages: tuple[Stage, ...] = ()
    simulation: SimulationChoices | None = None  # the simulation pass's choices

    def verify(self) -> None:
        """The mechanism being transformed, the original and every stage
        (`Mechanism.verify()`)."""
        self.mechanism.verify()
        if self.original is not None:
            self.original.verify()
        for s in self.stages:
            s.mechanism.verify()


class Pass(Protocol):
    @property
    def name(self) -> str: ...

    def apply(self, state: State) -> State: ...
