"""Property tests over the whole compiler: perturb the numbers of the shipped specs.

- Every perturbed spec either compiles (passes and every emitter) or is rejected with the
  compiler's own located error: never anything else. (Fuzzing this way found four crashes:
  zero-length links, overflowing counterweight masses and PD gains, an unreadable TikZ
  unit; see test_cli.test_degenerate_designs_are_located_errors.)
- The same for structural mutations (keys deleted, renamed, inserted, values replaced by
  other types, lines duplicated or cut) of all the shipped specs, through every pass.
- Every perturbed spec the compiler accepts verifies: the synthesis balances whatever
  feasible design it is given, as Drake's exact momentum check judges.
"""

from __future__ import annotations

import contextvars
import json
import os
import re
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.emit import artifacts
from compiler.errors import CompilerError
from compiler.pipeline import compile_spec
from compiler.spec.loader import load_text
from tests.test_loader import mutated_specs

REPO = Path(__file__).resolve().parents[1]
SPECS = {p.stem: p.read_text(encoding="utf-8") for p in sorted((REPO / "specs").glob("*.yaml"))}
# the redesigns verified here go through the linkage check; the serial arms' perturbed
# specs are compiled by the tests above and verified in tests/test_arms_end_to_end.py
LINKAGES = tuple(n for n, t in SPECS.items() if "kind: planar-linkage" in t)
NUMBER = re.compile(r"(?<![\w.])(-?\d+(?:\.\d+)?(?:e-?\d+)?)(?![\w.])")
SKIP = ("spec_version", "samples", "cycles")  # not design data
# `make fuzz` raises these (BALANCE_FUZZ_SCALE=20: 2400 compiles, 240 verifications) and
# draws new examples each run; at scale 1 (CI) the examples are fixed (derandomize), so the
# share of accepted examples each property asserts is a fixed number, not a coin toss
SCALE = int(os.environ.get("BALANCE_FUZZ_SCALE", "1"))


def _numbers(text: str) -> list[tuple[int, int, int]]:
    """(line, start, end) of every number of the design data."""
    out = []
    for i, line in enumerate(text.splitlines(keepends=True)):
        if line.lstrip().startswith("#") or any(k in line for k in SKIP):
            continue
        code = line.split("#", 1)[0]
        out += [(i, m.start(1), m.end(1)) for m in NUMBER.finditer(code)]
    return out


@st.composite
def perturbed(draw: st.DrawFn, names: tuple[str, ...], wild: bool) -> str:
    lines = SPECS[draw(st.sampled_from(names))].splitlines(keepends=True)
    for _ in range(draw(st.integers(min_value=1, max_value=3))):
        i, a, b = draw(st.sampled_from(_numbers("".join(lines))))
        value = float(lines[i][a:b])
        if wild:
            new = draw(
                st.one_of(
                    st.floats(0.3, 2.0).map(lambda f, v=value: v * f),
                    st.just(-value),
                    st.just(0.0),
                    st.floats(-200.0, 200.0).map(lambda d, v=value: v + d),
                    st.sampled_from([1e-320, 1e-300, 1e-12, 1e12, 1e300, 90.0, 180.0, 360.0]),
                )
            )
        else:  # a plausible redesign: one number moved by up to -40 % / +60 %
            new = value * draw(st.floats(0.6, 1.6)) if value else draw(st.floats(-50.0, 50.0))
        lines[i] = f"{lines[i][:a]}{new!r}{lines[i][b:]}"
    return "".join(lines)


def _counted(prop, tried: int, least: float, what: str) -> None:  # type: ignore[no-untyped-def]
    """Run the property `prop` (which returns True for an example the compiler accepted)
    and require that a share `least` of its examples were accepted: a property that holds
    because every example is rejected tests nothing."""
    outcomes: list[bool] = []
    prop(outcomes)
    assert len(outcomes) >= tried // 2, f"{what}: only {len(outcomes)} examples ran"
    accepted = sum(outcomes)
    print(f"{what}: {accepted} of {len(outcomes)} accepted")
    assert accepted >= max(1, least * len(outcomes)), (
        f"{what}: {accepted} of {len(outcomes)} examples accepted (want >= {least:.0%})"
    )


