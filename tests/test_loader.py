"""Spec loader: the example specs, located diagnostics in our wording, reference checks,
lowering to the IR, units, the JSON schema, and robustness against mutated specs."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.errors import Diagnostic, SpecError
from compiler.spec.loader import load_spec, load_text
from compiler.spec.schema import SCHEMA_PATH, json_schema, render
from compiler.spec.units import QuantityError, parse_quantity
from tests.clirun import under_seeds

ROOT = Path(__file__).resolve().parents[1]
FOURBAR = ROOT / "specs" / "fourbar_force.yaml"
SLIDER = ROOT / "specs" / "slider_crank_force.yaml"
SCHEMA_LINE = "# yaml-language-server: $schema=schema.json\n"


def _body(path: Path) -> str:
    """A shipped spec without its first line (the editor's schema comment), so that the
    line numbers the location tests expect stay those of the spec's content."""
    text = path.read_text(encoding="utf-8")
    assert text.startswith(SCHEMA_LINE), path
    return text[len(SCHEMA_LINE) :]


FOURBAR_TEXT = _body(FOURBAR)
SLIDER_TEXT = _body(SLIDER)
F = "specs/x.yaml"


def edit(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1, f"{old!r} must occur once"
    return text.replace(old, new)


def errors(text: str) -> list[str]:
    with pytest.raises(SpecError) as info:
        load_text(text, F)
    assert info.value.diagnostics, "a SpecError carries at least one diagnostic"
    return [str(d) for d in info.value.diagnostics]


def error(text: str) -> str:
    found = errors(text)
    assert len(found) == 1, found
    return found[0]


# ---- the examples ----------------------------------------------------------------------------
def test_fourbar_loads_into_the_ir() -> None:
    spec = load_spec(str(FOURBAR))
    m = spec.mechanism
    assert spec.name == m.name == "fourbar_force"
    assert [b.name for b in m.bodies] == ["ground", "crank", "coupler", "rocker"]
    ground, crank = m.body("ground"), m.body("crank")
    assert (ground.mass, ground.com, ground.inertia) == (0.0, (0.0, 0.0), 0.0)
    assert ground.points == (("O", (0.0, 0.0)), ("C", (0.3, 0.0)))
    assert crank.mass == 1.0 and crank.com == (0.1, 0.0)
    assert crank.inertia == pytest.approx(1.0 * 0.056**2)
    assert crank.points == (("O", (0.0, 0.0)), ("A", (0.2, 0.0)))
    assert [j.name for j in m.joints] == ["O", "A", "B", "C"]
    o = m.joint("O")
    assert (o.kind, o.body_a, o.point_a, o.body_b, o.point_b) == (
        "revolute",
        "ground",
        "O",
        "crank",
        "O",
    )
    assert m.input.joint == "O" and m.input.body == "crank"
    assert m.input.angle0 == 0.0 and m.input.speed == pytest.approx(20 * math.pi)
    assert m.dyads == ()
    (hint,) = m.assembly
    assert (hint.joint, hint.side, hint.line) == ("B", 1, ("A", "C"))
    assert m.source_file == str(FOURBAR)
    m.verify()
    assert spec.balance.strategy == "counterweights"
    assert [(c.body, c.radius, c.mass) for c in spec.balance.counterweights] == [
        ("crank", 0.1, None),
        ("rocker", 0.25, None),
    ]
    assert spec.verify.cycles == 1 and spec.verify.samples == 360
    assert spec.verify.tolerances.force_ratio == 1e-9  # the default


def test_slider_crank_loads_into_the_ir() -> None:
    spec = load_spec(str(SLIDER))
    m = spec.mechanism
    slider = m.body("slider")
    assert slider.inertia == pytest.approx(0.0004)  # given directly
    assert m.body("rod").inertia == pytest.approx(0.6 * 0.1**2)
    assert m.body("rod").point("B") == (0.35, 0.0)  # 350 mm is exactly 0.35
    guide = m.joint("guide")
    assert (guide.kind, guide.body_a, guide.point_a, guide.body_b, guide.point_b) == (
        "prismatic",
        "ground",
        "G",
        "slider",
        "B",
    )
    assert guide.axis_angle == 0.0
    assert m.input.angle0 == pytest.approx(math.pi / 6)
    assert m.input.speed == pytest.approx(40 * math.pi)
    (hint,) = m.assembly
    assert (hint.joint, hint.side, hint.line) == ("B", 1, None)
    m.verify()


def test_source_map_locates_keys_and_list_items() -> None:
    smap = load_spec(str(FOURBAR)).source_map  # the file: one line for the schema comment
    assert smap["mechanism.bodies.crank"] == (16, 5)
    assert smap["mechanism.bodies.crank.mass"] == (17, 7)
    assert smap["mechanism.bodies.crank.com.0"] == (18, 13)
    assert smap["mechanism.bodies.crank.com.1"] == (18, 21)
    assert smap["mechanism.joints.A.connects.1"] == (39, 45)


def test_inputs_are_plain_si_data_in_file_order() -> None:
    spec = load_spec(str(SLIDER))
    inputs = spec.inputs
    json.dumps(inputs)  # plain data
    bodies = inputs["mechanism"]["bodies"]
    assert list(bodies) == ["ground", "crank", "rod", "slider"]
    assert bodies["crank"] == {
        "mass": 0.8,
        "com": [0.04, 0.0],
        "radius_of_gyration": 0.035,
        "points": {"O": [0.0, 0.0], "A": [0.1, 0.0]},
    }
    assert bodies["slider"]["inertia"] == 0.0004
    assert inputs["mechanism"]["joints"]["guide"]["axis"] == 0.0
    assert inputs["mechanism"]["input"]["speed"] == pytest.approx(40 * math.pi)
    assert inputs["balance"]["counterweights"]["crank"] == {
        "radius": 0.08,
        "radius_of_gyration": 0.0,
    }
    assert inputs["verify"]["tolerances"]["dynamic_time_step"] == 1e-4


def test_optional_sections_and_core_schema_numbers() -> None:
    text = edit(FOURBAR_TEXT, "verify:\n  cycles: 1\n  samples: 360\n", "")
    text = edit(text, "description: In-line four-bar", "# description: In-line")
    spec = load_text(text, F)
    assert spec.description == ""
    assert (spec.verify.cycles, spec.verify.samples) == (1, 360)
    text = edit(
        FOURBAR_TEXT,
        "  samples: 360\n",
        "  samples: 360\n  tolerances: {force_ratio: 1e-6, dynamic_time_step: 2 ms}\n",
    )
    tol = load_text(text, F).verify.tolerances
    assert tol.force_ratio == 1e-6  # `1e-6` is a number (YAML 1.2), not a string
    assert tol.dynamic_time_step == pytest.approx(0.002)
    assert tol.dynamic_force_ratio == 2e-2  # default kept


def test_counterweight_by_mass_and_body_with_inertia() -> None:
    text = edit(
        FOURBAR_TEXT, "crank: {radius: 100 mm}", "crank: {mass: 2 kg, radius_of_gyration: 1 cm}"
    )
    (cw, _) = load_text(text, F).balance.counterweights
    assert (cw.radius, cw.mass, cw.radius_of_gyration) == (None, 2.0, 0.01)


# ---- located field errors ------------------------------------------------------------------
def test_diagnostic_format() -> None:
    d = Diagnostic("specs/x.yaml", 12, 5, "mechanism.bodies.crank.mass", "must be > 0, got -1")
    assert str(d) == "specs/x.yaml:12:5: mechanism.bodies.crank.mass: must be > 0, got -1"


def test_negative_mass() -> None:
    assert error(
        edit(
            FOURBAR_TEXT, "      mass: 1 kg\n      com: [100", "      mass: -1 kg\n      com: [100"
        )
    ) == ("specs/x.yaml:16:7: mechanism.bodies.crank.mass: must be > 0, got '-1 kg'")


def test_unknown_key() -> None:
    assert error(edit(FOURBAR_TEXT, "  samples: 360", "  samples: 360\n  foo: 2")) == (
        "specs/x.yaml:55:3: verify.foo: unknown key 'foo' "
        "(expected one of: cycles, samples, tolerances, random_states, seed, step)"
    )
    assert error(edit(FOURBAR_TEXT, "spec_version: 1", "spec_version: 1\nversion: 2")) == (
        "specs/x.yaml:6:1: version: unknown key 'version' (expected one of: spec_version, "
        "name, description, mechanism, balance, verify)"
    )


def test_unknown_key_on_a_revolute_joint_hints_at_prismatic() -> None:
    text = edit(FOURBAR_TEXT, "[crank.A, coupler.A]}", "[crank.A, coupler.A], axis: 0}")
    assert error(text) == (
        "specs/x.yaml:38:57: mechanism.joints.A.axis: unknown key 'axis' "
        "(expected one of: type, connects, range); only prismatic joints have an axis"
    )


def test_duplicate_key() -> None:
    assert error(edit(FOURBAR_TEXT, "  cycles: 1\n", "  cycles: 1\n  cycles: 2\n")) == (
        "specs/x.yaml:54:3: verify.cycles: duplicate key 'cycles' (first given on line 53)"
    )
    text = edit(
        FOURBAR_TEXT, "        A: [200 mm, 0]\n", "        A: [200 mm, 0]\n        O: [1, 1]\n"
    )
    assert error(text) == (
        "specs/x.yaml:22:9: mechanism.bodies.crank.points.O: duplicate key 'O' "
        "(first given on line 20)"
    )


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ("samples: 360", "samples: abc", "54:3: verify.samples: expected an integer, got 'abc'"),
        ("samples: 360", "samples: 360.0", "54:3: verify.samples: expected an integer, got 360.0"),
        ("samples: 360", "samples: true", "54:3: verify.samples: expected an integer, got true"),
        ("samples: 360", "samples: 8", "54:3: verify.samples: must be >= 16, got 8"),
        ("cycles: 1", "cycles: 0", "53:3: verify.cycles: must be >= 1, got 0"),
        (
            "spec_version: 1",
            "spec_version: 2",
            "5:1: spec_version: unsupported spec_version 2 (this compiler reads spec_version: 1)",
        ),
        (
            "spec_version: 1",
            "spec_version: true",
            "5:1: spec_version: expected an integer, got true",
        ),
        ("name: fourbar_force", "name: 12", "6:1: name: expected a string, got 12"),
        (
            "kind: planar-linkage",
            "kind: parallel-arm",
            "9:3: mechanism.kind: must be one of: planar-linkage, serial-arm, got 'parallel-arm'",
        ),
        (
            "strategy: counterweights",
            "strategy: assur-rrx",
            "48:3: balance.strategy: must be one of: counterweights, assur-rrr, assur-rrp, "
            "given, counter-rotations, decoupled-dynamics, momentum, got 'assur-rrx'",
        ),
        (
            "{type: revolute, connects: [crank.A",
            "{type: slide, connects: [crank.A",
            "38:9: mechanism.joints.A.type: must be one of: revolute, prismatic, got 'slide'",
        ),
        (
            "{type: revolute, connects: [crank.A",
            "{connects: [crank.A",
            "38:5: mechanism.joints.A.type: required field missing",
        ),
        (
            "O: {type: revolute, connects: [ground.O, crank.O]}",
            "O: 3",
            "37:5: mechanism.joints.O: expected a mapping, got 3",
        ),
        (
            "[crank.A, coupler.A]",
            "crank.A",
            "38:25: mechanism.joints.A.connects: expected a list, got 'crank.A'",
        ),
        (
            "[crank.A, coupler.A]",
            "[crank.A]",
            "38:25: mechanism.joints.A.connects: must have at least 2 items, got 1",
        ),
        (
            "[crank.A, coupler.A]",
            "[crank.A, coupler]",
            "38:45: mechanism.joints.A.connects.1: must be 'body.point' (two ASCII identifiers "
            "joined by a dot), got 'coupler'",
        ),
        (
            "A: [200 mm, 0]",
            "A: [200 mm, 0, 0]",
            "21:9: mechanism.bodies.crank.points.A: must have at most 2 items, got 3",
        ),
        (
            "B: {left_of: [A, C]}",
            "B: {along_guide: sideways}",
            "42:9: mechanism.assembly.B.along_guide: must be one of: ahead, behind, got 'sideways'",
        ),
        (
            "B: {left_of: [A, C]}",
            "B: {left_of: null}",
            "42:9: mechanism.assembly.B.left_of: expected a list, got null",
        ),
        (
            "speed: 10 rev/s",
            "speed: 0 rpm",
            "46:5: mechanism.input.speed: must be nonzero, got '0 rpm'",
        ),
        (
            "speed: 10 rev/s",
            "speed: 10 Hz",
            "46:5: mechanism.input.speed: unknown unit 'Hz' in '10 Hz' (angular speed units: "
            "rad/s, deg/s, rev/s, rps, rev/min, rpm)",
        ),
        (
            "angle: 0 deg",
            "angle: '0'",
            "45:5: mechanism.input.angle: expected an angle (e.g. 30 deg), got '0' "
            "(a number in a string needs a unit)",
        ),
    ],
)
def test_field_errors(old: str, new: str, expected: str) -> None:
    assert error(edit(FOURBAR_TEXT, old, new)) == f"{F}:{expected}"


