"""Reference pass: attach the spec's published values (e.g. a paper's printed results) to
the derived design values, so the derivation and design record show both."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

from compiler.passes.base import PassOrderError, State


@dataclass(frozen=True)
class ReferencePass:
    references: Mapping[str, float]  # design-value name -> published value, in its unit
    name: str = "references"

    def apply(self, state: State) -> State:
        refs = self.references
        if not refs:
            return state
        if state.derivation is None:
            raise PassOrderError("references are compared after synthesis")
        results = tuple(
            replace(r, paper=refs[r.name]) if r.name in refs else r
            for r in state.derivation.results
        )
        return replace(state, derivation=replace(state.derivation, results=results))
