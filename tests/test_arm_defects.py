"""Arm defects of issue 16, item 8, on shipped specs modified in the test: a DH theta offset
(a reparametrisation) gives the same design, inertia messages name the inertia the
decoupling solved, and a counterweight the balancing does not need is reported."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from compiler.errors import DesignError, collecting_warnings
from compiler.pipeline import ArmCompileResult, compile_spec
from compiler.spec.loader import load_spec

REPO = Path(__file__).resolve().parents[1]


def _variant(tmp_path: Path, name: str, *edits: tuple[str, str]) -> Path:
    text = (REPO / "specs" / f"{name}.yaml").read_text()
    for old, new in edits:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def _compile(path: Path) -> ArmCompileResult:
    result = compile_spec(load_spec(str(path)))
    assert isinstance(result, ArmCompileResult)
    return result


def _numbers(result: ArmCompileResult) -> list[tuple[str, float]]:
    """Every number of the design the passes derive (ratios, k, loads, counterweights,
    lumped centres and inertias, requirements, the balanced system's diagonal)."""
    dec = result.state.need_decoupling()
    out = [(f"ratio {d}", v) for d, v in sorted(dec.ratio_values.items())]
    out += [(f"k{i}", v) for i, v in enumerate(dec.k_values)]
    out += [(f"load{i}", v) for i, v in enumerate(dec.loads)]
    for c in dec.counterweights:
        out += [(f"cw {c.link} mass", c.mass)]
        out += [(f"cw {c.link} {a}", v) for a, v in zip("xyz", c.position, strict=True)]
    for link, com in sorted(dec.com.items()):
        out += [(f"com {link} {a}", v) for a, v in zip("xyz", com, strict=True)]
    for link, t in sorted(dec.lumped_inertia.items()):
        out += [
            (f"I {link} {f}", getattr(t, f)) for f in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
        ]
    out += [(f"req {r.symbol}", r.required) for r in dec.requirements]
    out += [(f"diag{i}", v) for i, v in enumerate(result.state.design.check.diagonal)]  # type: ignore[union-attr]
    return out


def _same_design(a: ArmCompileResult, b: ArmCompileResult) -> None:
    na, nb = _numbers(a), _numbers(b)
    assert [k for k, _ in na] == [k for k, _ in nb]
    scale = max(abs(v) for _, v in na)
    for (key, x), (_, y) in zip(na, nb, strict=True):
        assert math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-12 * scale), (key, x, y)


@pytest.mark.parametrize(
    ("name", "edit"),
    [
        (
            "serial_rrr_planar",
            ("dh: {a: 0.5 m, alpha: 0 deg, d: 0 m, theta: 0 deg}", "dh: {a: 0.5 m, theta: 30 deg}"),
        ),
        ("serial_rrr_planar", ("dh: {a: 0.4 m}", "dh: {a: 0.4 m, theta: -70 deg}")),
        ("serial_rrr_spatial", ("dh: {a: 0.4 m}", "dh: {a: 0.4 m, theta: 30 deg}")),
    ],
)
def test_theta_offset_is_a_reparametrisation(
    tmp_path: Path, name: str, edit: tuple[str, str]
) -> None:
    """A DH theta offset only moves the zero of the joint's coordinate: the conditions
    (for every q) and so the design are those of the shipped spec. It was refused with
    'conditions for v' = 0 cannot be met' (rationals of 58 digits worth 9e-17)."""
    shipped = _compile(REPO / "specs" / f"{name}.yaml")
    offset = _compile(_variant(tmp_path, name, edit))
    _same_design(shipped, offset)
    # the balanced arm is built with the offset (its links posed otherwise at q = 0)
    assert offset.balanced.bodies != shipped.balanced.bodies


