"""Serial arms as bodies and joints (issue 16, item 1): a link is a body with a pose and the
joint (axis, point, parent) that moves it; a DH row is spec-layer sugar for exactly that
(compiler/spec/sugar/dh.py), printed by `balance check --expanded`. Both forms load to the
same IR and give the same design."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
import yaml

from compiler.emit.arm_design_json import arm_document
from compiler.errors import SpecError
from compiler.ir.arm_config import LoadedArmSpec
from compiler.pipeline import ArmCompileResult, compile_spec
from compiler.spec.loader import load_spec

REPO = Path(__file__).resolve().parents[1]
ARMS = ("serial_rrr_planar", "serial_rrr_spatial", "serial_rrrr_planar", "scara_rrp")


def _load(path: Path) -> LoadedArmSpec:
    spec = load_spec(str(path))
    assert isinstance(spec, LoadedArmSpec)
    return spec


def _design_numbers(result: ArmCompileResult) -> list[tuple[str, float]]:
    """Every number of design.json's `design` and `verification` (the spec's own inputs,
    which differ between the forms by construction, left out)."""
    doc = arm_document(result)
    out: list[tuple[str, float]] = []

    def walk(path: str, v: Any) -> None:
        if isinstance(v, bool) or v is None or isinstance(v, str):
            return
        if isinstance(v, int | float):
            out.append((path, float(v)))
        elif isinstance(v, dict):
            for k, x in v.items():
                walk(f"{path}.{k}", x)
        else:
            for i, x in enumerate(v):
                walk(f"{path}[{i}]", x)

    walk("design", doc["design"])
    walk("verification", doc["verification"])
    return out


def _same_numbers(a: ArmCompileResult, b: ArmCompileResult) -> int:
    na, nb = _design_numbers(a), _design_numbers(b)
    assert [k for k, _ in na] == [k for k, _ in nb]
    for (key, x), (_, y) in zip(na, nb, strict=True):
        assert math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-300), (key, x, y)
    return len(na)


def _expanded_text(name: str) -> str:
    from compiler.spec.sugar.emit import expand_file  # `balance check --expanded`'s text

    return expand_file(str(REPO / "specs" / f"{name}.yaml"))


@pytest.mark.parametrize("name", ARMS)
def test_expanded_arm_is_the_same_ir_and_design(tmp_path: Path, name: str) -> None:
    """`balance check --expanded` writes the DH rows out as poses and joints; that spec has
    no `dh:` row left, loads to the same IR and gives the same design.json numbers."""
    text = _expanded_text(name)
    data = yaml.safe_load(text)
    links = data["mechanism"]["links"]
    assert all("dh" not in lk and "pose" in lk and "axis" in lk["joint"] for lk in links.values())
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    dh, bodies = _load(REPO / "specs" / f"{name}.yaml"), _load(path)
    # the same IR (the DH rows are kept only for printing; the file names differ)
    assert replace(bodies.arm, source_file=dh.arm.source_file) == dh.arm
    assert all(lk.dh is None for lk in bodies.arm.links)
    assert all(lk.dh is not None for lk in dh.arm.links)
    count = _same_numbers(compile_spec(dh), compile_spec(bodies))
    assert count > 20


PLANAR_BODIES = """\
spec_version: 1
name: serial_rrr_planar
description: the planar RRR arm written as bodies and joints
mechanism:
  kind: serial-arm
  gravity: [0, -9.81, 0]
  links:
    link1:
      joint: {name: joint1, type: revolute, effort_limit: 2000, at: [0, 0, 0], axis: [0, 0, 1]}
      pose: {position: [0.5 m, 0, 0]}
      mass: 3 kg
      com: [-250 mm, 0, 0]
      inertia: {Jx: 0.005 kg m^2, Jy: 0.07 kg m^2, Jz: 0.07 kg m^2}
    link2:
      joint: {name: joint2, type: revolute, effort_limit: 2000, parent: link1,
              at: [0.5 m, 0, 0], axis: [0, 0, 1]}
      pose: {position: [0.9 m, 0, 0], rpy: [0 deg, 0 deg, 0 deg]}
      mass: 2 kg
      com: [-200 mm, 0, 0]
      inertia: {Jx: 0.003 kg m^2, Jy: 0.03 kg m^2, Jz: 0.03 kg m^2}
    link3:
      joint: {name: joint3, type: revolute, effort_limit: 2000, at: [0.9 m, 0, 0],
              axis: [0, 0, 2]}
      pose: {position: [1.2 m, 0, 0]}
      mass: 1 kg
      com: [-150 mm, 0, 0]
      inertia: {Jx: 0.001 kg m^2, Jy: 0.008 kg m^2, Jz: 0.008 kg m^2}
