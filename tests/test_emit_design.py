"""design.json: deterministic, ordered, ASCII, and honest about round-off."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import pytest

from compiler.emit.design_json import design_document, render_design
from compiler.emit.report import ROUNDOFF_RELATIVE
from compiler.ir.config import Tolerances
from compiler.ir.mechanism import Counterweight
from compiler.kinematics import solve
from tests.clirun import under_seeds
from tests.emit_fixtures import M_CW1, fourbar_result, slider_crank_result

ROOT = Path(__file__).resolve().parents[1]

RENDER = """
import sys
from tests.emit_fixtures import fourbar_result
from compiler.emit.design_json import render_design
sys.stdout.write(render_design(fourbar_result()))
"""


def _floats(value: object) -> list[float]:
    if isinstance(value, dict):
        return [f for v in value.values() for f in _floats(v)]
    if isinstance(value, list):
        return [f for v in value for f in _floats(v)]
    return [value] if isinstance(value, float) else []


def test_render_twice_is_identical() -> None:
    assert render_design(fourbar_result()) == render_design(fourbar_result())


def test_render_does_not_depend_on_the_hash_seed() -> None:
    a, b = under_seeds(RENDER, ("0", "2718281")).values()  # two interpreters at once
    assert a == b
    assert a == render_design(fourbar_result())


def test_layout_is_json_with_fixed_key_order_and_trailing_newline() -> None:
    text = render_design(fourbar_result())
    assert text.endswith("}\n") and not text.endswith("\n\n")
    doc = json.loads(text)
    assert list(doc) == [
        "tool",
        "schema_version",
        "spec",
        "topology",
        "initial_configuration",
        "design",
        "comparisons",
        "shaking",
        "verification",
    ]
    assert doc["tool"]["name"] == "balance-compiler"
    # coordinates stay on one line
    assert '"com": [0.1, 0.0]' in text


def test_topology_and_design_values() -> None:
    doc = design_document(fourbar_result())
    topo = doc["topology"]
    assert [b["name"] for b in topo["bodies"]] == ["ground", "crank", "coupler", "rocker"]
    assert topo["dyads"] == [
        {
            "kind": "RRR",
            "link": "coupler",
            "other": "rocker",
            "joint_link": "A",
            "middle": "B",
            "joint_other": "C",
            "mode": 1,
        }
    ]
    assert topo["cut_joints"] == ["B"] and topo["mobility"] == 1
    cws = {c["body"]: c for c in doc["design"]["counterweights"]}
    assert cws["crank"]["mass"] == 2.0 and cws["crank"]["position"] == [-0.1, 0.0]
    assert cws["rocker"]["mass"] == 1.0 and cws["rocker"]["position"] == [-0.25, 0.0]
    values = {v["name"]: v for v in doc["design"]["values"]}
    assert values["counterweight.crank.mass"]["relative_difference"] == 0.0
    assert values["counterweight.rocker.mass"]["relative_difference"] == pytest.approx(-1 / 11)
    assert values["counterweight.rocker.radius"]["paper"] is None
    assert doc["comparisons"][1]["agrees"] is False
    assert doc["spec"]["inputs"]["balance"]["counterweights"]["rocker"] == {"radius": 0.25}


def test_initial_configuration_matches_the_kinematics() -> None:
    r = fourbar_result()
    doc = design_document(r)
    motion = solve(r.balanced, 0.0)
    b = {j["joint"]: j["position"] for j in doc["initial_configuration"]["joints"]}["B"]
    z = motion["rocker"].point(complex(0.25, 0.0))[0][0]
    assert b == pytest.approx([z.real, z.imag], rel=1e-11)
    poses = {p["body"]: p for p in doc["initial_configuration"]["poses"]}
    assert poses["crank"]["angle"] == 0.0
    assert -math.pi < poses["rocker"]["angle"] <= math.pi


def test_round_off_components_are_written_as_zero() -> None:
    r = fourbar_result()
    # a counterweight placed by an angle of 180 degrees: sin(pi) is 1.2e-17, not 0
    p = (0.1 * math.cos(math.pi), 0.1 * math.sin(math.pi))
    assert p[1] != 0.0
    cw = Counterweight("cw_crank", "crank", p, M_CW1, 0.0, 0.1)
    crank = replace(r.balanced.body("crank"), counterweights=(cw,))
    balanced = replace(
        r.balanced, bodies=tuple(crank if b.name == "crank" else b for b in r.balanced.bodies)
    )
    doc = design_document(replace(r, balanced=balanced))
    assert doc["design"]["counterweights"][0]["position"] == [-0.1, 0.0]


def test_every_float_has_at_most_12_significant_digits() -> None:
    """Except the drive `balance verify DIR` runs, which is the compiler's own doubles."""
    for doc in (design_document(fourbar_result()), design_document(slider_crank_result())):
        drive = doc["verification"].pop("drive")
        for f in _floats(doc):
            assert f == float(f"{f:.12g}")
        assert any(f != float(f"{f:.12g}") for f in _floats(drive))


