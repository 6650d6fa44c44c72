"""Designs stand on their own numbers: `balance verify DIR` judges a compiled directory as
it is on disk, every joint state closed from the SDFormat files themselves."""

from __future__ import annotations

import hashlib
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from compiler.verify.closure import ClosureError, LoopClosure, read_constraints
from compiler.verify.file_check import FileModel, check_file, load_plant
from compiler.verify.plan import load_plan
from tests import shipped
from tests.test_cli import GENERATED, SPECS, balance, no_traceback

SHIPPED = [p.stem for p in SPECS]


def _tree_digest(directory: Path) -> dict[str, str]:
    """Every entry under `directory` (files, directories) with the SHA-256 of its bytes."""
    out = {}
    for p in sorted(directory.rglob("*")):
        rel = str(p.relative_to(directory))
        out[rel] = "dir" if p.is_dir() else hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def _compiled(tmp_path: Path, spec: str) -> Path:
    """A copy of specs/<spec>.yaml compiled in this session (tests/shipped.py), the test's
    own to edit (generated/ is never touched)."""
    return shipped.copy(spec, tmp_path / spec)


def _edit_mass(sdf: Path, link: str, factor: float) -> tuple[float, float]:
    text = sdf.read_text(encoding="utf-8")
    pattern = re.compile(rf'(<link name="{re.escape(link)}">.*?<mass>)([^<]+)(</mass>)', re.S)
    match = pattern.search(text)
    assert match is not None, link
    old = float(match.group(2))
    new = old * factor
    sdf.write_text(text[: match.start(2)] + repr(new) + text[match.end(2) :], encoding="utf-8")
    return old, new


# ---- (a) a hand-edited counterweight fails -------------------------------------------------
def test_a_counterweight_edited_by_ten_percent_fails_verify_dir(tmp_path: Path) -> None:
    model = _compiled(tmp_path, "fourbar_force")
    old, new = _edit_mass(model / "balanced.sdf", "crank__cw", 1.1)
    assert new == pytest.approx(1.1 * old)
    out = tmp_path / "report"
    proc = balance("verify", model, "--no-dynamic", "--json", "-o", out)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    no_traceback(proc)
    crit = {c["name"]: c for c in json.loads(proc.stdout)["specs"][0]["report"]["criteria"]}
    # judged on the file as it is: the force is no longer balanced ...
    assert crit["exact_force_ratio"]["passed"] is False
    assert crit["exact_force_ratio"]["value"] > 1e-3
    assert crit["random_momentum_ratio"]["passed"] is False
    # ... the geometry is still the compiler's, the masses are not: a defect of the file
    assert crit["closure_matches_kinematics"]["passed"] is True
    assert crit["drake_matches_kinematics"]["passed"] is False
    assert crit["loop_closure"]["passed"] is True
    text = balance("verify", model, "--no-dynamic", "--detail", "-o", out)
    assert text.returncode == 1
    assert re.search(r"^FAIL\s+exact_force_ratio", text.stdout, re.M), text.stdout
    assert "verdict: FAIL (" in text.stdout and "exact_force_ratio" in text.stdout


def test_an_unedited_directory_passes_verify_dir(tmp_path: Path) -> None:
    model = _compiled(tmp_path, "fourbar_force")
    proc = balance("verify", model, "--no-dynamic", "--json", "-o", tmp_path / "report")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    doc = json.loads(proc.stdout)["specs"][0]["report"]
    assert doc["passed"] is True
    assert doc["compiler"]["note"] == "recompiled from design.json's spec"
    assert (tmp_path / "report" / "verify_fourbar_force.json").is_file()


# ---- (b) Assur designs near a band edge: the same ratio from the file alone ----------------
@pytest.mark.parametrize("spec", ["fourbar_rrp", "fourbar_rrr"])
def test_assur_designs_reach_the_ratio_from_the_files_alone(spec: str) -> None:
    """Only the two SDFormat files and the drive in design.json: no compiler involved."""
    plan = load_plan(GENERATED / spec)
    checks = {}
    for m in ("original", "balanced"):
        checks[m] = check_file(FileModel(plan.sdf_text(m), plan.drive.joints), m, plan.drive)
    o, b = checks["original"], checks["balanced"]
    assert o.peak_force > 1e3 and o.peak_moment > 1e2
    assert b.peak_force / o.peak_force < 1e-9
    assert b.peak_moment / o.peak_moment < 1e-9  # 1.5e-9 with 12-digit files (fourbar_rrp)
    for c in checks.values():
        assert c.closed.residual < 1e-14 and c.assembly_residual < 1e-14


