"""Reading a spec file's text: a located error (exit 2) when it is unreadable or not UTF-8.
Light on purpose (no pydantic, no YAML): the document registry reads a spec before it knows
which format's modules to import."""

from __future__ import annotations

from compiler.errors import Diagnostic, SpecError
from compiler.limits import MAX_SPEC_BYTES, read_bytes


def read_spec(path: str) -> str:
    return spec_text(read_spec_bytes(path), path)


def read_spec_bytes(path: str) -> bytes:
    """The spec file's bytes, read once: a pipe (`<(cat spec.yaml)`) cannot be read twice,
    so whoever needs them (the cache key, the manifest's hash, the loader) shares these.
    At most MAX_SPEC_BYTES (16 MiB): `balance check /dev/zero` is refused, not read until
    memory runs out."""
    try:
        return read_bytes(path, MAX_SPEC_BYTES)
    except OSError as e:
        raise SpecError(
            [Diagnostic(path, 1, 1, "", f"cannot read the spec: {e.strerror}")]
        ) from None


def spec_text(data: bytes, path: str) -> str:
    """The spec's bytes as text (UTF-8, newlines as a text-mode read gives them)."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SpecError([Diagnostic(path, 1, 1, "", f"not UTF-8 text: {e.reason}")]) from None
    return text.replace("\r\n", "\n").replace("\r", "\n")
