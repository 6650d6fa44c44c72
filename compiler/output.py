"""Atomic output: a compile replaces its output directory whole or not at all."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path


def write_atomically(out_dir: Path, files: dict[str, str]) -> None:
    """Write `files` into `out_dir`, replacing its previous content in one rename.

    Everything is written to a sibling temporary directory first; only when all files are
    on disk is the old directory moved aside and the new one renamed into place, so a
    failure at any point leaves the previous output intact.
    """
    out_dir = out_dir.resolve()
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
    try:
        for name, text in files.items():
            with open(tmp / name, "w", encoding="utf-8", newline="\n") as f:
                f.write(text)
                f.flush()
                os.fsync(f.fileno())
        os.chmod(tmp, 0o755)
        old = None
        if out_dir.exists():
            old = out_dir.parent / f".{out_dir.name}.old.{os.getpid()}"
            os.rename(out_dir, old)
        os.rename(tmp, out_dir)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def stale_files(out_dir: Path, files: dict[str, str]) -> list[str]:
    """Names whose bytes on disk differ from `files` (missing and extra files included)."""
    stale = []
    for name, text in files.items():
        p = out_dir / name
        if not p.is_file() or p.read_bytes() != text.encode("utf-8"):
            stale.append(name)
    if out_dir.is_dir():
        extra = sorted(p.name for p in out_dir.iterdir() if p.is_file() and p.name not in files)
        stale.extend(f"{name} (not produced by compile)" for name in extra)
    return stale


def write_report_file(path: Path, data: str | bytes) -> None:
    """One file of a report directory (`balance verify`'s CSV, PNG, JSON), written whole:
    to a temporary sibling, then renamed over `path`."""
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
