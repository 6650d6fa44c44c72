"""The shipped specs (specs/*.yaml) compiled once per test session, in this process.

`result(stem)` is the compile result of specs/<stem>.yaml (what `balance compile` derives;
the same object for every caller: treat it as read-only, and `dataclasses.replace` what a
test changes). `directory(stem)` is that result written as `balance compile -o` writes it
(artifacts and manifest), in a directory of this session: read-only as well; a test that
edits a compiled directory copies it first (`copy(stem, dest)`).

A test that compiles a shipped spec only to look at the result uses these instead of
compiling again; tests of the compiler's own determinism and of the committed generated/
compile afresh on purpose."""

from __future__ import annotations

import shutil
import tempfile
from functools import cache
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
SPECS = REPO / "specs"
_ROOT = Path(tempfile.mkdtemp(prefix="balance-test-compiled-"))


def spec_path(stem: str) -> Path:
    path = SPECS / f"{stem}.yaml"
    assert path.is_file(), f"no shipped spec {path}"
    return path


@cache
def _compiled(stem: str) -> Any:
    """compiler.documents' Compiled of specs/<stem>.yaml (document, result, artifacts),
    once a session; its artifacts also go to the session's compile cache (under the
    spec's absolute path, as `balance compile` would store them), so a `balance compile`
    of that path in this session recalls them."""
    from compiler import cache, documents

    path = str(spec_path(stem))
    c = documents.compile_path(path)
    cache.compiled(path, Path(path).read_bytes(), lambda: (c.name, c.files))
    return c


def result(stem: str) -> Any:
    """The compile result of specs/<stem>.yaml (what load_and_compile returns)."""
    return _compiled(stem).result


def artifacts(stem: str) -> dict[str, str]:
    """The emitted files of specs/<stem>.yaml by name (a fresh dict of the same texts)."""
    return dict(_compiled(stem).files)


@cache
def directory(stem: str) -> Path:
    """specs/<stem>.yaml compiled into a directory of this session, as `balance compile -o`
    writes it (the artifacts and the manifest). Read-only: copy it to edit it."""
    import hashlib

    from compiler.output import manifest_text, write_atomically

    files = artifacts(stem)
    sha = hashlib.sha256(spec_path(stem).read_bytes()).hexdigest()
    out = _ROOT / stem  # a shipped spec's name is its file's stem (generated/<name>/)
    manifest = manifest_text("balance compile", files, spec={"name": stem, "sha256": sha})
    write_atomically(out, files, manifest)
    return out


def copy(stem: str, dest: Path) -> Path:
    """A copy of `directory(stem)` at `dest` (for a test that edits the files)."""
    shutil.copytree(directory(stem), dest)
    return dest