def test_no_long_rationals_printed(tmp_path: Path) -> None:
    """The derivation and design.json of an arm with an irrational DH angle print its
    approximate coefficients as floats (they had integers of 58 digits), and an infeasible
    one's message has none either."""
    from compiler.emit.arm_design_json import render_arm_design
    from compiler.emit.arm_latex import render_arm_derivation

    edit = ("dh: {a: 0.5 m, alpha: 0 deg, d: 0 m, theta: 0 deg}", "dh: {a: 0.5 m, theta: 30 deg}")
    result = _compile(_variant(tmp_path, "serial_rrr_planar", edit))
    tex = render_arm_derivation(result)
    assert not re.search(r"\d{13,}", tex)
    assert not re.search(r"\d{13,}", render_arm_design(result))
    ratio = ("drive: {gear: disc6, ratio: solve}", "drive: {gear: disc6, ratio: -2}")
    with pytest.raises(DesignError) as err:
        _compile(_variant(tmp_path, "serial_rrr_planar", edit, ratio))
    assert not re.search(r"\d{10,}", str(err.value))


def _inertia_error(tmp_path: Path, ratio: str) -> str:
    """serial_rrr_planar with disc 7's gear ratio given: the constant coupling of joints 2
    and 3 then fixes link 3's J_z (Jz_3 = -Jz_6 - ratio Jz_7)."""
    edit = ("drive: {gear: disc6, ratio: solve}", f"drive: {{gear: disc6, ratio: {ratio}}}")
    with pytest.raises(DesignError) as err:
        _compile(_variant(tmp_path, "serial_rrr_planar", edit))
    (d,) = err.value.diagnostics
    assert d.field == "mechanism.links.link3.inertia"
    return d.message


def test_negative_solved_inertia_is_named(tmp_path: Path) -> None:
    """Ratio -2: J_z of link 3 would be -0.00736 kg m^2; the message named J_x (the first
    axis whose triangle inequality failed)."""
    msg = _inertia_error(tmp_path, "-2")
    assert "requires link3's own J_z = -0.00736 kg m^2" in msg
    assert "must be positive" in msg
    assert "J_x =" not in msg.split("(from")[0]


def test_solved_inertia_not_a_specified_one_is_reported(tmp_path: Path) -> None:
    """Ratio -2.5: J_z of link 3 = 0.00264 kg m^2 is positive, but then the specified
    J_y = 0.008 exceeds J_x + J_z; the message reported J_y as the requirement."""
    msg = _inertia_error(tmp_path, "-2.5")
    assert "requires link3's own J_z = 0.00264 kg m^2" in msg
    assert "the specified J_y = 0.008 kg m^2 exceeds J_x + J_z = 0.00364" in msg
    assert "requires link3's own J_y" not in msg


def test_unneeded_counterweight_is_reported(tmp_path: Path) -> None:
    """scara_rrp with 2 kg on link 1: g and M' do not constrain link 1's centre of mass, so
    the counterweight lands on it. It is kept as specified (the design stays the one the
    spec describes) and reported: a located warning, a note in design.json and in the
    derivation."""
    from compiler.emit.arm_design_json import render_arm_design
    from compiler.emit.arm_latex import render_arm_derivation

    edit = ("  counterweights:\n", "  counterweights:\n    link1: {mass: 2 kg}\n")
    with collecting_warnings() as warned:
        result = _compile(_variant(tmp_path, "scara_rrp", edit))
    (w,) = warned
    assert w.field == "balance.counterweights.link1"
    assert "not needed" in w.message and "remove balance.counterweights.link1" in w.message
    cws = {c.link: c for c in result.state.need_decoupling().counterweights}
    assert not cws["link1"].needed and cws["link2"].needed
    assert cws["link1"].position == pytest.approx((-0.2, 0.0, 0.0), abs=1e-15)
    doc = json.loads(render_arm_design(result))
    (entry,) = [
        c for c in doc["design"]["static_balancing"]["counterweights"] if c["link"] == "link1"
    ]
    assert entry["needed"] is False and "not needed" in entry["note"]
    tex = render_arm_derivation(result)
    assert "counterweight on link1 (not needed)" in tex
    assert "The counterweight on link1 is not needed" in tex


def test_needed_counterweights_give_no_warning() -> None:
    with collecting_warnings() as warned:
        result = _compile(REPO / "specs" / "scara_rrp.yaml")
    assert warned == []
    assert all(c.needed for c in result.state.need_decoupling().counterweights)
