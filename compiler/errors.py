"""Diagnostics shared by every stage.

A `Diagnostic` names where (file, line, column), which field (a dotted path into the
spec), what was expected and what was found. Stages collect them and raise one
`SpecError` carrying all of them; the CLI prints one line per diagnostic and exits 2.
Infeasible designs are `DesignError`s (also exit 2): they name the violated condition
and the parameter to change. Neither ever reaches the user as a traceback.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass

_LINE_BREAKING = frozenset("\x85\u2028\u2029")


def printable(text: object) -> str:
    """`text` for a terminal line: control characters (newline, carriage return, escape,
    ...) and Unicode line separators become Python-style backslash escapes; everything
    else is kept."""
    s = str(text)
    if s.isprintable() and not any(ch in _LINE_BREAKING for ch in s):
        return s
    out = []
    for ch in s:
        if ch.isprintable() and ch not in _LINE_BREAKING:
            out.append(ch)
        else:
            out.append(ascii(ch)[1:-1])
    return "".join(out)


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
        """One line: file, field and message escaped (`printable`), so that nothing in a
        file name or in spec text can end the line or forge another diagnostic. A line of
        0 means a path without a position (an output directory)."""
        where = printable(self.file)
        if self.line > 0:
            where += f":{self.line}:{self.column}"
        message = printable(self.message)
        return (
            f"{where}: {printable(self.field)}: {message}" if self.field else f"{where}: {message}"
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


# ---- warnings: located like diagnostics, never fatal ------------------------------------
class PassOrderError(Exception):
    """A pass ran before the passes it depends on, or a model was asked for what its
    inputs do not define: a compiler bug (exit code 3), not a user's error."""


class SpecWarning(UserWarning):
    """A located warning (e.g. a bare number read in SI), for callers without a sink."""


_SINK: ContextVar[Callable[[Diagnostic], None] | None] = ContextVar("warning_sink", default=None)


def warn(d: Diagnostic) -> None:
    """Report a located warning: to the sink installed by the CLI or `collecting_warnings`,
    else as a Python `SpecWarning` (notebooks show it)."""
    sink = _SINK.get()
    if sink is None:
        warnings.warn(str(d), SpecWarning, stacklevel=2)
    else:
        sink(d)


def set_warning_sink(sink: Callable[[Diagnostic], None] | None) -> None:
    """The CLI's sink (prints each warning once on stderr), for the rest of the command."""
    _SINK.set(sink)


@contextmanager
def collecting_warnings() -> Iterator[list[Diagnostic]]:
    """Collect the warnings raised inside the block (and pass none on)."""
    got: list[Diagnostic] = []
    token = _SINK.set(got.append)
    try:
        yield got
    finally:
        _SINK.reset(token)
