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

import os
import re
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.emit import artifacts
from compiler.errors import CompilerError
from compiler.pipeline import compile_spec
from compiler.spec.loader import load_text
from tests.test_loader import mutated_specs

REPO = Path(__file__).resolve().parents[1]
SPECS = {p.stem: p.read_text(encoding="utf-8") for p in sorted((REPO / "specs").glob("*.yaml"))}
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
    @given(perturbed(tuple(SPECS), wild=False))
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