def test_missing_fields() -> None:
    assert error(edit(FOURBAR_TEXT, "      com: [100 mm, 0]\n", "")) == (
        "specs/x.yaml:15:5: mechanism.bodies.crank.com: required field missing"
    )
    assert error(edit(FOURBAR_TEXT, "    speed: 10 rev/s\n", "")) == (
        "specs/x.yaml:43:3: mechanism.input.speed: required field missing"
    )
    text = edit(SLIDER_TEXT, ", axis: 0 deg}", "}")
    assert error(text) == f"{F}:37:5: mechanism.joints.guide.axis: required field missing"
    text = edit(FOURBAR_TEXT, "    ground:\n      points:\n", "    base:\n      points:\n")
    found = errors(text)
    assert f"{F}:10:3: mechanism.bodies.ground: required field missing" in found


@pytest.mark.parametrize(
    ("value", "shown"),
    [(".nan", ".nan"), (".NaN", ".nan"), (".inf", ".inf"), ("-.inf", "-.inf"), ("1e999", ".inf")],
)
def test_nan_and_inf_are_rejected(value: str, shown: str) -> None:
    text = edit(
        FOURBAR_TEXT, "      mass: 1 kg\n      com: [100", f"      mass: {value}\n      com: [100"
    )
    assert error(text) == (
        f"specs/x.yaml:16:7: mechanism.bodies.crank.mass: must be a finite number, got {shown}"
    )
    text = edit(
        FOURBAR_TEXT,
        "  samples: 360\n",
        f"  samples: 360\n  tolerances: {{force_ratio: {value}}}\n",
    )
    assert error(text).endswith(
        f"verify.tolerances.force_ratio: must be a finite number, got {shown}"
    )


