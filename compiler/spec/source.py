"""Reading a spec file's text: a located error (exit 2) when it is unreadable or not UTF-8.
Light on purpose (no pydantic, no YAML): the document registry reads a spec before it knows
which format's modules to import."""

from __future__ import annotations

from compiler.errors import Diagnostic, SpecError
from compiler.limits import MAX_SPEC_BYTES, read_text


def read_spec(path: str) -> str:
    """The text of the spec (or study) file at `path`, at most MAX_SPEC_BYTES (16 MiB:
    `balance check /dev/zero` is refused, not read until memory runs out); a pipe is read
    as a file is."""
    try:
        return read_text(path, MAX_SPEC_BYTES)
    except UnicodeDecodeError as e:
        raise SpecError([Diagnostic(path, 1, 1, "", f"not UTF-8 text: {e.reason}")]) from None
    except OSError as e:
        raise SpecError(
            [Diagnostic(path, 1, 1, "", f"cannot read the spec: {e.strerror}")]
        ) from None
