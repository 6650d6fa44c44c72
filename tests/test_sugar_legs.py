"""`mechanism.legs`: a leg written once and repeated about an axis expands into the bodies
and joints of the robot written out by hand; errors in the expansion are located at the
template (naming the leg); `balance check --expanded` prints YAML that loads back to the
same mechanism, for every shipped linkage spec too."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
import warnings
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.errors import SpecError
from compiler.ir.mechanism import Mechanism
from compiler.spec.loader import load_spec, load_text
from compiler.spec.sugar.emit import expand_file

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / "tests" / "data"
LEGS = DATA / "rrr3_legs.yaml"
WRITTEN = DATA / "rrr3_written_out.yaml"


def _mech(text: str, path: str = "x.yaml") -> Mechanism:
    spec = load_text(text, path)
    return replace(spec.mechanism, source_file="-")  # type: ignore[union-attr]


def _errors(text: str) -> list[str]:
    with pytest.raises(SpecError) as e:
        load_text(text, "x.yaml")
    return [str(d) for d in e.value.diagnostics]


def _line(text: str, needle: str, nth: int = 0) -> int:
    lines = [i for i, line in enumerate(text.splitlines(), 1) if needle in line]
    return lines[nth]


def test_legs_expand_to_the_robot_written_out_leg_by_leg() -> None:
    sugar = _mech(LEGS.read_text(), str(LEGS))
    by_hand = _mech(WRITTEN.read_text(), str(WRITTEN))
    assert sugar == by_hand
    assert [b.name for b in sugar.bodies] == [
        "ground", "platform", "crank1", "distal1", "crank2", "distal2", "crank3", "distal3"
    ]  # fmt: skip
    assert sugar.body("ground").point("A2") == (0.35 * math.sqrt(3) / 2, 0.175)
    assert sugar.mobility == 3


def test_step_is_the_same_as_the_angles() -> None:
    text = LEGS.read_text()
    stepped = text.replace("angles: [-90 deg, 30 deg, 150 deg]", "start: -90 deg, step: 120 deg")
    assert stepped != text
    assert _mech(stepped) == _mech(text)


def test_an_override_changes_only_that_leg() -> None:
    text = LEGS.read_text()
    base = _mech(text.replace("2: {distal: {mass: 0.45 kg}}", "{}"))
    over = _mech(text)
    changed = [b.name for b in over.bodies if b != base.body(b.name)]
    assert changed == ["distal2"]
    assert over.body("distal2").mass == 0.45 and base.body("distal2").mass == 0.4
    # the inertia follows the override's mass (radius of gyration from the template)
    assert over.body("distal2").inertia == pytest.approx(0.45 * 0.06**2, rel=1e-15)
    assert over.joints == base.joints


def test_an_error_in_one_leg_is_located_at_the_override_and_names_the_leg() -> None:
    text = LEGS.read_text().replace("2: {distal: {mass: 0.45 kg}}", "2: {distal: {mass: -1 kg}}")
    (msg,) = _errors(text)
    line = _line(text, "mass: -1 kg")
    assert msg.startswith(f"x.yaml:{line}:")
    assert 'mechanism.legs.overrides."2".distal.mass: leg 2: must be > 0' in msg


def test_an_error_in_the_template_is_reported_once_per_leg_at_the_template_line() -> None:
    text = LEGS.read_text().replace("mass: 0.4 kg", "mass: 0 kg")
    msgs = _errors(text)
    line = _line(text, "mass: 0 kg")
    # legs 1 and 3 take the template's mass; leg 2 overrides it
    assert [m.split(": ", 1)[0] for m in msgs] == [f"x.yaml:{line}:9"] * 2
    assert [m.split("leg ")[1][0] for m in msgs] == ["1", "3"]
    assert all("mechanism.legs.bodies.distal.mass: leg" in m for m in msgs)


def test_a_bad_reference_in_a_template_joint_is_located_there() -> None:
    text = LEGS.read_text().replace("connects: [crank.B, distal.B]", "connects: [crank.B, distl.B]")
    msgs = _errors(text)
    line = _line(text, "distl.B")
    assert len(msgs) == 3
    for k, m in enumerate(msgs, 1):
        assert m.startswith(f"x.yaml:{line}:")
        assert f"mechanism.legs.joints.B.connects.1: leg {k}: unknown body 'distl'" in m


@pytest.mark.parametrize(
    ("old", "new", "field", "words"),
    [
        ("count: 3,", "count: 4,", "mechanism.legs.repeat.angles", "3 angles for count 4"),
        ("2: {distal:", "5: {distal:", 'mechanism.legs.overrides."5"', "a leg number 1 to 3"),
        ("2: {distal:", "\u00b2: {distal:", 'mechanism.legs.overrides."\\u00b2"', "a leg number"),
        ("2: {distal:", "2: {distl:", 'mechanism.legs.overrides."2".distl', "unknown key 'distl'"),
        ("platform: {C:", "plaform: {C:", "mechanism.legs.points.plaform", "unknown body"),
        ("about: [0, 0]", "about: [0, 0, 0]", "mechanism.legs.repeat.about", "a point [x, y]"),
        ("angles: [-90 deg,", "angles: [-90,", "mechanism.legs.repeat.angles.0", "no unit"),
        ("  inputs:", "    foo: 1\n  inputs:", "mechanism.legs.foo", "unknown key 'foo'"),
        ("    crank:\n", "    platform:\n", "mechanism.legs.bodies.platform", "a body of the spec"),
    ],
)
def test_malformed_legs_are_located(old: str, new: str, field: str, words: str) -> None:
    text = LEGS.read_text()
    assert old in text
    text = text.replace(old, new, 1)
    if words == "no unit":  # a bare number is read in SI with a warning, like any field
        with pytest.warns(UserWarning, match="has no unit"):
            _mech(text)
        return
    msgs = _errors(text)
    assert any(f": {field}: " in m and words in m for m in msgs), msgs
    assert all(m.startswith("x.yaml:") for m in msgs)


PRR = """\
spec_version: 1
name: prr3
description: Sliders on ground guides, one per leg, the guides turning with the legs.
mechanism:
  kind: planar-linkage
  bodies:
    ground: {points: {O: [0, 0]}}
    platform: {mass: 1 kg, com: [0, 0], inertia: 0.01 kg m^2, points: {P: [0, 0]}}
  legs:
    repeat: {count: 3, step: 120 deg}
    points: {ground: {G: [300 mm, 0]}, platform: {C: [80 mm, 0]}}
    bodies:
      slider: {mass: 0.5 kg, com: [0, 0], inertia: 0.001 kg m^2, points: {S: [0, 0]}}
      link:
        {mass: 0.3 kg, com: [100 mm, 0], inertia: 0.001 kg m^2, points: {S: [0, 0], C: [200 mm, 0]}}
    joints:
      G: {type: prismatic, connects: [ground.G, slider.S], axis: 90 deg}
      S: {type: revolute, connects: [slider.S, link.S]}
      C: {type: revolute, connects: [link.C, platform.C]}
  input: {joint: S1, angle: 0 deg, speed: 1 rev/s}