def test_booleans_are_not_numbers() -> None:
    text = edit(
        FOURBAR_TEXT, "      mass: 1 kg\n      com: [100", "      mass: true\n      com: [100"
    )
    assert error(text) == (
        "specs/x.yaml:16:7: mechanism.bodies.crank.mass: expected a mass (e.g. 0.5 kg), got true"
    )


def test_wrong_unit_dimension() -> None:
    text = edit(FOURBAR_TEXT, "A: [200 mm, 0]", "A: [3 kg, 0]")
    assert error(text) == (
        "specs/x.yaml:21:13: mechanism.bodies.crank.points.A.0: "
        "expected a length (e.g. 250 mm), got '3 kg'"
    )
    text = edit(
        FOURBAR_TEXT, "      mass: 1 kg\n      com: [100", "      mass: 3 m\n      com: [100"
    )
    assert error(text) == (
        "specs/x.yaml:16:7: mechanism.bodies.crank.mass: expected a mass (e.g. 0.5 kg), got '3 m'"
    )


CRANK_KEY = "    crank:            # link 1, l1 = OA\n"


@pytest.mark.parametrize(
    ("yaml_key", "shown", "field"),
    [
        ('"cr\'ank"', "'cr'ank'", '"cr\'ank"'),
        ("'cr\"ank'", "'cr\"ank'", '"cr\\"ank"'),
        ('"cr\\nank"', "'cr\\nank'", '"cr\\nank"'),
        ("'cr\\ank'", "'cr\\ank'", '"cr\\\\ank"'),
        ("'\\input{x}'", "'\\input{x}'", '"\\\\input{x}"'),
        ("<b>", "'<b>'", '"<b>"'),
        ("a b", "'a b'", '"a b"'),
        ("1st", "'1st'", '"1st"'),
        ("crÃ¤nk", "'crÃ¤nk'", '"cr\\u00c3\\u00a4nk"'),
    ],
)
def test_body_names_must_be_identifiers(yaml_key: str, shown: str, field: str) -> None:
    text = edit(FOURBAR_TEXT, CRANK_KEY, f"    {yaml_key}:\n")
    assert error(text) == (
        f"specs/x.yaml:15:5: mechanism.bodies.{field}: must be an ASCII identifier, got {shown}"
    )


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        (
            "name: fourbar_force",
            "name: '\\input{x}'",
            "6:1: name: must be an ASCII identifier, got '\\input{x}'",
        ),
        ("name: fourbar_force", "name: <b>", "6:1: name: must be an ASCII identifier, got '<b>'"),
        (
            "name: fourbar_force",
            'name: "a\\nb"',
            "6:1: name: must be an ASCII identifier, got 'a\\nb'",
        ),
        (
            "        A: [200 mm, 0]",
            "        'A\"': [200 mm, 0]",
            '21:9: mechanism.bodies.crank.points."A\\"": must be an ASCII identifier, got \'A"\'',
        ),
        (
            "    A: {type: revolute",
            "    'A-1': {type: revolute",
            "38:5: mechanism.joints.\"A-1\": must be an ASCII identifier, got 'A-1'",
        ),
        (
            "joint: O",
            "joint: O.1",
            "44:5: mechanism.input.joint: must be an ASCII identifier, got 'O.1'",
        ),
    ],
)
def test_other_names_must_be_identifiers(old: str, new: str, expected: str) -> None:
    assert error(edit(FOURBAR_TEXT, old, new)) == f"{F}:{expected}"


