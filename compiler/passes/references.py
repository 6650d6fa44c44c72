"""Reference pass: attach the spec's published values (e.g. a paper's printed results) to
the derived design values, so the derivation and design record show both; and compare a
printed table the spec names (`balance.references.printed`, compiler/references/
printed_tables.py) row by row with the design values it names."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace

from compiler.errors import DesignError
from compiler.ir.derivation import DesignValue, PaperComparison
from compiler.passes.base import PassOrderError, State
from compiler.references.printed_tables import TABLES, PrintedTable

PRINTED_AT = "balance.references.printed"


@dataclass(frozen=True)
class ReferencePass:
    references: Mapping[str, float]  # design-value name -> published value, in its unit
    printed: str | None = None  # a key of compiler.references.printed_tables.TABLES
    name: str = "references"

    def apply(self, state: State) -> State:
        refs = dict(self.references)
        if not refs and self.printed is None:
            return state
        if state.derivation is None:
            raise PassOrderError("references are compared after synthesis")
        comparisons = state.derivation.comparisons
        if self.printed is not None:
            table = _table(state, self.printed)
            found = _printed(state, table)
            comparisons += found[0]
            refs.update(found[1])
        results = tuple(
            replace(r, paper=refs[r.name]) if r.name in refs else r
            for r in state.derivation.results
        )
        derivation = replace(state.derivation, results=results, comparisons=comparisons)
        return replace(state, derivation=derivation)


def _table(state: State, key: str) -> PrintedTable:
    if key not in TABLES:
        known = ", ".join(sorted(TABLES))
        raise DesignError(
            [state.mechanism.diagnostic(PRINTED_AT, f"no printed table {key!r}; known: {known}")]
        )
    return TABLES[key]


def _printed(
    state: State, table: PrintedTable
) -> tuple[tuple[PaperComparison, ...], dict[str, float]]:
    """One comparison per printed row (the derived values it names must all be there);
    the printed value as the `paper` value of each design value it names."""
    assert state.derivation is not None
    values: dict[str, DesignValue] = {r.name: r for r in state.derivation.results}
    out: list[PaperComparison] = []
    paper: dict[str, float] = {}
    for row in table.rows:
        missing = [n for n in row.design_values if n not in values]
        if missing:
            raise DesignError(
                [
                    state.mechanism.diagnostic(
                        PRINTED_AT,
                        f"the printed {row.symbol} of {table.reference} is compared with "
                        f"{missing[0]}, which this design does not have",
                    )
                ]
            )
        derived = [values[n].value for n in row.design_values]
        # printed to 3 or 4 significant digits: agreement to the printed digits
        agrees = all(math.isclose(d, row.value, rel_tol=1e-3) for d in derived)
        shown = f"`{row.symbol} = {derived[0]:.6g} {row.unit}`"
        if len(derived) > 1:  # the same value on several legs (each one in the design table)
            shown += f" (x{len(derived)})"
        out.append(
            PaperComparison(
                f"{table.reference}, {row.symbol}",
                f"`{row.symbol} = {row.value:.6g} {row.unit}`",
                shown,
                agrees,
                row.reason,
            )
        )
        paper.update(dict.fromkeys(row.design_values, row.value))
    return tuple(out), paper
