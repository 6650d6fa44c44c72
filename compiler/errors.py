"""Diagnostics shared by every stage.

A `Diagnostic` names where (file, line, column), which field (a dotted path into the
spec), what was expected and what was found. Stages collect them and raise one
`SpecError` carrying all of them; the CLI prints one line per diagnostic and exits 2.
Infeasible designs are `DesignError`s (also exit 2): they name the violated condition
and the parameter to change. Neither ever reaches the user as a traceback.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

# A location table: dotted field path -> (line, column), both 1-based.
SourceMap = Mapping[str, tuple[int, int]]


@dataclass(frozen=True)
class Diagnostic:
    file: str
    line: int
    column: int
    field: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.column}"
        return (
            f"{where}: {self.field}: {self.message}" if self.field else f"{where}: {self.message}"
        )


class CompilerError(Exception):
    """Base of every error the CLI reports without a traceback (exit code 2)."""

    def __init__(self, diagnostics: Iterable[Diagnostic]):
        self.diagnostics = tuple(diagnostics)
        super().__init__("\n".join(str(d) for d in self.diagnostics))


class SpecError(CompilerError):
    """The spec file is malformed: syntax, schema, types, values, names."""


class DesignError(CompilerError):
    """The spec is well formed but the design is infeasible (cannot assemble, crank cannot
    turn, singular configuration in the motion, negative mass or radius of gyration)."""


def locate(source: SourceMap, field: str) -> tuple[int, int]:
    """Best location for `field`: the field itself, else its nearest located ancestor."""
    path = field
    while path:
        if path in source:
            return source[path]
        path = path.rpartition(".")[0]
    return source.get("", (1, 1))


def diagnostic(file: str, source: SourceMap, field: str, message: str) -> Diagnostic:
    line, column = locate(source, field)
    return Diagnostic(file, line, column, field, message)