def test_diagnostics_stay_on_one_line() -> None:
    text = edit(FOURBAR_TEXT, CRANK_KEY, '    "a\\nb\\u2028c\\x07":\n')
    (line,) = errors(text)
    assert "\n" not in line and "\u2028" not in line and "\x07" not in line


def test_exactly_one_of() -> None:
    text = edit(FOURBAR_TEXT, "      radius_of_gyration: 56 mm\n", "")
    assert error(text) == (
        "specs/x.yaml:15:5: mechanism.bodies.crank: "
        "give exactly one of radius_of_gyration or inertia"
    )
    text = edit(
        FOURBAR_TEXT,
        "radius_of_gyration: 56 mm\n",
        "radius_of_gyration: 56 mm\n      inertia: 1 kg m^2\n",
    )
    assert error(text) == (
        "specs/x.yaml:19:7: mechanism.bodies.crank.inertia: "
        "give exactly one of radius_of_gyration or inertia, not both"
    )
    text = edit(FOURBAR_TEXT, "crank: {radius: 100 mm}", "crank: {radius: 100 mm, mass: 1 kg}")
    assert error(text) == (
        "specs/x.yaml:50:29: balance.counterweights.crank.mass: "
        "give exactly one of radius or mass, not both"
    )
    text = edit(FOURBAR_TEXT, "crank: {radius: 100 mm}", "crank: {}")
    assert error(text) == (
        "specs/x.yaml:50:5: balance.counterweights.crank: give exactly one of radius or mass"
    )
    text = edit(FOURBAR_TEXT, "B: {left_of: [A, C]}", "B: {left_of: [A, C], along_guide: ahead}")
    assert error(text).startswith(
        "specs/x.yaml:42:26: mechanism.assembly.B.along_guide: give exactly"
    )