def test_perturbed_specs_compile_or_raise_a_compiler_error() -> None:
    @settings(
        max_examples=120 * SCALE,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow],
        derandomize=SCALE == 1,
    )
    @given(perturbed(tuple(SPECS), wild=True))
    def prop(outcomes: list[bool], text: str) -> None:
        try:
            result = compile_spec(load_text(text, "perturbed.yaml"))
            files = artifacts(result)
        except CompilerError as e:
            assert e.diagnostics
            for d in e.diagnostics:
                assert d.line >= 1 and d.column >= 1 and d.file == "perturbed.yaml"
            outcomes.append(False)
            return
        for name, body in files.items():
            assert not re.search(r"\b(nan|inf|NaN|Infinity)\b", body), name
        outcomes.append(True)

    _counted(prop, 120 * SCALE, 0.15, "wild perturbations")


def test_mutated_specs_compile_or_raise_a_compiler_error() -> None:
    @settings(
        max_examples=150 * SCALE,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow],
        derandomize=SCALE == 1,
    )
    @given(mutated_specs(tuple(SPECS.values())))
    def prop(outcomes: list[bool], text: str) -> None:
        try:
            artifacts(compile_spec(load_text(text, "mutated.yaml")))
        except CompilerError as e:
            assert e.diagnostics
            for d in e.diagnostics:
                assert d.line >= 1 and d.column >= 1 and d.file == "mutated.yaml"
            outcomes.append(False)
            return
        outcomes.append(True)

    _counted(prop, 150 * SCALE, 0.0, "structural mutations")  # most mutations break a spec


def test_every_accepted_redesign_verifies_in_drake() -> None:
    from compiler.verify.report import verify

    @settings(
        max_examples=12 * SCALE,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow],
        derandomize=SCALE == 1,
    )
    @given(perturbed(LINKAGES, wild=False))
    def prop(outcomes: list[bool], text: str) -> None:
        try:
            result = compile_spec(load_text(text, "redesign.yaml"))
        except CompilerError:
            outcomes.append(False)
            return  # infeasible redesigns are rejected; what is accepted must balance
        with tempfile.TemporaryDirectory() as out:
            report = verify(result, Path(out), dynamic=False)
        assert report.passed, report.table()
        outcomes.append(True)

    _counted(prop, 12 * SCALE, 0.15, "plausible redesigns")


# ---- the command line (issue 7, item 9) -----------------------------------------------------
# `check` and `compile -o PATH` in this process (typer's CliRunner), on the cheap force-only
# specs with names replaced (reserved, generated, over-long, clashing), every mass and
# length scaled, and output paths of every kind (new, empty, the tool's own, holding a user
# file, a regular file, under a regular file, a symlink, a name with a newline). Never a
# traceback or an exception (exit 3); exit 0 or 2, every error line `error: ...`; the user's
# files untouched. `make fuzz` runs 8,000 of these (CI 100), and 2,000 of
# tests/test_robustness_inputs.py: 10,000 command lines.
CLI_EXAMPLES = 100 if SCALE == 1 else 400 * SCALE
CHEAP = ("fourbar_force", "slider_crank_force")
ODD_NAMES = (
    "world",
    "__model__",
    "__x__",
    "__",
    "ground",
    "ground_weld",
    "crank__cw",
    "crank__cw_weld",
    "A",
    "B",
    "O",
    "coupler",
    "rod",
    "x" * 64,
    "x" * 65,
    "no",
    "P2",
)
PATH_KINDS = ("none", "new", "empty", "owned", "user_file", "file", "under_file", "symlink", "odd")
_RUNS = {"runs": 0, "exit 0": 0, "exit 2": 0}


def _scaled(text: str, mass: float, length: float) -> str:
    from tests.test_reliability_scale import scaled

    return scaled(text, mass, length)


