"""The compile cache: the rendered artifacts of a spec, on disk, outside the repository.

A fresh `balance compile` spends most of its time importing sympy and deriving; the same
spec compiled by the same compiler gives the same bytes (the outputs are deterministic),
so they are kept and handed back when nothing that could change them has changed. The key
is a SHA-256 of:

- the spec's bytes and the path it was given as (diagnostics and outputs may name it);
- the compiler: every source file of the `compiler` package and every template (bytes and
  relative names), the Python version and the versions of the libraries that shape the
  output (sympy, numpy, jinja2, pydantic, pyyaml).

Where: `$BALANCE_CACHE_DIR`, else `$XDG_CACHE_HOME/balance-compiler`, else
`~/.cache/balance-compiler`. `BALANCE_CACHE=off` (or `compile --no-cache`) disables it.
Only successful compiles are stored. An entry is one JSON file written to a temporary
name and renamed into place (atomic: concurrent compiles of one spec write the same bytes,
and a reader sees a whole entry or none); it carries its key and a digest of its
artifacts, and anything that does not parse or match is a miss, recompiled and
overwritten: so is an entry that is not a regular file (a FIFO, a symlink to /dev/zero),
larger than compiler.limits.MAX_RECORD_BYTES or nested deeper than MAX_JSON_DEPTH. A
cache that cannot be read or written (permissions, a full disk) is skipped: the compile
never fails because of it.

This module imports nothing heavy: a hit costs no sympy, numpy or pydantic import.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import tempfile
from collections.abc import Callable
from functools import cache
from pathlib import Path

FORMAT = 1
LIBRARIES = ("sympy", "numpy", "jinja2", "pydantic", "pyyaml")


def enabled() -> bool:
    return os.environ.get("BALANCE_CACHE", "").strip().lower() not in ("off", "0", "no", "false")


def directory() -> Path:
    explicit = os.environ.get("BALANCE_CACHE_DIR")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg and os.path.isabs(xdg) else Path.home() / ".cache"
    return base / "balance-compiler"


@cache
def fingerprint() -> str:
    """The compiler's identity: its sources, templates, Python and library versions."""
    from importlib import metadata, resources

    h = hashlib.sha256()
    h.update(f"format {FORMAT}\0python {sys.version}\0".encode())
    for lib in LIBRARIES:
        try:
            version = metadata.version(lib)
        except metadata.PackageNotFoundError:
            version = "-"
        h.update(f"{lib} {version}\0".encode())
    root = Path(__file__).resolve().parent
    for p in sorted(root.rglob("*.py")):
        h.update(p.relative_to(root).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
    templates = resources.files("compiler.templates")
    for t in sorted(templates.iterdir(), key=lambda t: t.name):
        if t.name.endswith(".j2"):
            h.update(b"templates/" + t.name.encode() + b"\0" + t.read_bytes() + b"\0")
    return h.hexdigest()


def key(spec_path: str, spec_bytes: bytes) -> str:
    h = hashlib.sha256()
    h.update(fingerprint().encode() + b"\0" + spec_path.encode("utf-8", "surrogateescape"))
    h.update(b"\0" + spec_bytes)
    return h.hexdigest()


def _digest(name: str, files: dict[str, str]) -> str:
    return hashlib.sha256(
        json.dumps([name, files], sort_keys=True, ensure_ascii=False).encode()
    ).hexdigest()


def load(k: str) -> tuple[str, dict[str, str]] | None:
    """The (spec name, artifacts) stored under key `k`, or None."""
    from compiler.limits import MAX_RECORD_BYTES, loads_json, read_bytes

    try:  # a regular file, not a symlink, FIFO or device; bounded in size and nesting
        entry = loads_json(read_bytes(directory() / f"{k}.json", MAX_RECORD_BYTES, regular=True))
        name, files = entry["name"], entry["files"]
        ok = (
            entry.get("format") == FORMAT
            and entry.get("key") == k
            and isinstance(name, str)
            and isinstance(files, dict)
            and all(isinstance(a, str) and isinstance(b, str) for a, b in files.items())
            and entry.get("digest") == _digest(name, files)
        )
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None
    return (name, files) if ok else None


def store(k: str, name: str, files: dict[str, str]) -> None:
    """Keep the artifacts under key `k` (atomically; silently skipped if impossible)."""
    entry = {"format": FORMAT, "key": k, "name": name, "files": files}
    entry["digest"] = _digest(name, files)
    d = directory()
    tmp = None
    try:
        d.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{k[:16]}.", suffix=".tmp", dir=d)
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(entry, f, ensure_ascii=False)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, d / f"{k}.json")
        tmp = None
    except OSError:
        pass
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def compiled(
    spec_path: str,
    data: bytes,
    compile_fn: Callable[[], tuple[str, dict[str, str]]],
    use: bool = True,
) -> tuple[str, dict[str, str]]:
    """(spec name, artifacts) of the spec `data` read from `spec_path` (once, by the
    caller: a pipe cannot be read twice): from the cache when an entry for these spec
    bytes and this compiler exists, else `compile_fn()` (the compile of exactly these
    bytes, whose errors propagate, uncached), stored for next time."""
    if not (use and enabled()):
        return compile_fn()
    k = key(spec_path, data)
    hit = load(k)
    if hit is not None:
        return hit
    from compiler.errors import collecting_warnings, warn

    with collecting_warnings() as warned:
        name, files = compile_fn()
    for w in warned:
        warn(w)
    if warned:  # not cached: a spec with warnings shows them on every compile
        return name, files
    store(k, name, files)  # the artifacts of the bytes the key hashes
    return name, files
