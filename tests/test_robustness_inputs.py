"""Command-line fuzzing of untrusted inputs (issue 20): compiled directories whose
design.json or model files were edited or crafted, study files assembled from good and
bad pieces, and the odd command lines of the issue (names that are empty, ".", too long;
endless or deeply nested files; bad scheduler addresses; huge counts). In this process
(typer's CliRunner). Never a traceback or an exception (exit 3): exit 0, 1 (a crafted
design that fails its verification) or 2, every line on stderr `error: ...` or
`warning: ...`, and no line forged by a value of the input.

`make fuzz` runs 2,000 of these (BALANCE_FUZZ_SCALE=20; with the 8,000 command lines of
tests/test_robustness.py: 10,000); CI a fixed sample of 30.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

REPO = Path(__file__).resolve().parents[1]
GENERATED = REPO / "generated"
FOURBAR = REPO / "specs" / "fourbar_force.yaml"
SCALE = int(os.environ.get("BALANCE_FUZZ_SCALE", "1"))
EXAMPLES = 30 if SCALE == 1 else 100 * SCALE
DIRS = ("fourbar_force", "serial_rrr_planar", "scott_russell")
DEEP = "[" * 100_000 + "]" * 100_000
ODD_VALUES: tuple[Any, ...] = (
    0.5, 1e12, -5, 0, 1, 10**9, 10**30, 1e-300, float("nan"), float("inf"), True, None,
    "x", "", "../../x", "/tmp/balance_fuzz_abs", "a\nerror: forged", {}, [], [1, 2],
    {"a": 1}, DEEP,
)  # fmt: skip
# the parts of a record `verify DIR` and `view DIR` read
READ = ("verification", "spec.name", "design.claims", "design.strategy", "design.decoupled")
SDF_DAMAGE = ("empty", "truncate", "nan_mass", "huge_number", "not_utf8", "include", "symlink")
_RUNS = {"runs": 0}


def _nodes(doc: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    """The path of every node of the JSON data (dict keys and list indices), lists cut
    at 3 entries."""
    if isinstance(doc, dict):
        items: list[tuple[Any, Any]] = list(doc.items())
    elif isinstance(doc, list):
        items = list(enumerate(doc[:3]))
    else:
        return
    for k, v in items:
        yield (*prefix, k)
        yield from _nodes(v, (*prefix, k))


def _record(name: str) -> Any:
    return json.loads((GENERATED / name / "design.json").read_text(encoding="utf-8"))


PATHS = {
    name: [
        p for p in _nodes(_record(name)) if any(".".join(map(str, p)).startswith(r) for r in READ)
    ]
    for name in DIRS
}


@st.composite
def record_edit(draw: st.DrawFn) -> tuple[str, ...]:
    name = draw(st.sampled_from(DIRS))
    if draw(st.integers(0, 4)) == 0:
        return (
            "sdf",
            name,
            draw(st.sampled_from(SDF_DAMAGE)),
            draw(st.sampled_from(("verify", "view"))),
        )
    path = draw(st.sampled_from(PATHS[name]))
    action = draw(st.sampled_from(("set", "set", "set", "delete")))
    value = draw(st.sampled_from(ODD_VALUES))
    command = draw(st.sampled_from(("verify", "verify", "verify", "view")))
    return ("record", name, json.dumps(path), action, json.dumps(value), command)


def _edit_record(d: Path, path: list[Any], action: str, value: Any) -> None:
    record = d / "design.json"
    doc = json.loads(record.read_text(encoding="utf-8"))
    node = doc
    for k in path[:-1]:
        node = node[k]
    if action == "delete":
        del node[path[-1]]
    else:
        node[path[-1]] = "@DEEP@" if value == DEEP else value
    record.write_text(json.dumps(doc).replace('"@DEEP@"', DEEP), encoding="utf-8")


def _damage_sdf(d: Path, damage: str) -> None:
    sdf = d / "balanced.sdf"
    text = sdf.read_text(encoding="utf-8")
    if damage == "empty":
        sdf.write_text("", encoding="utf-8")
    elif damage == "truncate":
        sdf.write_text(text[: len(text) // 3], encoding="utf-8")
    elif damage == "nan_mass":
        a = text.index("<mass>")
        sdf.write_text(text[:a] + "<mass>nan" + text[text.index("</mass>", a) :], encoding="utf-8")
    elif damage == "huge_number":
        a = text.index("<mass>")
        sdf.write_text(
            text[:a] + "<mass>1e400" + text[text.index("</mass>", a) :], encoding="utf-8"
        )
    elif damage == "include":
        a = text.index("<model")
        uri = "<include><uri>file:///etc/passwd</uri></include>"
        sdf.write_text(text[:a] + uri + text[a:], encoding="utf-8")
    elif damage == "symlink":
        (d / "elsewhere.sdf").write_text(text, encoding="utf-8")
        sdf.unlink()
        sdf.symlink_to(d / "elsewhere.sdf")
    else:
        sdf.write_bytes(b"\xff\xfe" + text.encode("utf-8"))


# ---- study files ------------------------------------------------------------------------
PARAM_PATHS = (
    "mechanism.bodies.crank.mass", "mechanism.bodies.coupler.points.B",
    "mechanism.bodies.crank.mass.0", "mechanism", "no.such.path", "", "x" * 400,
)  # fmt: skip
RANGES = (
    '["0.5 kg", "2 kg"]', "[1, 2]", '["1 m", "2 m"]', '["2 kg", "1 kg"]', "[]", '"x"',
    '["1e400 kg", "2 kg"]', '[".nan", "1 kg"]', "[0.1, 0.2, 0.3]",
)  # fmt: skip
SMALL_STEPS = (None, 2, 3, 0, -1, 1.5, 100_001, '"x"')
POINTS = (None, 1, 2, 3, 0, 100_001, 10**7, 10**12, 2.5, '"3"')
METHODS = ("grid", "random", "sobol", "latin-hypercube", "bogus")
SCHEDULERS = (None, None, None, "garbage", "inproc://x", "http://h:1", "ucx://h:1", "")


@st.composite
def study_case(draw: st.DrawFn) -> tuple[str, ...]:
    """A study file: at most 9 points when it is valid, or over the point cap (a grid of
    2 or 3 parameters of 400 steps), never a long run."""
    method = draw(st.sampled_from(METHODS))
    big = method == "grid" and draw(st.booleans())
    n = draw(st.integers(2, 3)) if big else draw(st.integers(0, 2))
    lines = ["study_version: 1", f"name: {draw(st.sampled_from(('s', 'bad name', '')))}"]
    lines.append("parameters:")
    for i in range(n):
        lines.append(f"  p{i}:")
        lines.append(f"    path: {json.dumps(draw(st.sampled_from(PARAM_PATHS)))}")
        lines.append(f"    range: {draw(st.sampled_from(RANGES))}")
        steps = 400 if big else draw(st.sampled_from(SMALL_STEPS))
        if steps is not None:
            lines.append(f"    steps: {steps}")
    lines += ["sampling:", f"  method: {method}"]
    points = draw(st.sampled_from(POINTS))
    if points is not None:
        lines.append(f"  points: {points}")
    lines.append(f"batch_size: {draw(st.sampled_from((1, 2, 0, -3)))}")
    scheduler = draw(st.sampled_from(SCHEDULERS))
    return ("study", "\n".join(lines) + "\n", json.dumps(scheduler))


# ---- the odd command lines of the issue ------------------------------------------------
ODD_NAMES = ("", ".", "..", "/", "x" * 300, "a/b", "ok_name", "a\nb", "x.yaml", "1abc", "é")
ODD_PATHS = ("x" * 300, "/dev/null", "/dev/zero", "no_such", "deep_block", "deep_flow", "dir")


@st.composite
def odd_command(draw: st.DrawFn) -> tuple[str, ...]:
    kind = draw(st.sampled_from(("new", "path", "sweep")))
    if kind == "new":
        what = draw(st.sampled_from(("fourbar", "slider-crank", "bogus", "")))
        return ("new", what, draw(st.sampled_from(ODD_NAMES)))
    if kind == "sweep":
        return ("sweep", str(draw(st.sampled_from((0, 2, -1, 10**8, 10**12)))))
    command = draw(st.sampled_from(("check", "compile", "verify", "view")))
    return ("path", command, draw(st.sampled_from(ODD_PATHS)))


def _odd_path(root: Path, which: str) -> Path:
    if which == "deep_block":
        p = root / "deep.yaml"
        p.write_text("".join(" " * i + "k:\n" for i in range(1000)), encoding="utf-8")
        return p
    if which == "deep_flow":
        p = root / "deep.yaml"
        p.write_text("a: " + "[" * 5000 + "]" * 5000 + "\n", encoding="utf-8")
        return p
    if which == "dir":
        (root / "d").mkdir()
        return root / "d"
    return Path(which) if which.startswith("/") else root / which


def _args(case: tuple[str, ...], root: Path) -> list[str]:
    """The command line of `case`, its inputs made under `root`."""
    kind = case[0]
    if kind == "record" or kind == "sdf":
        d = root / case[1]
        shutil.copytree(GENERATED / case[1], d)
        if kind == "sdf":
            _damage_sdf(d, case[2])
        else:
            _edit_record(d, json.loads(case[2]), case[3], json.loads(case[4]))
        command = case[-1]
        if command == "verify":
            return ["verify", str(d), "--no-dynamic", "-o", str(root / "report")]
        return ["view", str(d), "-o", str(root / "page.html")]
    if kind == "study":
        (root / "study.yaml").write_text(case[1], encoding="utf-8")
        scheduler = json.loads(case[2])
        extra = [] if scheduler is None else ["--scheduler", scheduler]
        return ["study", str(FOURBAR), str(root / "study.yaml"), "-o", str(root / "o"), *extra]
    if kind == "new":
        return ["new", case[1], case[2]]
    if kind == "sweep":
        spec = REPO / "specs" / "fourbar_rrr.yaml"
        return ["sweep", str(spec), "alpha", "--points", case[1], "-o", str(root / "o")]
    target = _odd_path(root, case[2])
    out = ["-o", str(root / "o")] if case[1] in ("compile", "verify") else []
    return [case[1], str(target), *out]


@settings(max_examples=EXAMPLES, deadline=None, derandomize=SCALE == 1,
          suppress_health_check=list(HealthCheck))  # fmt: skip
@given(st.one_of(record_edit(), study_case(), odd_command()))
def test_untrusted_inputs_never_fail_with_a_traceback(case: tuple[str, ...]) -> None:
    from typer.testing import CliRunner

    from compiler.cli import app

    cwd = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        args = _args(case, root)
        os.chdir(root)  # `balance new` writes into the working directory
        try:
            r = CliRunner().invoke(app, args)
        finally:
            os.chdir(cwd)
        if r.exception is not None and not isinstance(r.exception, SystemExit):
            raise r.exception  # a bug: main() would report it as exit 3
        _RUNS["runs"] += 1
        _RUNS[f"exit {r.exit_code}"] = _RUNS.get(f"exit {r.exit_code}", 0) + 1
        assert r.exit_code in (0, 1, 2), (case[:3], r.exit_code, r.stderr[-2000:])
        assert "Traceback" not in r.stdout + r.stderr
        lines = r.stderr.splitlines()
        if r.exit_code == 2:
            assert lines, case[:3]
        for line in lines:
            assert line.startswith(("error: ", "warning: ", "FAIL")), (case[:3], r.stderr)
            assert not line.startswith("error: forged"), r.stderr
        assert not Path("/tmp/balance_fuzz_abs").exists()


@pytest.fixture(scope="module", autouse=True)
def _report_runs(pytestconfig: pytest.Config) -> Iterator[None]:
    yield
    capture = pytestconfig.pluginmanager.getplugin("capturemanager")
    if _RUNS["runs"] and capture is not None:
        codes = ", ".join(f"{k}: {v}" for k, v in sorted(_RUNS.items()) if k != "runs")
        with capture.global_and_fixture_disabled():
            print(
                f"\nuntrusted-input fuzzing: {_RUNS['runs']} runs ({codes}); "
                "no exit 3, no traceback"
            )