@st.composite
def cli_cases(draw: st.DrawFn) -> tuple[str, str]:
    text = SPECS[draw(st.sampled_from(CHEAP))]
    for _ in range(draw(st.integers(0, 2))):
        old = draw(st.sampled_from(["crank", "coupler", "rocker", "rod", "slider", "A", "B", "O"]))
        new = draw(
            st.one_of(
                st.sampled_from(ODD_NAMES), st.from_regex(r"[A-Za-z_]\w{0,8}", fullmatch=True)
            )
        )
        text = re.sub(rf"\b{old}\b", new, text)
    if draw(st.booleans()):
        mass = 10.0 ** draw(st.integers(-30, 10))
        length = 10.0 ** draw(st.integers(-10, 10))
        text = _scaled(text, mass, length)
    return text, draw(st.sampled_from(PATH_KINDS))


def _plant_path(root: Path, kind: str) -> tuple[Path, dict[str, bytes]]:
    """An output path of `kind` under `root`, and the user's files there to keep."""
    user: dict[str, bytes] = {}
    out = root / "out"
    if kind == "empty":
        out.mkdir()
    elif kind == "owned":
        out.mkdir()
        (out / "plant.py").write_text("old\n", encoding="utf-8")
        doc = {"tool": "balance-compiler", "entries": {"plant.py": None}}
        (out / ".balance-manifest.json").write_text(json.dumps(doc), encoding="utf-8")
    elif kind == "user_file":
        out.mkdir()
        (out / "notes.txt").write_bytes(b"mine")
        user["out/notes.txt"] = b"mine"
    elif kind == "file":
        out.write_bytes(b"mine")
        user["out"] = b"mine"
    elif kind == "under_file":
        (root / "f").write_bytes(b"mine")
        user["f"] = b"mine"
        out = root / "f" / "out"
    elif kind == "symlink":
        (root / "target").mkdir()
        (root / "target" / "t.txt").write_bytes(b"mine")
        user["target/t.txt"] = b"mine"
        out.symlink_to(root / "target")
    elif kind == "odd":
        out = root / "o\nerror: forged \u2028 é"
    return out, user


@settings(max_examples=CLI_EXAMPLES, deadline=None, suppress_health_check=list(HealthCheck))
@given(cli_cases())
def test_the_command_line_never_fails_with_a_traceback(case: tuple[str, str]) -> None:
    from typer.testing import CliRunner

    from compiler.cli import app

    text, kind = case
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        spec = root / "spec.yaml"
        spec.write_text(text, encoding="utf-8")
        out, user = _plant_path(root, kind)
        args = ["check", str(spec)] if kind == "none" else ["compile", str(spec), "-o", str(out)]
        r = contextvars.copy_context().run(CliRunner().invoke, app, args)  # sink ends with it
        if r.exception is not None and not isinstance(r.exception, SystemExit):
            raise r.exception  # a bug: main() would report it as exit 3
        _RUNS["runs"] += 1
        _RUNS[f"exit {r.exit_code}"] = _RUNS.get(f"exit {r.exit_code}", 0) + 1
        assert r.exit_code in (0, 2), (r.exit_code, r.stderr)
        assert "Traceback" not in r.stdout + r.stderr
        if r.exit_code == 2:
            lines = r.stderr.splitlines()
            assert lines and all(line.startswith("error: ") for line in lines), r.stderr
        for rel, data in user.items():
            assert (root / rel).read_bytes() == data, rel
        if r.exit_code == 0 and kind != "none":
            assert (out / ".balance-manifest.json").is_file()


@pytest.fixture(scope="module", autouse=True)
def _report_runs(pytestconfig: pytest.Config) -> Iterator[None]:
    """`make fuzz` states how many command-line runs it made (pytest's terminal)."""
    yield
    capture = pytestconfig.pluginmanager.getplugin("capturemanager")
    if _RUNS["runs"] and capture is not None:
        codes = ", ".join(f"{k}: {v}" for k, v in sorted(_RUNS.items()) if k != "runs")
        with capture.global_and_fixture_disabled():
            print(
                f"\ncommand-line fuzzing: {_RUNS['runs']} runs ({codes}); no exit 3, no traceback"
            )