def test_several_problems_give_several_diagnostics_in_file_order() -> None:
    text = edit(
        FOURBAR_TEXT, "      mass: 1 kg\n      com: [100", "      mass: -1 kg\n      com: [100"
    )
    text = edit(text, "C: [300 mm, 0]", "C: [300 mm, .nan]")
    text = edit(text, "  samples: 360", "  samples: 360\n  bogus: 1")
    text = edit(text, "name: fourbar_force", "name: 'four bar'")
    text = edit(text, "  cycles: 1\n", "  cycles: 1\n  cycles: 1\n")
    assert errors(text) == [
        "specs/x.yaml:6:1: name: must be an ASCII identifier, got 'four bar'",
        "specs/x.yaml:14:21: mechanism.bodies.ground.points.C.1: must be a finite number, got .nan",
        "specs/x.yaml:16:7: mechanism.bodies.crank.mass: must be > 0, got '-1 kg'",
        "specs/x.yaml:54:3: verify.cycles: duplicate key 'cycles' (first given on line 53)",
        "specs/x.yaml:56:3: verify.bogus: unknown key 'bogus' "
        "(expected one of: cycles, samples, tolerances, random_states, seed, step)",
    ]


# ---- references ------------------------------------------------------------------------------
def test_bad_connects_references() -> None:
    text = edit(FOURBAR_TEXT, "[crank.A, coupler.A]", "[crank.Z, couple.A]")
    assert errors(text) == [
        "specs/x.yaml:38:36: mechanism.joints.A.connects.0: body 'crank' has no point 'Z' "
        "(its points: O, A)",
        "specs/x.yaml:38:45: mechanism.joints.A.connects.1: unknown body 'couple' "
        "(bodies: ground, crank, coupler, rocker)",
    ]


