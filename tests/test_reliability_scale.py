"""Scale invariance (issue 7, item 5): the same design at any mass or length scale inside the
accepted ranges balances the same way. Every feasibility test of the synthesis is relative
(compiler.passes.counterweights.moment_scale); before, the counterweight pass compared its
round-off with 1e-9 kg m, so that every shipped spec with its masses times 1e8 was reported
as "cannot cancel the shaking force", and the Assur pass dropped every counterweight of a
design lighter than about 1e-12 kg m.

A scaled design must compile, and its counterweights must be the unscaled design's with
masses times the mass factor and positions times the length factor; the inertias of the
added links times mass x length^2.
"""

from __future__ import annotations

import math
import os
import re
from functools import cache
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from compiler.emit import artifacts
from compiler.errors import SpecError
from compiler.ir.mechanism import Mechanism
from compiler.pipeline import CompileResult, compile_spec
from compiler.spec.loader import load_text

REPO = Path(__file__).resolve().parents[1]
# the linkages (serial arms: tests/test_arms_end_to_end.py scales their IR)
SPECS = {
    p.stem: p.read_text(encoding="utf-8")
    for p in sorted((REPO / "specs").glob("*.yaml"))
    if "kind: planar-linkage" in p.read_text(encoding="utf-8")
}
SCALE = int(os.environ.get("BALANCE_FUZZ_SCALE", "1"))
QUANTITY = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?(?:e-?\d+)?) (kg m\^2|kg|mm|m)\b")
# Accepted magnitudes are 1e-30 to 1e9 (SI); the heaviest shipped mass is 2.5 kg and the
# longest length 0.8 m, the shortest link 0.1 m (joints closer than 1e-9 m coincide).
MASS_EXP = (-25, 8)
LENGTH_EXP = (-6, 8)


def scaled(text: str, mass: float, length: float) -> str:
    def one(m: re.Match[str]) -> str:
        factor = {"kg m^2": mass * length**2, "kg": mass}.get(m.group(2), length)
        return f"{float(m.group(1)) * factor!r} {m.group(2)}"

    return QUANTITY.sub(one, text)


@cache
def reference(name: str) -> CompileResult:
    return compile_spec(load_text(SPECS[name], f"{name}.yaml"))


def _counterweights(m: Mechanism) -> dict[str, tuple[float, complex, float]]:
    return {
        cw.name: (cw.mass, complex(*cw.position), cw.inertia)
        for b in m.bodies
        for cw in b.counterweights
    }


def check_scaled(name: str, mass: float, length: float) -> None:
    ref = reference(name)
    try:
        loaded = load_text(scaled(SPECS[name], mass, length), f"{name}_scaled.yaml")
    except SpecError as e:  # a quantity outside the accepted magnitudes: not this test's
        assume(not all("out of range" in d.message for d in e.diagnostics))
        raise
    result = compile_spec(loaded)
    artifacts(result)  # every emitter takes it
    want, got = _counterweights(ref.balanced), _counterweights(result.balanced)
    assert sorted(got) == sorted(want), (sorted(got), sorted(want))
    for cw, (m0, p0, i0) in want.items():
        m1, p1, i1 = got[cw]
        assert math.isclose(m1, m0 * mass, rel_tol=1e-6), (cw, m1, m0 * mass)
        assert abs(p1 - p0 * length) <= 1e-6 * abs(p0) * length, (cw, p1, p0 * length)
        assert math.isclose(i1, i0 * mass * length**2, rel_tol=1e-6, abs_tol=1e-300), cw
    for b0 in ref.balanced.bodies:
        b1 = result.balanced.body(b0.name)
        assert math.isclose(b1.inertia, b0.inertia * mass * length**2, rel_tol=1e-6), b0.name


@pytest.mark.parametrize("name", sorted(SPECS))
@pytest.mark.parametrize(("mass", "length"), [(1e8, 1.0), (1e-20, 1.0), (1.0, 1e-5), (1e3, 1e4)])
def test_the_shipped_specs_balance_at_any_scale(name: str, mass: float, length: float) -> None:
    check_scaled(name, mass, length)


@settings(max_examples=15 * SCALE, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.sampled_from(sorted(SPECS)),
    st.integers(*MASS_EXP),
    st.integers(*LENGTH_EXP),
    st.floats(1.0, 10.0),
)
def test_scaled_designs_balance(name: str, mass_exp: int, length_exp: int, mantissa: float) -> None:
    check_scaled(name, mantissa * 10.0**mass_exp, 10.0**length_exp)
