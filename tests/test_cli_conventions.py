"""The command line behaves like the tools a user knows: --version, -h, shell completion,
help without internal type labels, colour only on a terminal and never with NO_COLOR,
--quiet and one line per spec for verify, and --json on check, compile, verify and sweep
validated against the schemas documented in docs/cli-json.md."""

from __future__ import annotations

import json
import os
import pty
import re
import subprocess
from pathlib import Path

import pytest

from compiler.version import tool_version
from tests.clirun import balance_process
from tests.test_cli import FOURBAR, REPO, RRR, SLIDER, WRONG_CW, _argv, _env, balance

DOC = REPO / "docs" / "cli-json.md"
ARM = REPO / "specs" / "serial_rrr_planar.yaml"
COMMANDS = ("check", "compile", "verify", "sweep")
ANSI = re.compile(r"\x1b\[[0-9;]*m")


def schema(command: str) -> dict[str, object]:
    """The JSON Schema under `<!-- schema: COMMAND -->` in docs/cli-json.md."""
    text = DOC.read_text(encoding="utf-8")
    m = re.search(rf"<!-- schema: {command} -->\n```json\n(.*?)\n```", text, re.S)
    assert m, f"docs/cli-json.md has no schema block for {command}"
    return dict(json.loads(m.group(1)))


def valid(command: str, stdout: str) -> dict[str, object]:
    jsonschema = pytest.importorskip("jsonschema")
    doc = json.loads(stdout)  # stdout is the document and nothing else
    jsonschema.Draft202012Validator(schema(command)).validate(doc)
    assert doc["command"] == command and doc["tool"]["version"] == tool_version()
    return dict(doc)


def test_version() -> None:
    for flag in ("--version", "-V"):
        proc = balance(flag)
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout == f"balance-compiler {tool_version()}\n"


def test_h_is_help_and_help_has_no_type_labels() -> None:
    for cmd in ((), *((c,) for c in COMMANDS)):
        short, long = balance(*cmd, "-h"), balance(*cmd, "--help")
        assert short.returncode == long.returncode == 0, short.stderr
        assert short.stdout == long.stdout and "Usage: balance" in short.stdout
        assert not re.search(r"<(list\[|path|int|str|bool)", short.stdout), short.stdout
        assert "{" not in short.stdout.splitlines()[0], short.stdout  # `SPEC...`, not `{SPEC}`
        assert not ANSI.search(short.stdout)


