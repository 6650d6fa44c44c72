"""Reading a spec file's text: a located error (exit 2) when it is unreadable or not UTF-8.
Light on purpose (no pydantic, no YAML): the document registry reads a spec before it knows
which format's modules to import."""

from __future__ import annotations

from compiler.errors import Diagnostic, SpecError


def read_spec(path: str) -> str:
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except UnicodeDecodeError as e:
        raise SpecError([Diagnostic(path, 1, 1, "", f"not UTF-8 text: {e.reason}")]) from None
    except OSError as e:
        raise SpecError(
            [Diagnostic(path, 1, 1, "", f"cannot read the spec: {e.strerror}")]
        ) from None