# ---- (c) verify DIR writes only its verdict into DIR ------------------------------------------
def test_verify_dir_writes_only_its_verdict_into_the_directory(tmp_path: Path) -> None:
    """With the dynamic check too: plant.py is compiled in memory (no __pycache__). The one
    change to DIR is the verdict derivation.tex shows on page 1 (verification.tex, .json,
    compiler/verify/verdict.py); every artifact and the manifest keep their bytes."""
    from compiler.output import VERIFY_FILES

    model = _compiled(tmp_path, "slider_crank_force")
    before = _tree_digest(model)
    proc = balance("verify", model, "-d", "-o", tmp_path / "report")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert re.search(r"^PASS\s+extrapolated_force_ratio", proc.stdout, re.M), proc.stdout
    after = _tree_digest(model)
    assert sorted(set(after) - set(before)) == sorted(VERIFY_FILES)
    assert {k: v for k, v in after.items() if k not in VERIFY_FILES} == before
    assert "PASS" in (model / "verification.tex").read_text(encoding="utf-8")
    assert json.loads((model / "verification.json").read_text(encoding="utf-8"))["passed"]


def test_the_report_may_not_go_into_the_verified_directory(tmp_path: Path) -> None:
    model = _compiled(tmp_path, "fourbar_force")
    before = _tree_digest(model)
    proc = balance("verify", model, "--no-dynamic", "-o", model / "report")
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "inside the verified directory" in proc.stderr
    assert _tree_digest(model) == before


def test_a_directory_that_is_not_compiled_is_a_located_error(tmp_path: Path) -> None:
    proc = balance("verify", tmp_path, "--no-dynamic", "-o", tmp_path / "report")
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    assert "design.json" in proc.stderr and "not a compiled directory" in proc.stderr
    assert not (tmp_path / "report").exists()


def test_a_model_file_that_does_not_parse_is_a_located_error(tmp_path: Path) -> None:
    model = _compiled(tmp_path, "fourbar_force")
    sdf = model / "balanced.sdf"
    sdf.write_text(sdf.read_text(encoding="utf-8").replace("<mass>", "<mas>", 1), "utf-8")
    proc = balance("verify", model, "--no-dynamic", "-o", tmp_path / "report")
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    assert f"{sdf}:1:1: cannot load the model" in proc.stderr