def test_shell_completion_script_and_protocol() -> None:
    # the script --install-completion installs, for each shell (typer detects the user's
    # shell; its own switch names it explicitly instead)
    for shell, needle in (("bash", "complete "), ("zsh", "compdef"), ("fish", "complete ")):
        proc = balance_process(  # the script names the program the process runs as
            "--show-completion", shell, _TYPER_COMPLETE_TEST_DISABLE_SHELL_DETECTION="1"
        )
        assert proc.returncode == 0, proc.stderr
        assert "_BALANCE_COMPLETE" in proc.stdout and needle in proc.stdout, proc.stdout
    # what the bash script asks the program when the user types `balance ver<TAB>`
    proc = subprocess.run(
        _argv(),
        env=_env(_BALANCE_COMPLETE="complete_bash", COMP_WORDS="balance ver", COMP_CWORD="1"),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.stdout.split() == ["verify"], proc.stdout + proc.stderr


def _on_a_terminal(*args: object, unset: tuple[str, ...] = (), **env: str) -> str:
    """stdout and stderr of `balance ARGS` run on a pseudo-terminal, with the variables
    `unset` removed from the environment and `env` set."""
    leader, follower = pty.openpty()
    environ = {k: v for k, v in _env(**env).items() if k not in unset}
    proc = subprocess.Popen(_argv(*args), cwd=REPO, env=environ, stdout=follower, stderr=follower)
    os.close(follower)
    out = b""
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # the follower closed
            break
        if not chunk:
            break
        out += chunk
    os.close(leader)
    assert proc.wait(timeout=300) == 0, out
    return out.decode()


def test_colour_only_on_a_terminal_and_never_with_no_color() -> None:
    # a terminal, NO_COLOR absent from the environment (whatever the caller's is): colour
    tty = _on_a_terminal("check", FOURBAR, unset=("NO_COLOR",))
    assert ANSI.search(tty), tty  # `ok` in colour
    # NO_COLOR set but empty is not set (https://no-color.org): still colour
    assert ANSI.search(_on_a_terminal("check", FOURBAR, NO_COLOR=""))
    assert not ANSI.search(_on_a_terminal("check", FOURBAR, NO_COLOR="1"))
    piped = balance("check", FOURBAR, NO_COLOR="")
    assert piped.returncode == 0 and not ANSI.search(piped.stdout + piped.stderr)


def test_progress_only_on_a_terminal() -> None:
    piped = balance("check", FOURBAR, SLIDER)
    assert piped.returncode == 0 and piped.stderr == "", piped.stderr
    assert "check: done in" in _on_a_terminal("check", FOURBAR, SLIDER)


def test_check_json() -> None:
    robot, block = REPO / "specs" / "rpr3_idler.yaml", REPO / "specs" / "scott_russell.yaml"
    proc = balance("check", "--json", FOURBAR, SLIDER, ARM, robot, block)
    assert proc.returncode == 0, proc.stderr
    doc = valid("check", proc.stdout)
    kinds = [(s["name"], s["kind"]) for s in doc["specs"]]  # type: ignore[attr-defined]
    assert kinds == [
        ("fourbar_force", "planar-linkage"),
        ("slider_crank_force", "planar-linkage"),
        ("serial_rrr_planar", "serial-arm"),
        ("rpr3_idler", "planar-linkage"),  # a robot is a mechanism spec
        ("scott_russell", "scott-russell-block"),
    ]


def test_compile_json(tmp_path: Path) -> None:
    out = tmp_path / "c"
    doc = valid("compile", balance("compile", "--json", FOURBAR, "-o", out).stdout)
    (entry,) = doc["specs"]  # type: ignore[misc]
    assert entry["status"] == "written" and "balanced.sdf" in entry["files"]
    (out / "design.json").write_text("{}\n", encoding="utf-8")
    proc = balance("compile", "--check", "--json", FOURBAR, "-o", out)
    assert proc.returncode == 1
    doc = valid("compile", proc.stdout)
    assert doc["up_to_date"] is False and doc["specs"][0]["stale"] == ["design.json"]  # type: ignore[index]


def test_verify_json_one_line_and_quiet(tmp_path: Path) -> None:
    proc = balance("verify", "--no-dynamic", "--json", WRONG_CW, "-o", tmp_path / "j")
    assert proc.returncode == 1, proc.stderr
    doc = valid("verify", proc.stdout)
    assert doc["passed"] is False and doc["specs"][0]["report"]["passed"] is False  # type: ignore[index]
    line = balance("verify", "--no-dynamic", WRONG_CW, "-o", tmp_path / "l")
    assert line.returncode == 1
    (text,) = line.stdout.splitlines()  # one line for the spec
    assert "FAIL fourbar_wrong_cw" in text and "failed: exact_force_ratio" in text, text
    arm = balance("verify", "--no-dynamic", "--json", ARM, "-o", tmp_path / "a")
    assert arm.returncode == 0 and valid("verify", arm.stdout)["passed"] is True
    quiet = balance("verify", "--no-dynamic", "-q", FOURBAR, "-o", tmp_path / "q")
    assert quiet.returncode == 0 and quiet.stdout == "", quiet.stdout


def test_sweep_json(tmp_path: Path) -> None:
    proc = balance("sweep", RRR, "alpha", "--points", "24", "--json", "-o", tmp_path / "s")
    assert proc.returncode == 0, proc.stderr
    doc = valid("sweep", proc.stdout)
    assert doc["files"] and all(Path(f).is_file() for f in doc["files"])  # type: ignore[attr-defined]
    assert doc["worst"]["peak_torque"] >= doc["optimum"]["peak_torque"]  # type: ignore[index]