def test_the_drive_is_the_compilers_exact_doubles() -> None:
    r = fourbar_result()
    drive = design_document(r)["verification"]["drive"]
    (first,) = drive["inputs"]
    im = r.balanced.input
    assert (first["joint"], first["kind"], first["law"]) == (im.joint, "revolute", "constant_speed")
    assert first["rate"] == im.speed and first["speed"] == im.speed  # the crank is the child
    assert first["angle0"] == im.angle0 and first["position0"] == 0.0
    assert drive["duration"] == 2 * math.pi / abs(im.speed)
    assert json.loads(json.dumps(drive)) == drive  # round-trips exactly


def test_balanced_force_is_a_bound_not_noise_digits() -> None:
    force = design_document(fourbar_result())["shaking"]["force"]
    assert force["balanced"]["peak"] == {
        "below": ROUNDOFF_RELATIVE,
        "relative_to": "shaking.force.original.peak",
    }
    assert force["ratio"]["peak"] == {"below": ROUNDOFF_RELATIVE}
    assert force["balanced_at_roundoff"] is True
    assert force["original"]["peak"] > 1000.0
    moment = design_document(fourbar_result())["shaking"]["moment"]
    assert moment["balanced_at_roundoff"] is False
    assert isinstance(moment["balanced"]["peak"], float)
    assert moment["ratio"]["peak"] == pytest.approx(
        moment["balanced"]["peak"] / moment["original"]["peak"], rel=1e-9
    )


def test_a_small_residual_keeps_only_the_digits_above_round_off() -> None:
    r = fourbar_result()
    crank = r.balanced.body("crank")
    (cw,) = crank.counterweights
    off = replace(crank, counterweights=(replace(cw, mass=cw.mass * (1 + 1e-6)),))
    balanced = replace(
        r.balanced, bodies=tuple(off if b.name == "crank" else b for b in r.balanced.bodies)
    )
    force = design_document(replace(r, balanced=balanced))["shaking"]["force"]
    ratio = force["ratio"]["peak"]
    assert isinstance(ratio, float) and 1e-8 < ratio < 1e-5
    digits = math.floor(math.log10(ratio / 1e-12))
    assert ratio == float(f"{ratio:.{digits}g}")
    assert force["balanced_at_roundoff"] is False


def test_verification_echoes_the_spec_tolerances() -> None:
    doc = design_document(fourbar_result())
    t = Tolerances()
    assert doc["verification"]["tolerances"] == {
        "force_ratio": t.force_ratio,
        "moment_ratio": t.moment_ratio,
        "dynamic_force_ratio": t.dynamic_force_ratio,
        "extrapolated_force_ratio": t.extrapolated_force_ratio,
        "dynamic_time_step": t.dynamic_time_step,
    }
    assert doc["verification"]["samples"] == 360


def test_output_is_ascii_and_round_trips_text() -> None:
    desc = 'Vierergelenk f\u00fcr \u00e9tude \u2028 "quoted" \\ back'
    text = render_design(fourbar_result(description=desc))
    text.encode("ascii")
    assert json.loads(text)["spec"]["description"] == desc


def test_non_finite_numbers_are_refused() -> None:
    r = fourbar_result()
    spec = replace(r.spec, inputs={**r.spec.inputs, "bad": float("nan")})
    with pytest.raises(ValueError, match="non-finite"):
        render_design(replace(r, spec=spec))


def test_slider_crank_has_a_prismatic_joint_and_its_bound() -> None:
    doc = design_document(slider_crank_result())
    guide = {j["name"]: j for j in doc["topology"]["joints"]}["guide"]
    assert guide["kind"] == "prismatic" and guide["axis_angle"] == 0.0
    assert doc["shaking"]["force"]["balanced_at_roundoff"] is True


def test_topology_marks_what_the_balancing_changed() -> None:
    r = fourbar_result()
    doc = design_document(r)
    assert doc["topology"]["added_bodies"] == [] and doc["topology"]["modified_bodies"] == []
    # moment balancing sets inertias: the body is reported as changed, with its new data
    rocker = replace(r.balanced.body("rocker"), inertia=0.02)
    balanced = replace(
        r.balanced, bodies=tuple(rocker if b.name == "rocker" else b for b in r.balanced.bodies)
    )
    doc = design_document(replace(r, balanced=balanced))
    assert doc["topology"]["modified_bodies"] == ["rocker"]
    assert {b["name"]: b for b in doc["topology"]["bodies"]}["rocker"]["inertia"] == 0.02
