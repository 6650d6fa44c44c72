"""A bare nonzero number in a dimensional field is read in SI with a located warning that
names the unit used and another one (it used to be read as SI in silence: `C: [300, 0]`
was 300 m and the spec then failed with "cannot assemble"); zero stays bare without a
word; the compiler's own SI records read without warnings; every shipped spec names the
JSON Schema on its first line."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from compiler.errors import CompilerError, collecting_warnings
from compiler.spec.loader import load_spec
from compiler.spec.units import BareNumber, parse_quantity, si_record

REPO = Path(__file__).resolve().parents[1]
FOURBAR = REPO / "specs" / "fourbar_force.yaml"
LINE = "        C: [300 mm, 0]"


@pytest.mark.parametrize(
    ("value", "dimension", "hint"),
    [
        (300, "length", "read as 300 m (SI): write '300 m', or e.g. '300 mm'"),
        (-0.2, "length", "read as -0.2 m (SI): write '-0.2 m', or e.g. '-0.2 mm'"),
        (2, "mass", "read as 2 kg (SI): write '2 kg', or e.g. '2 g'"),
        (164, "angle", "read as 164 rad (SI): write '164 rad', or e.g. '164 deg'"),
        (10, "angular_speed", "read as 10 rad/s (SI): write '10 rad/s', or e.g. '10 rev/s'"),
    ],
)
def test_a_bare_number_is_flagged_with_its_unit(value: float, dimension: str, hint: str) -> None:
    with pytest.raises(BareNumber, match="has no unit") as info:
        parse_quantity(value, dimension)  # type: ignore[arg-type]
    assert hint in str(info.value)
    with si_record():  # the compiler's own records (design.json) are SI by construction
        assert parse_quantity(value, dimension) == float(value)  # type: ignore[arg-type]


def test_zero_may_stay_bare_and_units_still_work() -> None:
    assert parse_quantity(0, "length") == 0.0
    assert parse_quantity(0.0, "angle") == 0.0
    assert parse_quantity("300 mm", "length") == 0.3


def _bare(tmp_path: Path, replacement: str) -> tuple[Path, int]:
    text = FOURBAR.read_text(encoding="utf-8")
    assert text.count(LINE) == 1
    spec = tmp_path / "bare.yaml"
    spec.write_text(text.replace(LINE, replacement), encoding="utf-8")
    return spec, text.splitlines().index(LINE) + 1


def test_the_warning_is_located_and_the_value_read_in_si(tmp_path: Path) -> None:
    spec, line = _bare(tmp_path, "        C: [0.3, 0]")
    with collecting_warnings() as warned:
        loaded = load_spec(str(spec))
    (diag,) = [str(d) for d in warned]
    assert re.fullmatch(
        rf"{re.escape(str(spec))}:{line}:13: mechanism\.bodies\.ground\.points\.C\.0: "
        r"0\.3 has no unit, read as 0\.3 m \(SI\): write '0\.3 m', or e\.g\. '0\.3 mm' if "
        r"that was meant",
        diag,
    ), diag
    reference = load_spec(str(FOURBAR))
    assert loaded.mechanism.bodies == reference.mechanism.bodies  # 0.3 read as 300 mm


def test_a_bare_number_that_breaks_the_design_is_explained(tmp_path: Path) -> None:
    """The issue's case: 300 read as 300 m cannot assemble; the warning says why."""
    spec, line = _bare(tmp_path, "        C: [300, 0]")
    with collecting_warnings() as warned, pytest.raises(CompilerError) as info:
        from compiler.pipeline import compile_spec

        compile_spec(load_spec(str(spec)))
    assert [f"{d.line}:{d.column}" for d in warned] == [f"{line}:13"]
    assert "300 m (SI)" in warned[0].message
    assert "cannot assemble" in str(info.value)


def test_every_shipped_spec_names_the_schema_on_its_first_line() -> None:
    specs = sorted((REPO / "specs").glob("*.yaml"))
    assert specs
    for spec in specs:
        first = spec.read_text(encoding="utf-8").splitlines()[0]
        assert first == "# yaml-language-server: $schema=schema.json", spec
        assert (spec.parent / "schema.json").is_file()
