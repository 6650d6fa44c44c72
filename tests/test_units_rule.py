"""A bare nonzero number in a dimensional field is a located error with a hint naming a
unit (it used to be read as SI in silence: `C: [300, 0]` was 300 m); zero may stay bare;
every shipped spec names the JSON Schema on its first line."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from compiler.errors import CompilerError
from compiler.spec.loader import load_spec
from compiler.spec.units import QuantityError, parse_quantity

REPO = Path(__file__).resolve().parents[1]
FOURBAR = REPO / "specs" / "fourbar_force.yaml"


@pytest.mark.parametrize(
    ("value", "dimension", "hint"),
    [
        (300, "length", "'300 m' or '300 mm'"),
        (-0.2, "length", "'-0.2 m' or '-0.2 mm'"),
        (2, "mass", "'2 kg' or '2 g'"),
        (164, "angle", "'164 rad' or '164 deg'"),
        (10, "angular_speed", "'10 rad/s' or '10 rev/s'"),
    ],
)
def test_a_bare_number_needs_a_unit(value: float, dimension: str, hint: str) -> None:
    with pytest.raises(QuantityError, match="has no unit") as info:
        parse_quantity(value, dimension)  # type: ignore[arg-type]
    assert hint in str(info.value)


def test_zero_may_stay_bare_and_units_still_work() -> None:
    assert parse_quantity(0, "length") == 0.0
    assert parse_quantity(0.0, "angle") == 0.0
    assert parse_quantity("300 mm", "length") == 0.3


def test_the_error_is_located(tmp_path: Path) -> None:
    text = FOURBAR.read_text(encoding="utf-8")
    assert text.count("C: [300 mm, 0]") == 1
    spec = tmp_path / "bare.yaml"
    spec.write_text(text.replace("C: [300 mm, 0]", "C: [300, 0]"), encoding="utf-8")
    with pytest.raises(CompilerError) as info:
        load_spec(str(spec))
    (diag,) = [str(d) for d in info.value.diagnostics]
    line = text.splitlines().index("        C: [300 mm, 0]") + 1
    assert re.match(
        rf"{re.escape(str(spec))}:{line}:13: mechanism\.bodies\.ground\.points\.C\.0: "
        r"300 has no unit: write a length with one, e\.g\. '300 m' or '300 mm'",
        diag,
    ), diag


def test_every_shipped_spec_names_the_schema_on_its_first_line() -> None:
    specs = sorted((REPO / "specs").glob("*.yaml"))
    assert specs
    for spec in specs:
        first = spec.read_text(encoding="utf-8").splitlines()[0]
        assert first == "# yaml-language-server: $schema=schema.json", spec
        assert (spec.parent / "schema.json").is_file()
