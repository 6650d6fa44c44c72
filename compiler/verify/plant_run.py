"""The dynamic checks run a compiled directory's plant.py: in a subprocess, with a time limit.

Verifying a directory executes its plant.py (the artifact users run; `--no-dynamic` does
not run it): whatever the file holds runs with the user's rights (docs/security.md). It
runs in a separate Python process, never in verify's own: `raise SystemExit(0)`, a syntax
error, an exception, a crash or an endless loop in it cannot end, hang or alter verify;
each is one located error (exit 2). The process works in a private temporary directory
holding the bytes verify read (plant.py, the models, design.json: compiler.verify.files),
never the compiled directory itself, so that the simulated files are the judged ones; it
imports the script under a private name, calls the requested functions and hands back
their arrays as an .npz file (no pickle) and their numbers as JSON.

The time limit is PLANT_TIME_LIMIT seconds, or $BALANCE_PLANT_TIME_LIMIT; past it the
process (and anything it started, its session) is killed.

`python -m compiler.verify.plant_run WORKDIR` is the subprocess's side.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

from compiler.errors import CompilerError, Diagnostic

PLANT_TIME_LIMIT = 900.0  # s; the slowest shipped design's dynamic check takes about a minute
PLANT = "plant.py"
_REQUEST, _RESULT, _ARRAYS, _ERROR = "request.json", "result.json", "result.npz", "error.json"


class PlantError(CompilerError):
    """plant.py did not give the simulation verify asked for: exit 2, located in it."""

    def __init__(self, path: Path | str, message: str, line: int = 1, col: int = 1):
        super().__init__([Diagnostic(str(path), line, col, "", message)])


def time_limit() -> float:
    raw = os.environ.get("BALANCE_PLANT_TIME_LIMIT", "").strip()
    try:
        value = float(raw) if raw else PLANT_TIME_LIMIT
    except ValueError:
        return PLANT_TIME_LIMIT
    return value if math.isfinite(value) and value > 0 else PLANT_TIME_LIMIT


@dataclass(frozen=True)
class Call:
    """One call of a plant.py function: `fn(*args)`, then `then(result)` when given.
    An argument is a number, `{"file": name}` (a model of the directory) or `{"const":
    NAME, "times": x}` (the script's constant, scaled)."""

    fn: str
    args: tuple[Any, ...] = ()
    then: str | None = None
    keys: tuple[str, ...] = ()  # the arrays the result must hold


@dataclass(frozen=True)
class PlantRun:
    constants: dict[str, Any]
    results: list[dict[str, Any]]  # per call: arrays (np.ndarray) or, with `then`, numbers
    seconds: list[float]


def run_plant(
    directory: Path,
    models: list[str],
    constants: list[str],
    calls: list[Call],
    limit: float | None = None,
) -> PlantRun:
    """Run `calls` of the plant.py of `directory` (as compiler.verify.files read it, with
    the model files `models`) in a subprocess; PlantError (exit 2) when it fails."""
    from compiler.verify.files import model_text, read_bytes

    shown = Path(directory) / PLANT
    files = {PLANT: read_bytes(shown)}
    for name in models:
        files[name] = model_text(Path(directory) / name).encode("utf-8")
    with contextlib.suppress(FileNotFoundError):  # a robot's plant.py reads its drive there
        files["design.json"] = read_bytes(Path(directory) / "design.json")
    work = Path(tempfile.mkdtemp(prefix="balance-plant-"))
    try:
        for name, data in files.items():
            (work / name).write_bytes(data)
        request = {
            "constants": constants,
            "calls": [{"fn": c.fn, "args": list(c.args), "then": c.then} for c in calls],
        }
        (work / _REQUEST).write_text(json.dumps(request), encoding="utf-8")
        _spawn(work, shown, time_limit() if limit is None else limit)
        return _collect(work, shown, calls, constants)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _spawn(work: Path, shown: Path, limit: float) -> None:
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.Popen(
        [sys.executable, "-m", "compiler.verify.plant_run", str(work)],
        cwd=work,
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group: killed whole on a timeout
    )
    try:
        _, err = proc.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(OSError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise PlantError(
            shown, f"did not finish its simulation within {limit:g} s (killed)"
        ) from None
    finally:
        with contextlib.suppress(OSError):  # whatever it left running in its session
            os.killpg(proc.pid, signal.SIGKILL)
    if (work / _ERROR).is_file():
        doc = json.loads((work / _ERROR).read_text(encoding="utf-8"))
        raise PlantError(shown, str(doc["message"]), int(doc["line"]), int(doc["col"]))
    if proc.returncode < 0:
        name = signal.Signals(-proc.returncode).name
        raise PlantError(shown, f"its simulation crashed (signal {name})")
    if proc.returncode != 0 or not (work / _RESULT).is_file():
        last = (err or b"").decode("utf-8", "replace").strip().splitlines()[-1:]
        why = f": {' '.join(last[0].split())[:200]}" if last else ""
        raise PlantError(
            shown,
            f"ended (exit status {proc.returncode}) without the simulation verify asked for{why}",
        )


def _collect(work: Path, shown: Path, calls: list[Call], constants: list[str]) -> PlantRun:
    import numpy as np

    try:
        doc = json.loads((work / _RESULT).read_text(encoding="utf-8"))
        with np.load(work / _ARRAYS, allow_pickle=False) as z:
            arrays = {k: np.asarray(z[k], dtype=np.float64) for k in z.files}
        numbers = [
            {str(k): float(v) for k, v in doc["numbers"][str(i)].items()}
            for i, c in enumerate(calls)
            if c.then is not None
        ]
        consts = {n: doc["constants"][n] for n in constants}
        seconds = [float(s) for s in doc["seconds"]]
    except (OSError, KeyError, TypeError, ValueError, AttributeError) as e:
        raise PlantError(shown, f"its simulation's results cannot be read: {e!r}") from None
    results: list[dict[str, Any]] = []
    for i, call in enumerate(calls):
        if call.then is not None:
            results.append(numbers.pop(0))
            continue
        run = {k.split("/", 1)[1]: a for k, a in arrays.items() if k.startswith(f"{i}/")}
        lengths = {a.shape for a in run.values()}
        missing = [k for k in call.keys if k not in run]
        if (
            missing
            or len(lengths) != 1
            or len(next(iter(lengths))) != 1
            or not run[call.keys[0]].size
        ):
            raise PlantError(
                shown,
                f"{call.fn}() returned no equal-length series {', '.join(call.keys)}"
                + (f" (missing {', '.join(missing)})" if missing else ""),
            )
        results.append(run)
    return PlantRun(consts, results, seconds)


# ---- the subprocess ---------------------------------------------------------------------------
def _load(path: Path) -> ModuleType:
    module = ModuleType("_balance_plant")
    module.__file__ = str(path)
    exec(compile(path.read_bytes(), str(path), "exec"), module.__dict__)  # the artifact
    return module


def _arg(module: ModuleType, work: Path, a: Any) -> Any:
    if isinstance(a, dict) and "file" in a:
        return str(work / a["file"])
    if isinstance(a, dict):
        value = getattr(module, a["const"])
        return value * a["times"] if "times" in a else value
    return a


def _where(e: BaseException, path: Path) -> tuple[int, int]:
    if isinstance(e, SyntaxError) and e.filename == str(path):
        return e.lineno or 1, e.offset or 1
    line = 1
    for frame in traceback.extract_tb(e.__traceback__):
        if frame.filename == str(path):
            line = frame.lineno or 1
    return line, 1


def _run(work: Path) -> None:
    import numpy as np

    request = json.loads((work / _REQUEST).read_text(encoding="utf-8"))
    module = _load(work / PLANT)
    constants = {}
    for name in request["constants"]:
        value = getattr(module, name)
        if not isinstance(value, int | float | str) or isinstance(value, bool):
            raise TypeError(f"{name} is not a number or a name: {value!r}")
        constants[name] = value
    arrays: dict[str, Any] = {}
    numbers: dict[int, dict[str, float]] = {}
    seconds = []
    for i, call in enumerate(request["calls"]):
        t0 = time.perf_counter()
        result = getattr(module, call["fn"])(*(_arg(module, work, a) for a in call["args"]))
        seconds.append(time.perf_counter() - t0)
        if call["then"] is not None:
            numbers[i] = {
                str(k): float(v) for k, v in getattr(module, call["then"])(result).items()
            }
        else:
            for k, v in dict(result).items():
                arrays[f"{i}/{k}"] = np.asarray(v, dtype=np.float64)
    np.savez(work / _ARRAYS, **arrays)
    doc = {"constants": constants, "numbers": numbers, "seconds": seconds}
    (work / _RESULT).write_text(json.dumps(doc), encoding="utf-8")


def main(argv: list[str]) -> int:
    work = Path(argv[1])
    try:
        _run(work)
    except BaseException as e:  # noqa: BLE001 (anything plant.py raises is reported)
        with contextlib.suppress(OSError):
            os.unlink(work / _RESULT)
        line, col = _where(e, work / PLANT)
        if isinstance(e, SystemExit):
            what = f"raised SystemExit({e.code!r}) before its simulation finished"
        else:
            what = f"{type(e).__name__}: {' '.join(str(e).split())[:300]}"
        (work / _ERROR).write_text(
            json.dumps({"message": what, "line": line, "col": col}), encoding="utf-8"
        )
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