def test_joint_to_itself() -> None:
    text = edit(FOURBAR_TEXT, "[crank.A, coupler.A]", "[crank.A, crank.O]")
    assert error(text) == (
        "specs/x.yaml:38:25: mechanism.joints.A.connects: "
        "a joint must connect two different bodies, got 'crank' twice"
    )


def test_assembly_references() -> None:
    text = edit(FOURBAR_TEXT, "B: {left_of: [A, C]}", "Q: {left_of: [A, X]}")
    assert errors(text) == [
        "specs/x.yaml:42:5: mechanism.assembly.Q: unknown joint 'Q' (joints: O, A, B, C)",
        "specs/x.yaml:42:22: mechanism.assembly.Q.left_of.1: "
        "unknown joint 'X' (joints: O, A, B, C)",
    ]
    text = edit(FOURBAR_TEXT, "B: {left_of: [A, C]}", "B: {left_of: [A, A]}")
    assert error(text) == (
        "specs/x.yaml:42:9: mechanism.assembly.B.left_of: must name two different joints, "
        "got 'A' twice"
    )


def test_input_references() -> None:
    assert error(edit(FOURBAR_TEXT, "joint: O", "joint: Z")) == (
        "specs/x.yaml:44:5: mechanism.input.joint: unknown joint 'Z' (joints: O, A, B, C)"
    )
    assert error(edit(FOURBAR_TEXT, "joint: O", "joint: B")) == (
        "specs/x.yaml:44:5: mechanism.input.joint: the input joint must connect ground, "
        "B connects coupler and rocker"
    )
    assert error(edit(SLIDER_TEXT, "joint: O", "joint: guide")) == (
        "specs/x.yaml:41:5: mechanism.input.joint: the input joint must be revolute, "
        "guide is prismatic"
    )


def test_counterweight_references() -> None:
    text = edit(FOURBAR_TEXT, "crank: {radius: 100 mm}", "ground: {radius: 100 mm}")
    assert error(text) == (
        "specs/x.yaml:50:5: balance.counterweights.ground: "
        "ground is fixed: it cannot carry a counterweight"
    )
    text = edit(FOURBAR_TEXT, "crank: {radius: 100 mm}", "wheel: {radius: 100 mm}")
    assert error(text) == (
        "specs/x.yaml:50:5: balance.counterweights.wheel: unknown body 'wheel' "
        "(bodies: ground, crank, coupler, rocker)"
    )


# ---- YAML level --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("", "1:1: empty spec: expected a mapping"),
        ("# only a comment\n", "1:1: empty spec: expected a mapping"),
        ("hello", "1:1: expected a mapping, got 'hello'"),
        (
            "a: [1\n",
            "2:1: YAML syntax error: expected ',' or ']', but got '<stream end>' "
            "(while parsing a flow sequence)",
        ),
        ("a: 1\n b: 2\n", "2:3: YAML syntax error: mapping values are not allowed here"),
        (
            "a: 1\n---\nb: 2\n",
            "2:1: YAML syntax error: but found another document "
            "(expected a single document in the stream)",
        ),
        ("a: \x07\n", "1:4: YAML syntax error: unacceptable character #x0007"),
        ("[" * 3000, "1:65: nested more than 64 levels deep"),
        ("? [a]\n: 1\n", "1:3: a mapping key must be a name, not a list or mapping"),
    ],
)
def test_yaml_level_errors(text: str, expected: str) -> None:
    assert errors(text)[0] == f"{F}:{expected}"


def test_syntax_error_in_a_spec_is_located() -> None:
    assert error(edit(FOURBAR_TEXT, "  cycles: 1", " cycles: 1")) == (
        "specs/x.yaml:54:10: YAML syntax error: mapping values are not allowed here"
    )