"""


def _planar_bodies(tmp_path: Path, old: str = "", new: str = "") -> Path:
    shipped = yaml.safe_load((REPO / "specs" / "serial_rrr_planar.yaml").read_text())
    text = PLANAR_BODIES.replace(old, new) if old else PLANAR_BODIES
    data = yaml.safe_load(text)
    for key in ("discs",):
        data["mechanism"][key] = shipped["mechanism"][key]
    data["balance"], data["verify"] = shipped["balance"], shipped["verify"]
    path = tmp_path / "serial_rrr_planar.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_hand_written_bodies_match_the_dh_table(tmp_path: Path) -> None:
    """The planar arm as a designer would write it without DH: the same IR as the DH
    table (0.4 + 0.5 m is 0.9 m to the last bit here), the same design."""
    dh = _load(REPO / "specs" / "serial_rrr_planar.yaml")
    bodies = _load(_planar_bodies(tmp_path))
    assert replace(bodies.arm, source_file=dh.arm.source_file) == dh.arm
    posed = compile_spec(bodies)
    _same_numbers(compile_spec(dh), posed)
    from compiler.emit.arm_latex import render_arm_derivation

    tex = render_arm_derivation(posed)  # the arm as given: bodies and joints, no DH table
    assert "Links as bodies and joints" in tex and "Denavit" not in tex
    assert "2 & link2 & $0.9, 0, 0$ & $0, 0, 0$ & joint2 (revolute) & $0, 0, 1$; $0.5, 0, 0$" in tex


@pytest.mark.parametrize(
    ("old", "new", "field", "words"),
    [
        ("parent: link1,", "parent: link3,", "mechanism.links.link2.joint.parent", "must be"),
        ("axis: [0, 0, 2]", "axis: [0, 0, 0]", "mechanism.links.link3.joint.axis", "zero"),
        (", at: [0, 0, 0], axis: [0, 0, 1]}", "}", "mechanism.links.link1.joint", "joint.axis"),
        (
            "pose: {position: [0.5 m, 0, 0]}",
            "pose: {position: [0.5 m, 0, 0]}\n      dh: {a: 0.5 m}",
            "mechanism.links.link1",
            "exactly one of dh or pose",
        ),
    ],
)
def test_bad_bodies_are_located(tmp_path: Path, old: str, new: str, field: str, words: str) -> None:
    assert old in PLANAR_BODIES
    with pytest.raises(SpecError) as err:
        load_spec(str(_planar_bodies(tmp_path, old, new)))
    found = [d for d in err.value.diagnostics if d.field.startswith(field)]
    assert found, [d.field for d in err.value.diagnostics]
    assert words in found[0].message


def test_dh_row_with_a_joint_axis_is_refused(tmp_path: Path) -> None:
    text = (REPO / "specs" / "serial_rrr_planar.yaml").read_text()
    old = "joint: {name: joint3, type: revolute, effort_limit: 2000}"
    assert old in text
    path = tmp_path / "serial_rrr_planar.yaml"
    path.write_text(text.replace(old, old[:-1] + ", axis: [0, 0, 1]}"))
    with pytest.raises(SpecError) as err:
        load_spec(str(path))
    (d,) = err.value.diagnostics
    assert d.field.startswith("mechanism.links.link3")
    assert "a DH row fixes the joint's axis" in d.message


def test_check_expanded_command_line(tmp_path: Path) -> None:
    """`balance check --expanded` prints YAML (exit 0) that loads as a spec, and writes
    nothing."""
    before = sorted(p.name for p in tmp_path.iterdir())
    proc = subprocess.run(
        [sys.executable, "-m", "compiler.cli", "check", "--expanded", "specs/scara_rrp.yaml"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(
        "# specs/scara_rrp.yaml, expanded by `balance check --expanded` (3 DH rows written "
        "out as bodies and joints).\n"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    data = yaml.safe_load(proc.stdout)
    assert data["mechanism"]["links"]["link3"]["joint"]["axis"] == [0.0, 0.0, 1.0]
    path = tmp_path / "scara_rrp.yaml"
    path.write_text(proc.stdout)
    link3 = _load(path).arm.links[2]
    assert link3.kind == "prismatic" and link3.dh is None
    assert link3.position == pytest.approx((0.4, 0.0, 0.2), abs=1e-15)


def test_link_frame_that_is_not_a_dh_frame(tmp_path: Path) -> None:
    """Link 2's frame turned 90 deg about z (its x axis across the link), its centre of
    mass and inertias given in that frame: the same arm, so the same ratios, k_i and
    counterweight (at the same world point), and Drake finds it decoupled."""
    from compiler.verify.arm_check import read_design
    from compiler.verify.arm_report import verify_arm_directory

    old = (
        "      pose: {position: [0.9 m, 0, 0], rpy: [0 deg, 0 deg, 0 deg]}\n      mass: 2 kg\n"
        "      com: [-200 mm, 0, 0]\n"
        "      inertia: {Jx: 0.003 kg m^2, Jy: 0.03 kg m^2, Jz: 0.03 kg m^2}"
    )
    new = (
        "      pose: {position: [0.9 m, 0, 0], rpy: [0 deg, 0 deg, 90 deg]}\n      mass: 2 kg\n"
        "      com: [0, 200 mm, 0]\n"
        "      inertia: {Jx: 0.03 kg m^2, Jy: 0.003 kg m^2, Jz: 0.03 kg m^2}"
    )
    assert old in PLANAR_BODIES
    path = _planar_bodies(tmp_path, old, new)
    turned = compile_spec(_load(path))
    dh = compile_spec(_load(REPO / "specs" / "serial_rrr_planar.yaml"))
    a, b = turned.state.need_decoupling(), dh.state.need_decoupling()
    for x, y in zip(
        (*a.ratio_values.values(), *a.k_values),
        (*b.ratio_values.values(), *b.k_values),
        strict=True,
    ):
        assert math.isclose(x, y, rel_tol=1e-12)
    cw = {c.link: c.position for c in a.counterweights}["link2"]
    assert cw == pytest.approx((0.0, 1.22, 0.0), abs=1e-12)  # world (-1.22, 0) from the frame
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "compiler.cli", "compile", str(path), "-o", str(out), "--no-cache"],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    doc = read_design(out)
    assert doc is not None
    report = verify_arm_directory(out, tmp_path / "verify", doc, dynamic=False)
    assert report.passed, report.table()
