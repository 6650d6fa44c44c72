"""Issue 20, item 13: every emitted plant.py (linkage, serial arm, robot) answers a bad
`--out` and a missing or broken model file with one line and exit 2, writing nothing."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.test_cli import GENERATED

KINDS = ["fourbar_force", "serial_rrr_planar", "rpr3_idler"]  # linkage, arm, robot scripts


def _script(tmp: Path, design: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(tmp / design / "plant.py"), *args],
        cwd=tmp,
        capture_output=True,
        text=True,
        timeout=600,
        env=dict(os.environ, MPLBACKEND="Agg"),
    )


def _one_line(proc: subprocess.CompletedProcess[str], *needles: str) -> None:
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("plant.py: error: "), proc.stderr
    for n in needles:
        assert n in lines[0], (n, proc.stderr)


@pytest.fixture(params=KINDS)
def design(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    pytest.importorskip("pydrake")
    shutil.copytree(GENERATED / request.param, tmp_path / request.param)
    return str(request.param)


def test_out_naming_an_existing_file_is_one_line(tmp_path: Path, design: str) -> None:
    # before: the robot script ended in a FileExistsError traceback; the others printed
    # their usage too
    mine = tmp_path / "notes.txt"
    mine.write_text("mine\n", encoding="utf-8")
    proc = _script(tmp_path, design, "--out", str(mine))
    _one_line(proc, f"--out {mine}: exists and is not a directory")
    assert mine.read_text(encoding="utf-8") == "mine\n"


@pytest.mark.parametrize("damage", ["missing", "broken"])
def test_a_missing_or_broken_model_is_one_line(tmp_path: Path, design: str, damage: str) -> None:
    # before: a traceback from Drake's parser (and a claimed, empty output directory)
    sdf = tmp_path / design / "original.sdf"
    if damage == "missing":
        sdf.unlink()
    else:
        text = sdf.read_text(encoding="utf-8")
        sdf.write_text(text[: len(text) // 2], encoding="utf-8")
    proc = _script(tmp_path, design, "--out", "sim")
    needle = "no such model file" if damage == "missing" else "cannot load or simulate the model"
    _one_line(proc, f"{sdf}: {needle}")
    assert not (tmp_path / "sim").exists()