balance: {strategy: given}
"""


def test_a_guide_on_a_shared_body_turns_with_the_leg() -> None:
    # stage 3 refuses a revolute input that is not to ground: the expansion is what matters
    msgs = _errors(PRR)
    assert all("mechanism.input.joint" in m for m in msgs), msgs
    from compiler.spec.sugar import expand
    from compiler.spec.yaml_source import _parse

    data, walker = _parse(PRR, "x.yaml")
    joints = expand(data, walker.smap, "x.yaml").data["mechanism"]["joints"]
    assert [joints[f"G{i}"]["axis"] for i in (1, 2, 3)] == [
        f"{math.pi / 2!r} rad",
        f"{math.pi / 2 + 2 * math.pi / 3!r} rad",
        f"{math.pi / 2 + 4 * math.pi / 3!r} rad",
    ]
    assert joints["S2"]["connects"] == ["slider2.S", "link2.S"]  # leg bodies: own frames


def test_expanded_output_loads_to_the_same_mechanism(tmp_path: Path) -> None:
    out = tmp_path / "expanded.yaml"
    out.write_text(expand_file(str(LEGS)))
    assert out.read_text().startswith(f"# {LEGS}, expanded by `balance check --expanded`")
    assert "legs:" not in out.read_text()
    again = replace(load_spec(str(out)).mechanism, source_file="-")  # type: ignore[union-attr]
    assert again == _mech(LEGS.read_text())


LINKAGES = [
    p
    for p in sorted((REPO / "specs").glob("*.yaml"))
    if "kind: planar-linkage" in p.read_text() or "kind: serial-arm" in p.read_text()
]


@pytest.mark.parametrize("spec", LINKAGES, ids=lambda p: p.stem)
def test_a_spec_without_shorthands_prints_itself_and_loads_back(spec: Path, tmp_path: Path) -> None:
    out = tmp_path / spec.name
    out.write_text(expand_file(str(spec)))
    a, b = (load_spec(str(p)) for p in (spec, out))
    assert _same(a) == _same(b)


def _same(loaded: object) -> object:
    """A loaded spec without the file name and the source positions (comments moved)."""
    for key in ("mechanism", "arm"):
        ir = getattr(loaded, key, None)
        if ir is not None:
            moved = replace(ir, source_file="-", source_map={})
            loaded = replace(loaded, **{key: moved})  # type: ignore[type-var]
    return replace(loaded, path="-", source_map={})  # type: ignore[type-var]


def test_balance_check_expanded_on_the_command_line(tmp_path: Path) -> None:
    run = subprocess.run(
        [sys.executable, "-m", "compiler.cli", "check", "--expanded", str(LEGS)],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout == expand_file(str(LEGS))
    bad = tmp_path / "bad.yaml"
    bad.write_text(LEGS.read_text().replace("count: 3,", "count: 4,"))
    run = subprocess.run(
        [sys.executable, "-m", "compiler.cli", "check", "--expanded", str(bad)],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert run.returncode == 2 and run.stdout == ""
    assert "mechanism.legs.repeat.angles: 3 angles for count 4" in run.stderr


def test_the_shorthand_validates_against_the_schema() -> None:
    jsonschema = pytest.importorskip("jsonschema")
    import yaml

    from compiler.spec.schema import json_schema

    validator = jsonschema.Draft202012Validator(json_schema())
    data = yaml.safe_load(LEGS.read_text())
    assert list(validator.iter_errors(data)) == []
    data["mechanism"]["legs"]["repeat"]["count"] = 0
    assert list(validator.iter_errors(data))
    del data["mechanism"]["legs"]
    assert list(validator.iter_errors(data))  # then joints are required


_SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-5, max_value=5),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(["250 mm", "30 deg", "ground.A", "crank.A", "A", "revolute", "prismatic",
                     "2", "x.y.z", "0"]),
)  # fmt: skip
_VALUES = st.recursive(
    _SCALARS,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3),
        st.dictionaries(
            st.sampled_from(["1", "2", "A", "crank", "mass", "points", "joints", "ground"]),
            inner,
            max_size=3,
        ),
    ),
    max_leaves=5,
)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    items = (
        node.items()
        if isinstance(node, dict)
        else enumerate(node)
        if isinstance(node, list)
        else ()
    )
    for k, v in items:
        out += _paths(v, (*prefix, k))
    return out


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_a_mutated_shorthand_loads_or_is_a_located_error(data: Any) -> None:
    import yaml

    tree = yaml.safe_load(LEGS.read_text())
    legs = tree["mechanism"]["legs"]
    paths = _paths(legs)[1:]
    path = data.draw(st.sampled_from(paths))
    node = legs
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = data.draw(_VALUES)
    text = yaml.safe_dump(tree, sort_keys=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            load_text(text, "x.yaml")
        except SpecError as e:
            assert e.diagnostics and all(d.line >= 1 for d in e.diagnostics)


TWIN = DATA / "twin_fourbars_legs.yaml"


def test_a_design_error_in_a_generated_body_is_located_at_the_template_and_names_the_leg() -> None:
    from compiler.errors import DesignError
    from compiler.pipeline import compile_spec

    text = TWIN.read_text()
    result = compile_spec(load_text(text, "x.yaml"))  # the design as written compiles
    assert result.balanced.body("coupler2").mass == 1.2
    bad = text.replace("2: {coupler: {mass: 1.2 kg}}", "2: {rocker: {points: {B: [0, 0]}}}")
    assert bad != text
    with pytest.raises(DesignError) as e:
        compile_spec(load_text(bad, "x.yaml"))
    (d,) = e.value.diagnostics
    assert d.field == "mechanism.legs.bodies.rocker.points.C"
    assert d.line == _line(bad, "rocker: {mass: 1 kg")
    assert d.message.startswith("leg 2: link rocker2 has zero length")


RPR_LEGS = DATA / "rpr3_legs.yaml"
RPR_PLAIN = DATA / "rpr3_plain.yaml"


def _floats_close(a: object, b: object) -> bool:
    """Equal, floats within round-off (the hand-written points are decimal strings)."""
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=4e-16, abs_tol=1e-18)
    if isinstance(a, tuple | list) and isinstance(b, tuple | list):
        return len(a) == len(b) and all(_floats_close(x, y) for x, y in zip(a, b, strict=True))
    if dataclasses.is_dataclass(a) and type(a) is type(b):
        fields = [f.name for f in dataclasses.fields(a) if f.compare]
        return all(_floats_close(getattr(a, f), getattr(b, f)) for f in fields)
    return a == b


def test_a_pose_driven_robot_written_with_legs_is_the_robot_written_out() -> None:
    text = RPR_LEGS.read_text()
    bare = text.replace("      points: {E: [0 mm, 0 mm]}\n", "      points: {}\n")
    bare = bare[: bare.index("  rules:\n")]
    sugar = _mech(bare)
    plain = _mech(RPR_PLAIN.read_text())
    assert [b.name for b in sugar.bodies] == [b.name for b in plain.bodies]
    assert sugar.joints == plain.joints and sugar.assembly == plain.assembly
    assert sugar.inputs == plain.inputs and sugar.drive == plain.drive
    assert _floats_close(replace(sugar, name="-"), replace(plain, name="-"))
    heavier = _mech(bare.replace("mass: 0.37 kg", "mass: 0.3700001 kg"))
    assert not _floats_close(replace(heavier, name="-"), replace(plain, name="-"))
    # the ground point A2 of the file is written with 17 digits; ours is sqrt(3)/2 x 350 mm
    assert sugar.body("ground").point("A2") != plain.body("ground").point("A2")


def test_the_robot_with_legs_and_an_idler_rule_compiles_and_closes_the_idler() -> None:
    """Along the trajectory of specs/rpr3_idler.yaml the idler E-F-P closes: |EF| = l5,
    |FP| = l6, F on the right of E -> P (elbow right)."""
    import numpy as np

    from compiler.kinematics.inverse import inverse
    from compiler.kinematics.trajectory import target
    from compiler.pipeline import run

    spec = load_text(RPR_LEGS.read_text(), str(RPR_LEGS))
    state = run(spec)  # type: ignore[arg-type]
    mech = state.mechanism
    assert {"link5", "link6"} <= {b.name for b in mech.bodies}
    tgt = target(mech)
    f = inverse(mech, tgt).motion["link5"].point(0.15 + 0j)[0]
    p = tgt.position
    assert np.max(np.abs(np.abs(f) - 0.15)) < 1e-12  # E = O
    assert np.max(np.abs(np.abs(p - f) - 0.1581)) < 1e-12
    assert np.all(np.imag(np.conj(p) * f) < 0)


def test_overrides_of_a_template_point_and_of_a_joint_change_that_leg_only() -> None:
    text = LEGS.read_text()
    old = "      2: {distal: {mass: 0.45 kg}}"
    assert old in text
    moved = _mech(text.replace(old, old + "\n      3: {points: {ground: {A: [400 mm, 0]}}}"))
    base = _mech(text)
    g, g0 = moved.body("ground"), base.body("ground")
    assert g.point("A1") == g0.point("A1") and g.point("A2") == g0.point("A2")
    assert g.point("A3") == (-0.4 * math.sqrt(3) / 2, 0.4 * 0.5)  # 150 deg, exact
    assert moved.body("platform") == base.body("platform")
    from compiler.spec.sugar import expand
    from compiler.spec.yaml_source import _parse

    over = PRR.replace("  input:", "    overrides: {2: {joints: {G: {axis: 0 deg}}}}\n  input:")
    data, walker = _parse(over, "x.yaml")
    joints = expand(data, walker.smap, "x.yaml").data["mechanism"]["joints"]
    assert joints["G1"]["axis"] == f"{math.pi / 2!r} rad"
    assert joints["G2"]["axis"] == f"{2 * math.pi / 3!r} rad"  # 0 deg + the leg's 120 deg
    bad = over.replace("joints: {G: {axis", "joints: {H: {axis")
    data, walker = _parse(bad, "x.yaml")
    with pytest.raises(SpecError) as e:
        expand(data, walker.smap, "x.yaml")
    assert "mechanism.legs.overrides.\"2\".joints.H: the leg has no joint 'H'" in str(e.value)
