"""Getting started: `balance new KIND NAME` writes a starter spec that compiles and
verifies as written and never overwrites a file; the Python API's example in docs/api.md
runs."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from compiler.starters import KINDS
from tests.test_cli import REPO, balance

API_DOC = REPO / "docs" / "api.md"


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_every_starter_checks(kind: str, tmp_path: Path) -> None:
    proc = balance("new", kind, "demo", cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    spec = tmp_path / "demo.yaml"
    text = spec.read_text(encoding="utf-8")
    assert "\nname: demo\n" in text and text.count("#") > 10  # named and commented
    check = balance("check", spec, cwd=tmp_path)
    assert check.returncode == 0, check.stdout + check.stderr


def test_new_fourbar_then_verify_passes(tmp_path: Path) -> None:
    assert balance("new", "fourbar", "demo", cwd=tmp_path).returncode == 0
    proc = balance("verify", "demo.yaml", "--no-dynamic", cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "PASS demo" in proc.stdout


def test_new_never_overwrites_and_rejects_bad_input(tmp_path: Path) -> None:
    spec = tmp_path / "demo.yaml"
    spec.write_text("mine\n", encoding="utf-8")
    proc = balance("new", "fourbar", "demo", cwd=tmp_path)
    assert proc.returncode == 2 and "never overwrites" in proc.stderr
    assert spec.read_text(encoding="utf-8") == "mine\n"
    proc = balance("new", "hexapod", "x", cwd=tmp_path)
    assert proc.returncode == 2 and "unknown kind 'hexapod'" in proc.stderr
    proc = balance("new", "fourbar", "two words", cwd=tmp_path)
    assert proc.returncode == 2 and "ASCII identifier" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demo.yaml"]


def test_the_api_example_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    text = API_DOC.read_text(encoding="utf-8")
    m = re.search(r"<!-- example -->\n```python\n(.*?)\n```", text, re.S)
    assert m, "docs/api.md has no example block"
    shutil.copytree(REPO / "specs", tmp_path / "specs")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    exec(compile(m.group(1), str(API_DOC), "exec"), {})  # the documented example, as written
    assert (tmp_path / "out" / "verify" / "model" / "balanced.sdf").is_file()