def test_tags_and_aliases() -> None:
    text = edit(FOURBAR_TEXT, "samples: 360", "samples: !!python/object:os.system 360")
    assert error(text) == (
        "specs/x.yaml:54:12: verify.samples: unsupported YAML tag '!!python/object:os.system'"
    )
    text = edit(FOURBAR_TEXT, "samples: 360", "samples: !!int 360")
    assert load_text(text, F).verify.samples == 360
    text = edit(FOURBAR_TEXT, "samples: 360", "samples: !!str 360")
    assert error(text) == "specs/x.yaml:54:3: verify.samples: expected an integer, got '360'"
    found = errors("a: &x [*x]\n")
    assert f"{F}:1:4: a.0: recursive alias" in found
    laughs = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
        f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n"
        for p, c in zip("abcdefgh", "bcdefghi", strict=True)
    )
    assert any("document too large" in e for e in errors(laughs))


def test_yaml_11_words_are_strings() -> None:
    # YAML 1.2 core schema: `no`, `on`, `y` are strings, so they are fine as names.
    text = edit(
        FOURBAR_TEXT,
        "    B: {left_of: [A, C]}",
        "    B: {left_of: [A, C]}\n    on: {along_guide: ahead}",
    )
    assert (
        error(text)
        == "specs/x.yaml:43:5: mechanism.assembly.on: unknown joint 'on' (joints: O, A, B, C)"
    )


def test_missing_file() -> None:
    with pytest.raises(SpecError) as info:
        load_spec("/nonexistent/spec.yaml")
    assert str(info.value).startswith("/nonexistent/spec.yaml:1:1: cannot read the spec")


# ---- units ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("value", "dimension", "si"),
    [
        ("250 mm", "length", 0.25),
        ("25 cm", "length", 0.25),
        ("1 m", "length", 1.0),
        (0, "length", 0.0),  # a bare number only for 0 (tests/test_units_rule.py)
        (0.0, "angle", 0.0),
        ("164 deg", "angle", math.radians(164)),
        ("10 rev/s", "angular_speed", 20 * math.pi),
        ("600 rpm", "angular_speed", 20 * math.pi),
        ("3.5 rad/s", "angular_speed", 3.5),
        ("90 deg/s", "angular_speed", math.pi / 2),
        ("0.0004 kg m^2", "inertia", 0.0004),
        ("4 kg*m^2", "inertia", 4.0),
        ("0.5 kg", "mass", 0.5),
        ("5 g", "mass", 0.005),
        ("1e-4 s", "time", 1e-4),
        ("2 ms", "time", 0.002),
        ("-.5 mm", "length", -0.0005),
        ("2ms", "time", 0.002),
    ],
)
def test_units(value: object, dimension: Any, si: float) -> None:
    assert parse_quantity(value, dimension) == pytest.approx(si, rel=1e-15)


@pytest.mark.parametrize(
    ("value", "dimension", "message"),
    [
        ("3 kg", "length", "expected a length (e.g. 250 mm), got '3 kg'"),
        ("3 mm", "mass", "expected a mass (e.g. 0.5 kg), got '3 mm'"),
        (True, "length", "expected a length (e.g. 250 mm), got true"),
        (None, "angle", "expected an angle (e.g. 30 deg), got null"),
        ([1], "angle", "expected an angle (e.g. 30 deg), got a list"),
        (math.nan, "length", "must be a finite number, got .nan"),
        (-math.inf, "length", "must be a finite number, got -.inf"),
        ("1e308 km", "length", "must be a finite number, got '1e308 km'"),
        (10**400, "mass", "must be a finite number, got a huge integer"),
        ("nan mm", "length", "expected a length (e.g. 250 mm), got 'nan mm'"),
        ("1 + 1 mm", "length", "expected a length (e.g. 250 mm), got '1 + 1 mm'"),
        (
            "__import__('os') mm",
            "length",
            "expected a length (e.g. 250 mm), got '__import__('os') mm'",
        ),
        ("3 mmm", "length", "unknown unit 'mmm' in '3 mmm' (length units: m, dm, cm, mm, um, km)"),
    ],
)
def test_unit_errors(value: object, dimension: Any, message: str) -> None:
    with pytest.raises(QuantityError) as info:
        parse_quantity(value, dimension)
    assert str(info.value) == message


