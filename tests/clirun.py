"""Running `balance` from a test: in this process through typer's CliRunner (`balance`, the
default: no interpreter start, no imports paid again), or in a fresh interpreter
(`balance_process`: only where the process itself is the subject: hash seeds, what is
imported, a terminal, signals, concurrent processes, the console entry point).

Both return a CompletedProcess (returncode, stdout, stderr). In this process an exception
that escapes a command is what the console entry point (compiler.cli.main) would report as
an internal error: returncode 3, and its traceback appended to stderr, so that a test's
`no_traceback` or exit-code assertion fails on it as it would on the process's."""

from __future__ import annotations

import contextlib
import contextvars
import functools
import os
import subprocess
import sys
import traceback
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TIMEOUT = 300
EXIT_INTERNAL = 3


def _env(**extra: str) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    env["MPLBACKEND"] = "Agg"
    env.update(extra)
    return env


def _argv(*args: object) -> list[str]:
    return [sys.executable, "-m", "compiler.cli", *map(str, args)]


def balance_process(
    *args: object, cwd: Path = REPO, **env: str
) -> subprocess.CompletedProcess[str]:
    """Run `balance ARGS...` in a fresh interpreter."""
    return subprocess.run(
        _argv(*args),
        cwd=cwd,
        env=_env(**env),
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )


# Variables that act only when an interpreter starts: a call setting one needs a process.
_PROCESS_ONLY = ("PYTHONHASHSEED", "PYTHONPATH", "PYTHONIOENCODING", "PYTHONUTF8")


def balance(*args: object, cwd: Path = REPO, **env: str) -> subprocess.CompletedProcess[str]:
    """`balance ARGS...` in this process (typer's CliRunner), in `cwd`, with `env` set
    for the call (restored after); stdout and stderr apart, neither a terminal."""
    if any(k in env for k in _PROCESS_ONLY):
        raise ValueError(f"{sorted(env)}: set at interpreter start: use balance_process")
    from typer.testing import CliRunner

    from compiler.cli import app

    argv = [str(a) for a in args]
    invoke = functools.partial(
        CliRunner().invoke, app, argv, env={"MPLBACKEND": "Agg", **env}, prog_name="balance"
    )
    with contextlib.chdir(cwd):
        # in a copy of this context: what the command sets for "the rest of the command"
        # (the CLI's warning sink, a context variable) ends with it, as its process would
        r = contextvars.copy_context().run(invoke)
    code, stderr = r.exit_code, r.stderr
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        code = EXIT_INTERNAL
        stderr += "".join(traceback.format_exception(r.exception))
    return subprocess.CompletedProcess(["balance", *argv], code, r.stdout, stderr)


def under_seeds(code: str, seeds: tuple[str, ...] = ("0", "4242")) -> dict[str, str]:
    """The stdout of `python -c CODE` run from the repository in one fresh interpreter per
    hash seed (PYTHONHASHSEED), all at once; a failing run fails the test."""
    procs = {
        seed: subprocess.Popen(
            [sys.executable, "-c", code],
            cwd=REPO,
            env=_env(PYTHONHASHSEED=seed),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for seed in seeds
    }
    out = {}
    for seed, p in procs.items():
        stdout, stderr = p.communicate(timeout=TIMEOUT)
        assert p.returncode == 0, f"PYTHONHASHSEED={seed}: {stderr}"
        out[seed] = stdout
    return out
