"""Issue 20, items 4, 7-12, 15: no internal error (exit 3) from any input. Crafted compiled
directories, huge or non-regular files, deep nesting, huge counts, bad Dask addresses and
odd names are located errors (exit 2, nothing written). In-process through the real
command line (typer's CliRunner); each test failed on the code before the fix."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from compiler.cli import app

REPO = Path(__file__).resolve().parents[1]
GENERATED = REPO / "generated"
LONG = "x" * 300  # longer than NAME_MAX (255): ENAMETOOLONG


def run(*args: object) -> tuple[int, str, str]:
    """`balance ARGS` in this process: (exit code, stdout, stderr); an exception that
    escapes the command (a bug: exit 3 from main()) fails the test."""
    r = CliRunner().invoke(app, [str(a) for a in args])
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r.exit_code, r.stdout, r.stderr


def one_error(stderr: str) -> str:
    lines = stderr.splitlines()
    assert lines and all(line.startswith("error: ") for line in lines), stderr
    assert "Traceback" not in stderr and "internal error" not in stderr, stderr
    return stderr


# ---- item 12: odd names on the command line ---------------------------------------------
@pytest.mark.parametrize("name", ["", ".", "..", "/", "x/..", ".yaml"])
def test_new_with_an_empty_or_dot_name_is_exit_2(name: str, tmp_path: Path) -> None:
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        code, _, err = run("new", "fourbar", name)
    finally:
        os.chdir(cwd)
    assert code == 2, err
    assert "name" in one_error(err)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", ["verify", "view", "check", "compile"])
def test_a_file_name_too_long_is_exit_2(command: str, tmp_path: Path) -> None:
    code, _, err = run(command, tmp_path / LONG)
    assert code == 2, err
    assert "File name too long" in one_error(err)