# ---- JSON schema -----------------------------------------------------------------------------
def test_committed_schema_is_current() -> None:
    assert SCHEMA_PATH == ROOT / "specs" / "schema.json"
    assert SCHEMA_PATH.read_text(encoding="utf-8") == render(), (
        "specs/schema.json is stale: run python -m compiler.spec.schema"
    )
    schema = json_schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["$id"] and schema["title"]
    # deterministic: fresh interpreters under other hash seeds render the same bytes (a
    # set or dict order that followed str hashes would differ between them)
    code = "import sys; from compiler.spec.schema import render; sys.stdout.write(render())"
    out = under_seeds(code, ("0", "4242"))
    assert out["0"] == out["4242"] == SCHEMA_PATH.read_text(encoding="utf-8")


def test_examples_validate_against_the_schema() -> None:
    jsonschema = pytest.importorskip("jsonschema")
    validator = jsonschema.Draft202012Validator(json_schema())
    validator.check_schema(json_schema())
    shipped = [p.read_text() for p in sorted(Path("specs").glob("*.yaml"))]
    assert len(shipped) >= 4
    for text in shipped:
        assert list(validator.iter_errors(yaml.safe_load(text))) == []
    for text in (FOURBAR_TEXT, SLIDER_TEXT):
        data = yaml.safe_load(text)
        assert list(validator.iter_errors(data)) == []
        bad = copy.deepcopy(data)
        bad["mechanism"]["bodies"]["crank"]["mass"] = "1 m"
        assert list(validator.iter_errors(bad))
        bad = copy.deepcopy(data)
        bad["mechanism"]["bodies"]["crank"]["points"]["a b"] = [0, 0]
        assert list(validator.iter_errors(bad))


# ---- robustness: mutated specs raise SpecError or load ------------------------------------
_SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(
        [
            "250 mm",
            "3 kg",
            "-1",
            "0",
            "1e-4",
            ".nan",
            "ground",
            "ground.O",
            "crank.A",
            "revolute",
            "prismatic",
            "ahead",
            "\\input{x}",
            "<b>",
            "a\nb",
            "O",
            "A",
            "B",
            "C",
        ]
    ),
)
_VALUES = st.recursive(
    _SCALARS,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3),
        st.dictionaries(st.text(max_size=6), inner, max_size=3),
    ),
    max_leaves=6,
)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _get(node: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        node = node[p]
    return node


@st.composite
def mutated_specs(draw: st.DrawFn, texts: tuple[str, ...] = (FOURBAR_TEXT, SLIDER_TEXT)) -> str:
    text = draw(st.sampled_from(texts))
    data = yaml.safe_load(text)
    for _ in range(draw(st.integers(min_value=1, max_value=3))):
        op = draw(st.sampled_from(["delete", "replace", "insert", "rename"]))
        paths = [p for p in _paths(data) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _get(data, path[:-1])
        key = path[-1]
        if op == "delete":
            del parent[key]
        elif op == "replace":
            parent[key] = draw(_VALUES)
        elif op == "insert" and isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=8))] = draw(_VALUES)
        elif op == "rename" and isinstance(parent, dict):
            parent[draw(st.text(max_size=8))] = parent.pop(key)
    out = yaml.safe_dump(data, sort_keys=False, allow_unicode=draw(st.booleans()))
    lines = out.splitlines(keepends=True)
    text_op = draw(st.sampled_from(["none", "duplicate", "insert", "truncate", "replace"]))
    if lines and text_op != "none":
        i = draw(st.integers(min_value=0, max_value=len(lines) - 1))
        if text_op == "duplicate":  # a duplicate key (or a syntax error)
            lines.insert(i, lines[i])
        elif text_op == "insert":
            lines.insert(i, draw(st.text(max_size=20)) + "\n")
        elif text_op == "truncate":
            lines = lines[:i]
        else:
            lines[i] = draw(st.text(max_size=30))
    return "".join(lines)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_specs())
def test_mutated_specs_load_or_raise_spec_error(text: str) -> None:
    try:
        spec = load_text(text, F)
    except SpecError as e:
        assert e.diagnostics
        for d in e.diagnostics:
            assert d.line >= 1 and d.column >= 1
            assert "\n" not in str(d)
    else:
        spec.mechanism.verify()
        json.dumps(spec.inputs)


@settings(max_examples=100, deadline=None)
@given(st.text(max_size=200))
def test_random_text_loads_or_raises_spec_error(text: str) -> None:
    try:
        load_text(text, F)
    except SpecError:
        pass
