"""Placeholder, replaced below."""

from __future__ import annotations

from dataclasses import dataclass

from compiler.passes.base import State


@dataclass(frozen=True)
class SolutionComparison:
    name: str = "comparison"

    def apply(self, state: State) -> State:
        return state
