"""The limits on what balance-compiler reads (docs/security.md, "Limits on input sizes"):
spec and study files are read through here with a size cap, so that `/dev/zero` or a huge
or endless file cannot exhaust memory; entries of the compile cache must be regular files
(a FIFO or a device there is refused without blocking on it); JSON is parsed with a bound
on its nesting. Light: the standard library only. (A compiled directory's files:
compiler.verify.files, 64 MiB each; manifests: compiler.ownership, 4 MiB.)

- a spec or study file: at most MAX_SPEC_BYTES (it may be a pipe: `<(cat spec.yaml)`);
- a cache entry: at most MAX_RECORD_BYTES;
- JSON nested at most MAX_JSON_DEPTH levels (YAML: compiler.spec.yaml_source, 64 too).
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any, Final

MIB: Final = 2**20
MAX_SPEC_BYTES: Final = 16 * MIB
MAX_RECORD_BYTES: Final = 64 * MIB
MAX_JSON_DEPTH: Final = 64


class InputTooLarge(OSError):
    """A file over its cap, or not a regular file where one is required: an OSError, so
    that every reader's `except OSError` reports it (strerror says what)."""

    def __init__(self, path: Path | str, message: str):
        super().__init__(0, message, str(path))


def _size(n: int) -> str:
    return f"{n // MIB} MiB" if n % MIB == 0 else f"{n} bytes"


def read_bytes(path: Path | str, cap: int, *, regular: bool = False) -> bytes:
    """At most `cap` bytes of the file at `path` (InputTooLarge beyond). `regular`: the
    file must be a regular file, not reached through a symlink; it is opened without
    blocking, so a FIFO is refused, not waited on."""
    flags = os.O_RDONLY | getattr(os, "O_CLOEXEC", 0)
    if regular:
        flags |= os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0)
    fd = os.open(path, flags)
    with os.fdopen(fd, "rb") as f:
        if regular:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise InputTooLarge(path, "not a regular file")
            os.set_blocking(fd, True)
        data = f.read(cap + 1)
    if len(data) > cap:
        raise InputTooLarge(path, f"larger than {_size(cap)} (the limit of this input)")
    return data


def read_text(path: Path | str, cap: int, *, regular: bool = False) -> str:
    """read_bytes as UTF-8 text (UnicodeDecodeError when it is not)."""
    return read_bytes(path, cap, regular=regular).decode("utf-8")


def depth(data: Any) -> int:
    """How deeply JSON data nests (a scalar: 0), without recursion."""
    deepest, todo = 0, [(data, 1)]
    while todo:
        item, d = todo.pop()
        if isinstance(item, dict | list):
            deepest = max(deepest, d)
            children = item.values() if isinstance(item, dict) else item
            todo.extend((c, d + 1) for c in children if isinstance(c, dict | list))
    return deepest


def loads_json(text: str | bytes, max_depth: int = MAX_JSON_DEPTH) -> Any:
    """json.loads, ValueError (not RecursionError) beyond `max_depth` levels of nesting."""
    try:
        data = json.loads(text)
    except RecursionError:
        raise ValueError(f"nested more than {max_depth} levels deep") from None
    if depth(data) > max_depth:
        raise ValueError(f"nested more than {max_depth} levels deep")
    return data
