"""Issue 20: inputs read once (item 14): a spec given as a pipe (`<(cat spec.yaml)`) is
read once and compiled from those bytes, whether the cache is on or off."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

from compiler.output import MANIFEST
from tests.test_cli import REPO, _env

SPEC = REPO / "specs" / "fourbar_rrr.yaml"
GENERATED = REPO / "generated" / "fourbar_rrr"


@pytest.mark.parametrize("cache", ["on", "off"])
def test_a_spec_given_as_a_pipe_is_read_once(tmp_path: Path, cache: str) -> None:
    # before: "empty spec" (the cache read the pipe, then the loader read it again)
    out = tmp_path / "out"
    r = subprocess.run(
        [
            "bash",
            "-c",
            '"$0" -m compiler.cli compile <(cat "$1") -o "$2"',
            sys.executable,
            SPEC,
            out,
        ],
        cwd=REPO,
        env=_env(BALANCE_CACHE_DIR=str(tmp_path / "cache"), BALANCE_CACHE=cache),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    for name in ("original.sdf", "balanced.sdf", "plant.py", "design.json"):
        assert (out / name).read_bytes() == (GENERATED / name).read_bytes(), name
    # the manifest records the hash of the bytes compiled (before: of an empty re-read)
    manifest = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    assert manifest["spec"]["sha256"] == hashlib.sha256(SPEC.read_bytes()).hexdigest()