# ---- (d) verify SPEC: one path, all shipped specs ------------------------------------------
def test_verify_spec_passes_every_shipped_spec(tmp_path: Path) -> None:
    proc = balance("verify", *SPECS, "--no-dynamic", cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for name in SHIPPED:
        model = tmp_path / "build" / "verify" / name / "model"
        assert (model / "design.json").is_file()  # what verify read, as compile writes it
        assert (model / "balanced.sdf").read_bytes() == (
            GENERATED / name / "balanced.sdf"
        ).read_bytes()
    lines = proc.stdout.splitlines()  # one line per spec
    assert len(lines) == len(SHIPPED) and all(": PASS " in line for line in lines), proc.stdout


# ---- claims --------------------------------------------------------------------------------
def test_the_any_motion_moment_claim_is_checked_at_random_states(tmp_path: Path) -> None:
    """The RRR design is moment balanced at constant speed only (H = c * speed): claimed
    for any motion, its random-state angular momentum fails; as shipped it is not judged."""
    model = _compiled(tmp_path, "fourbar_rrr")
    shipped = balance("verify", model, "--no-dynamic", "--json", "-o", tmp_path / "a")
    assert shipped.returncode == 0, shipped.stdout + shipped.stderr
    names = {c["name"] for c in json.loads(shipped.stdout)["specs"][0]["report"]["criteria"]}
    assert {"exact_moment_ratio", "random_force_ratio"} <= names
    assert "random_angular_momentum_ratio" not in names
    doc = json.loads((model / "design.json").read_text(encoding="utf-8"))
    doc["design"]["claims"].append("shaking_moment_any_motion")
    (model / "design.json").write_text(json.dumps(doc), encoding="utf-8")
    proc = balance("verify", model, "--no-dynamic", "--json", "-o", tmp_path / "b")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    crit = {c["name"]: c for c in json.loads(proc.stdout)["specs"][0]["report"]["criteria"]}
    assert crit["random_angular_momentum_ratio"]["passed"] is False
    assert crit["random_angular_momentum_ratio"]["value"] > 0.1
    assert crit["exact_moment_ratio"]["passed"] is True  # at constant speed it holds


# ---- the closure itself --------------------------------------------------------------------
def _fd_check(lc: LoopClosure, q_in: np.ndarray, v_in: np.ndarray, h: float) -> None:
    """Velocities and accelerations from the Jacobians against central differences of
    the closed positions and velocities along q_in(t) = q_in + v_in t + a t^2 / 2."""
    a_in = 0.3 * v_in
    t = np.array([-h, 0.0, h])
    qs = q_in[None] + v_in[None] * t[:, None] + 0.5 * a_in[None] * t[:, None] ** 2
    vs = v_in[None] + a_in[None] * t[:, None]
    closed = lc.close(qs, vs, np.repeat(a_in[None], 3, axis=0))
    v_fd = (closed.q[2] - closed.q[0]) / (2 * h)
    a_fd = (closed.v[2] - closed.v[0]) / (2 * h)
    scale_v = float(np.max(np.abs(closed.v[1])))
    scale_a = float(np.max(np.abs(closed.vdot[1])))
    assert np.max(np.abs(v_fd - closed.v[1])) < 1e-6 * scale_v
    assert np.max(np.abs(a_fd - closed.vdot[1])) < 1e-5 * scale_a
    assert closed.residual < 1e-14


def test_a_prismatic_input_drives_the_slider_crank_from_its_slider() -> None:
    """The emitted slider-crank, with the slider's joint as the input instead of the crank."""
    text = (GENERATED / "slider_crank_force" / "balanced.sdf").read_text(encoding="utf-8")
    plant, instance = load_plant(text)
    prismatic = [
        plant.get_joint(i).name()
        for i in plant.GetJointIndices()
        if plant.get_joint(i).type_name() == "prismatic"
    ]
    assert len(prismatic) == 1
    lc = LoopClosure(plant, instance, text, prismatic)
    start = lc.walk(np.zeros(plant.num_positions()), np.array([-0.01]))
    q0 = start[lc.inputs]
    _fd_check(lc, q0, np.array([0.5]), 1e-5)


FIVE_BAR = """<?xml version="1.0"?>
<sdf version="1.9" xmlns:drake="http://drake.mit.edu">
  <model name="five_bar">
    <link name="ground"/>
{links}
    <joint name="weld" type="fixed"><parent>world</parent><child>ground</child></joint>
{joints}
    <drake:ball_constraint>
      <drake:ball_constraint_body_A>c1</drake:ball_constraint_body_A>
      <drake:ball_constraint_p_AP>{l2} 0 0</drake:ball_constraint_p_AP>
      <drake:ball_constraint_body_B>c2</drake:ball_constraint_body_B>
      <drake:ball_constraint_p_BQ>{l2} 0 0</drake:ball_constraint_p_BQ>
    </drake:ball_constraint>
  </model>
</sdf>
"""


def _inertia(i: float) -> str:
    diag = "".join(f"<{a}>{i!r}</{a}>" for a in ("ixx", "iyy", "izz"))
    return f"<inertia>{diag}<ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia>"


def _five_bar() -> str:
    """Two cranks (0.1 m) on ground pivots 0.4 m apart, two couplers meeting at (0.2, 0.3)."""
    inertia = _inertia(1e-3)
    tip = np.array([0.2, 0.3])
    poses = {
        "k1": (0.0, 0.0, math.pi / 2),
        "k2": (0.4, 0.0, math.pi / 2),
        "c1": (0.0, 0.1, math.atan2(*(tip - [0.0, 0.1])[::-1])),
        "c2": (0.4, 0.1, math.atan2(*(tip - [0.4, 0.1])[::-1])),
    }
    links = "\n".join(
        f'    <link name="{n}"><pose>{x!r} {y!r} 0 0 0 {yaw!r}</pose><inertial>'
        f"<pose>0.05 0 0 0 0 0</pose><mass>1</mass>{inertia}</inertial></link>"
        for n, (x, y, yaw) in poses.items()
    )
    joints = []
    for name, parent, child, effort in (
        ("j1", "ground", "k1", 1),
        ("j2", "ground", "k2", 1),
        ("j3", "k1", "c1", 0),
        ("j4", "k2", "c2", 0),
    ):
        joints.append(
            f'    <joint name="{name}" type="revolute"><parent>{parent}</parent>'
            f"<child>{child}</child><axis><xyz>0 0 1</xyz><limit><effort>{effort}</effort>"
            "</limit></axis></joint>"
        )
    l2 = math.hypot(*(tip - [0.0, 0.1]))
    assert l2 == math.hypot(*(tip - [0.4, 0.1]))
    return FIVE_BAR.format(links=links, joints="\n".join(joints), l2=repr(l2))


def test_two_inputs_close_a_five_bar() -> None:
    text = _five_bar()
    (ball,), mimics = read_constraints(text)
    assert ball.body_a == "c1" and not mimics
    plant, instance = load_plant(text)
    lc = LoopClosure(plant, instance, text, ["j1", "j2"])
    assert lc.assembly_residual() < 1e-15
    _fd_check(lc, np.array([0.2, -0.1]), np.array([3.0, -5.0]), 1e-5)
    with pytest.raises(ClosureError):  # the cranks pulled apart: no assembly
        lc.walk(np.zeros(plant.num_positions()), np.array([math.pi / 2, -math.pi / 2]))


MIMIC = """<?xml version="1.0"?>
<sdf version="1.9" xmlns:drake="http://drake.mit.edu">
  <model name="gear">
    <link name="ground"/>
    <link name="a"><inertial><mass>1</mass>{i}</inertial></link>
    <link name="b"><pose>0.5 0 0 0 0 0</pose><inertial><mass>1</mass>{i}</inertial></link>
    <joint name="w" type="fixed"><parent>world</parent><child>ground</child></joint>
    <joint name="ja" type="revolute"><parent>ground</parent><child>a</child>
      <axis><xyz>0 0 1</xyz><limit><effort>1</effort></limit></axis></joint>
    <joint name="jb" type="revolute"><parent>ground</parent><child>b</child>
      <drake:mimic joint="ja" multiplier="-2.5" offset="0.125"/>
      <axis><xyz>0 0 1</xyz><limit><effort>0</effort></limit></axis></joint>
  </model>
</sdf>
"""


def test_a_mimic_gear_coupling_is_closed_from_the_file() -> None:
    inertia = _inertia(1.0)
    text = MIMIC.format(i=inertia)
    balls, (mimic,) = read_constraints(text)
    assert not balls and (mimic.joint, mimic.leader) == ("jb", "ja")
    assert (mimic.multiplier, mimic.offset) == (-2.5, 0.125)
    plant, instance = load_plant(text)
    lc = LoopClosure(plant, instance, text, ["ja"])
    n = 5
    q_in = np.linspace(0.0, 1.0, n)[:, None]
    closed = lc.close(q_in, np.full((n, 1), 2.0), np.full((n, 1), -1.0))
    jb = plant.GetJointByName("jb", instance).position_start()
    assert np.allclose(closed.q[:, jb], -2.5 * q_in[:, 0] + 0.125, rtol=0, atol=1e-15)
    assert np.allclose(closed.v[:, jb], -5.0, rtol=0, atol=1e-15)
    assert np.allclose(closed.vdot[:, jb], 2.5, rtol=0, atol=1e-15)


def test_the_exact_check_from_the_file_closes_in_few_iterations() -> None:
    """360 samples closed, differentiated and projected, the loops closed in at most three
    Newton iterations (the time it takes: benchmarks/run.py verify)."""
    plan = load_plan(GENERATED / "fourbar_rrr")
    fm = FileModel(plan.sdf_text("balanced"), plan.drive.joints)
    chk = check_file(fm, "balanced", plan.drive)
    assert plan.drive.samples == 360
    assert 1 <= chk.closed.iterations <= 3


@pytest.mark.parametrize("case", ["ground_crank", "middle_geared"])
def test_geared_discs_close_from_the_file(case: str) -> None:
    """The emitter's drake:mimic couplings (discs geared to a joint, a cut moved off a
    geared joint, a tree reversed through it) closed from the SDFormat reproduce the
    kinematics engine's joint states, rates and accelerations over a turn."""
    from compiler.emit.sdf import render_sdf
    from compiler.kinematics import solve
    from compiler.passes.structure import joint_states
    from tests.test_lowering import DRIVES, geared_fourbar

    m = geared_fourbar(DRIVES[case])
    text = render_sdf(m, "geared")
    balls, mimics = read_constraints(text)
    assert len(mimics) == len(m.counter_rotations) and len(balls) == 1
    plant, instance = load_plant(text)
    lc = LoopClosure(plant, instance, text, [m.input.joint])
    n = 90
    q_in = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    speed = m.input.speed
    closed = lc.close(q_in[:, None], np.full((n, 1), speed), np.zeros((n, 1)))
    states = joint_states(m, solve(m, m.input.angle0 + q_in))
    assert len(states) == plant.num_positions()
    for name, st in states.items():
        i = plant.GetJointByName(name, instance).position_start()
        dq = np.angle(np.exp(1j * (closed.q[:, i] - st.q)))
        assert np.max(np.abs(dq)) < 1e-12, name
        assert np.max(np.abs(closed.v[:, i] - st.v)) < 1e-12 * abs(speed), name
        assert np.max(np.abs(closed.vdot[:, i] - st.vdot)) < 1e-11 * speed**2, name


def test_a_loop_that_cannot_close_fails_naming_the_file(tmp_path: Path) -> None:
    """A coupler stretched to 0.81 m (longer than the other three links together): the
    file does not assemble anywhere, a failed verification (exit 1), not a traceback."""
    model = _compiled(tmp_path, "fourbar_force")
    sdf = model / "balanced.sdf"
    old = "<drake:ball_constraint_p_AP>0.27 0 0</drake:ball_constraint_p_AP>"
    text = sdf.read_text(encoding="utf-8")
    assert text.count(old) == 1
    sdf.write_text(text.replace(old, old.replace("0.27", "0.81")), encoding="utf-8")
    proc = balance("verify", model, "--no-dynamic", "-o", tmp_path / "report")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    no_traceback(proc)
    assert f"FAIL: {sdf}: along the drive: the loops do not close" in proc.stderr


def test_a_recorded_spec_that_does_not_compile_fails_the_compiler_criteria(
    tmp_path: Path,
) -> None:
    """The files are still judged (and balanced); the comparison with the compiler cannot
    be made, and says why."""
    model = _compiled(tmp_path, "fourbar_force")
    doc = json.loads((model / "design.json").read_text(encoding="utf-8"))
    doc["spec"]["inputs"]["mechanism"]["bodies"]["crank"]["mass"] = -1.0
    (model / "design.json").write_text(json.dumps(doc), encoding="utf-8")
    proc = balance("verify", model, "--no-dynamic", "--json", "-o", tmp_path / "report")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    crit = {c["name"]: c for c in json.loads(proc.stdout)["specs"][0]["report"]["criteria"]}
    for name in ("drake_matches_kinematics", "closure_matches_kinematics"):
        assert crit[name]["passed"] is False
        assert "does not compile" in crit[name]["meaning"]
        assert "must be > 0" in crit[name]["meaning"]
    assert crit["exact_force_ratio"]["passed"] is True
    assert crit["random_force_ratio"]["passed"] is True
