"""Drake checks of the emitted models: SDFormat loading, exact momentum, SAP simulation.

Counterweights are computed here from the conditions of the paper (not by the synthesis
pass), so these tests check the emitters and the verifier on their own.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from compiler.emit.plant import render_plant
from compiler.emit.sdf import render_sdf
from compiler.ir.mechanism import Mechanism
from compiler.kinematics import solve
from compiler.model.dynamics import inertial
from compiler.passes.structure import joint_states, spanning_tree
from compiler.verify.dynamic import check_dynamic
from compiler.verify.momentum import check_momentum, load_plant
from compiler.verify.report import ensure_artifacts, verify
from tests import shipped
from tests.builders import (  # re-exported: other test files import them from here
    balanced_fourbar,
    balanced_slider_crank,
    compile_result,
    fourbar,
    slider_crank,
)
from tests.clirun import under_seeds

REPO = Path(__file__).resolve().parents[1]
SPEC_NAMES = sorted(p.stem for p in (REPO / "specs").glob("*.yaml"))
# the linkages (serial arms have their own plant.py and checks: tests/test_arms_end_to_end.py)
LINKAGE_NAMES = [
    n for n in SPEC_NAMES if "kind: planar-linkage" in (REPO / "specs" / f"{n}.yaml").read_text()
]


BUILDERS: dict[str, Callable[[], tuple[Mechanism, Mechanism]]] = {
    "fourbar": balanced_fourbar,
    "slider_crank": balanced_slider_crank,
}


def _turn(m: Mechanism, n: int = 360) -> np.ndarray:
    return m.input.angle0 + np.linspace(0, 2 * math.pi, n, endpoint=False)


@pytest.mark.parametrize("build", BUILDERS.values(), ids=BUILDERS.keys())
def test_test_counterweights_balance_the_force(build) -> None:  # type: ignore[no-untyped-def]
    original, balanced = build()
    f0 = np.abs(inertial(original, solve(original, _turn(original))).force).max()
    f1 = np.abs(inertial(balanced, solve(balanced, _turn(balanced))).force).max()
    assert f1 / f0 < 1e-14
    if build is balanced_fourbar:
        assert balanced.body("crank").counterweights[0].mass == pytest.approx(2.0)  # paper


@pytest.mark.parametrize("build", BUILDERS.values(), ids=BUILDERS.keys())
@pytest.mark.parametrize("which", [0, 1], ids=["original", "balanced"])
def test_sdf_loads_under_strict_parsing(build, which) -> None:  # type: ignore[no-untyped-def]
    mech = build()[which]
    plant, instance = load_plant(render_sdf(mech, "m"), time_step=1e-4)
    tree = spanning_tree(mech)
    assert plant.num_positions() == len(tree)
    assert plant.num_constraints() == len(mech.cut_joints)
    assert plant.num_actuators() == 1
    actuator = plant.get_joint_actuator(plant.GetJointActuatorIndices(instance)[0])
    assert actuator.joint().name() == mech.input.joint
    assert actuator.effort_limit() > 0
    assert len(mech.counterweights) == (2 if which else 0)
    for cw in mech.counterweights:
        body = plant.GetBodyByName(f"{cw.body}__cw", instance)
        assert body.default_mass() == pytest.approx(cw.mass, rel=1e-11)


@pytest.mark.parametrize("build", BUILDERS.values(), ids=BUILDERS.keys())
def test_zero_joint_positions_are_the_assembled_configuration(build) -> None:  # type: ignore[no-untyped-def]
    _, mech = build()
    plant, instance = load_plant(render_sdf(mech, "m"))
    ctx = plant.CreateDefaultContext()
    assert not plant.GetPositions(ctx).any()
    motion0 = solve(mech, mech.input.angle0)
    states = joint_states(mech, motion0)
    assert states and all(abs(s.q[0]) < 1e-15 for s in states.values())
    world = plant.world_frame()
    for j in map(mech.joint, mech.cut_joints):  # the ball constraints hold at q = 0
        pa, pb = mech.body(j.body_a).point(j.point_a), mech.body(j.body_b).point(j.point_b)
        fa = plant.GetBodyByName(j.body_a, instance).body_frame()
        fb = plant.GetBodyByName(j.body_b, instance).body_frame()
        wa = plant.CalcPointsPositions(ctx, fa, np.array([[pa[0]], [pa[1]], [0.0]]), world)
        wb = plant.CalcPointsPositions(ctx, fb, np.array([[pb[0]], [pb[1]], [0.0]]), world)
        assert np.linalg.norm(wa - wb) < 1e-15
    # The SDFormat numbers are the compiler's doubles (the `num` and `pos` filters): what
    # is left is the round-off of Drake's pose composition.
    for b in mech.moving_bodies:
        x = plant.GetBodyByName(b.name, instance).EvalPoseInWorld(ctx)
        bm = motion0[b.name]
        assert abs(complex(*x.translation()[:2]) - bm.origin[0]) < 1e-15
        yaw = math.atan2(x.rotation().matrix()[1, 0], x.rotation().matrix()[0, 0])
        assert abs(np.angle(np.exp(1j * (yaw - bm.angle[0])))) < 1e-15


@pytest.mark.parametrize("build", BUILDERS.values(), ids=BUILDERS.keys())
def test_exact_check_matches_kinematics_and_balances(build) -> None:  # type: ignore[no-untyped-def]
    original, balanced = build()
    o = check_momentum(original, samples=180, model="original")
    b = check_momentum(balanced, samples=180, model="balanced")
    for chk in (o, b):
        assert chk.momentum_difference < 1e-11 * chk.momentum_scale
        assert chk.angular_momentum_difference < 1e-11 * chk.angular_momentum_scale
        assert chk.force_difference < 1e-10 * o.peak_force
        assert chk.pose_difference < 1e-12 and chk.loop_gap < 1e-12
    ref = inertial(original, solve(original, o.theta))
    assert np.allclose(
        o.force[:, 0] + 1j * o.force[:, 1], ref.force, rtol=0, atol=1e-9 * o.peak_force
    )
    assert np.allclose(o.moment, ref.moment, rtol=0, atol=1e-9 * o.peak_moment)
    assert b.peak_force / o.peak_force < 1e-9
    assert b.peak_moment > 0.1 * o.peak_moment  # counterweights do not balance the moment


def test_wrong_counterweight_fails_the_exact_criterion(tmp_path: Path) -> None:
    original, balanced = balanced_fourbar(scale=1.1)
    report = verify(compile_result(original, balanced), tmp_path, dynamic=False)
    crit = {c.name: c for c in report.criteria}
    assert not crit["exact_force_ratio"].passed
    assert crit["exact_force_ratio"].value > 1e-3
    assert crit["drake_matches_kinematics"].passed  # the model is right, the design is not
    assert not report.passed
    assert "FAIL  exact_force_ratio" in report.table()


@pytest.fixture(scope="module")
def fourbar_report(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    out = tmp_path_factory.mktemp("verify_fourbar")
    return verify(compile_result(*balanced_fourbar()), out), out


def test_verify_fourbar_passes_with_dynamic_check(fourbar_report) -> None:  # type: ignore[no-untyped-def]
    report, out = fourbar_report
    assert report.passed, report.table()
    assert report.force_ratio < 1e-9
    dyn = report.dynamic
    assert dyn is not None
    assert dyn.force_ratio < 2e-2
    # SAP's regularised constraints: the residual is first order in the time step.
    assert dyn.force_ratio_half < dyn.force_ratio
    assert 1.6 < dyn.convergence < 2.5
    assert dyn.run("original").peak_force > 1e3
    for m in ("original", "balanced"):
        diff = report.torque_difference(m)
        assert diff is not None and diff < 0.05
    assert report.files == (
        "verify_fourbar.csv",
        "verify_fourbar.png",
        "verify_fourbar.json",
    )
    for name in report.files:
        assert (out / name).is_file()
    # the JSON written is the report's own document
    assert (out / "verify_fourbar.json").read_text(encoding="utf-8") == report.to_json()
    assert list(json.loads(report.to_json()))[:4] == [
        "name",
        "strategy",
        "claims",
        "passed",
    ]


def test_exact_check_of_each_model_is_recorded(fourbar_report) -> None:  # type: ignore[no-untyped-def]
    """Each model's exact check, with the time it took (the figure: benchmarks/run.py
    verify; a time is no assertion on a shared machine)."""
    report, _ = fourbar_report
    assert set(report.exact) == {"original", "balanced"}
    for m in ("original", "balanced"):
        assert report.exact[m].seconds > 0.0


def test_dynamic_check_of_the_slider_crank(tmp_path: Path) -> None:
    result = compile_result(*balanced_slider_crank())
    ensure_artifacts(result, tmp_path)
    dyn = check_dynamic(tmp_path, dt=2e-4)
    assert dyn.force_ratio < 2e-2
    assert 1.6 < dyn.convergence < 2.5


def test_plant_script_runs_standalone(tmp_path: Path) -> None:
    """`python plant.py` needs only pydrake, numpy and matplotlib (no compiler on the path)."""
    result = compile_result(*balanced_slider_crank())
    ensure_artifacts(result, tmp_path)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["MPLBACKEND"] = "Agg"
    proc = subprocess.run(
        [sys.executable, "-I", "plant.py", "--dt", "4e-4", "--out", "sim"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    for name in ("shaking_original.csv", "shaking_balanced.csv", "shaking.png"):
        assert (tmp_path / "sim" / name).is_file()
    header = (tmp_path / "sim" / "shaking_balanced.csv").read_text().splitlines()[0]
    assert header == "t_s,crank_angle_rad,fx_N,fy_N,mz_Nm,torque_Nm"


@pytest.mark.parametrize("build", BUILDERS.values(), ids=BUILDERS.keys())
def test_generated_plant_script_passes_ruff(build, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "plant.py"
    path.write_text(render_plant(compile_result(*build())), encoding="utf-8")
    ruff = [sys.executable, "-m", "ruff"]
    cfg = ["--config", str(REPO / "pyproject.toml"), "--no-cache"]
    for args in (["check", *cfg, str(path)], ["format", "--check", *cfg, str(path)]):
        proc = subprocess.run([*ruff, *args], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout + proc.stderr


# What each hash seed's fresh interpreter renders: the balanced SDFormat and plant.py of
# each builder, and the SDFormat of the same models renamed.
RENDER = """
import json, sys
from dataclasses import replace
from compiler.emit.plant import render_plant
from compiler.emit.sdf import render_sdf
from tests.builders import balanced_fourbar, balanced_slider_crank, compile_result
out = {}
for key, build in (("fourbar", balanced_fourbar), ("slider_crank", balanced_slider_crank)):
    original, balanced = build()
    other = compile_result(replace(original, name="renamed"), replace(balanced, name="x"))
    out[key] = {
        "sdf": render_sdf(balanced, "balanced"),
        "plant": render_plant(compile_result(original, balanced)),
        "renamed_sdf": render_sdf(other.balanced, "balanced"),
    }
sys.stdout.write(json.dumps(out))
"""


@pytest.fixture(scope="module")
def renders_by_seed() -> dict[str, dict[str, dict[str, str]]]:
    """RENDER run in two fresh interpreters at once, under different PYTHONHASHSEED."""
    return {seed: json.loads(text) for seed, text in under_seeds(RENDER, ("0", "4242")).items()}


@pytest.mark.parametrize("build", BUILDERS.values(), ids=BUILDERS.keys())
def test_rendering_is_deterministic(build, renders_by_seed) -> None:  # type: ignore[no-untyped-def]
    """The same bytes from interpreters under other hash seeds and from this one; the
    models' names do not reach the SDFormat of a model named by the caller."""
    key = next(k for k, b in BUILDERS.items() if b is build)
    original, balanced = build()
    here = {
        "sdf": render_sdf(balanced, "balanced"),
        "plant": render_plant(compile_result(original, balanced)),
    }
    a, b = renders_by_seed["0"][key], renders_by_seed["4242"][key]
    for part in ("sdf", "plant"):
        assert a[part] == b[part] == here[part], (key, part)
    assert a["renamed_sdf"] == b["renamed_sdf"] == here["sdf"]


def test_verify_modules_do_not_import_pydrake() -> None:
    """`balance compile` must never import pydrake: only running a check does."""
    code = (
        "import sys\n"
        "import compiler.emit.sdf, compiler.emit.plant\n"
        "import compiler.verify.momentum, compiler.verify.dynamic, compiler.verify.report\n"
        "import compiler.verify.closure, compiler.verify.file_check, compiler.verify.compare\n"
        "import compiler.verify.random_states, compiler.verify.figures, compiler.cli\n"
        "assert 'pydrake' not in sys.modules, 'pydrake imported'\n"
    )
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def _inclined_slider_crank() -> Mechanism:
    m = slider_crank(offset=0.03)
    joints = tuple(replace(j, axis_angle=0.4) if j.name == "guide" else j for j in m.joints)
    bodies = tuple(replace(b, com=(0.01, 0.005)) if b.name == "slider" else b for b in m.bodies)
    return replace(m, joints=joints, bodies=bodies)


@pytest.mark.parametrize(
    "build",
    [lambda: fourbar(side=-1, angle0=1.0), _inclined_slider_crank],
    ids=["fourbar_crossed_angle0", "slider_crank_inclined_offset"],
)
def test_exact_check_on_other_geometries(build) -> None:  # type: ignore[no-untyped-def]
    """Other assembly mode and start angle; a guide off the origin and inclined."""
    mech = build()
    mech.verify()
    chk = check_momentum(mech, samples=90)
    assert chk.pose_difference < 1e-11 and chk.loop_gap < 1e-11
    assert chk.momentum_difference < 1e-10 * chk.momentum_scale
    assert chk.force_difference < 1e-9 * chk.peak_force


@pytest.mark.parametrize("spec", ["fourbar_rrr", "fourbar_rrp"])
def test_assur_designs_balance_force_and_moment_in_drake(spec: str, tmp_path: Path) -> None:
    """The compiled Assur-group designs (added bodies and joints, two loops), exact check."""
    result = shipped.result(spec)
    report = verify(result, tmp_path, dynamic=False)
    crit = {c.name: c for c in report.criteria}
    assert {"exact_force_ratio", "exact_moment_ratio"} <= set(crit)
    assert report.passed, report.table()
    assert len(result.balanced.cut_joints) == 2


@pytest.mark.parametrize("spec", LINKAGE_NAMES)
def test_plant_script_starts_the_warm_up_on_the_motion(spec: str) -> None:
    """plant.py's INITIAL_STATE (a fraction of the period before the initial configuration)
    closes every loop in Drake, with zero relative velocity of the cut joints' points, and
    puts each input WARMUP_TURNS of the period early (one input at constant speed:
    angle0 - WARMUP_TURNS turn; under a motion law: where the law is then)."""
    from pydrake.multibody.tree import JacobianWrtVariable

    from compiler.verify.dynamic import load_plant_module

    result = shipped.result(spec)
    module = load_plant_module(REPO / "generated" / spec / "plant.py")
    mechs = {"original": result.original, "balanced": result.balanced}
    for model, mech in mechs.items():
        text = (REPO / "generated" / spec / f"{model}.sdf").read_text(encoding="utf-8")
        plant, instance = load_plant(text)
        ctx = plant.CreateDefaultContext()
        q = np.zeros(plant.num_positions())
        v = np.zeros(plant.num_velocities())
        for name, qj, vj in module.INITIAL_STATE[model]:
            joint = plant.GetJointByName(name, instance)
            q[joint.position_start()], v[joint.velocity_start()] = qj, vj
        plant.SetPositions(ctx, q)
        plant.SetVelocities(ctx, v)
        lead = module.WARMUP_TURNS * module.PERIOD  # s before t = 0
        for im in mech.inputs:  # each input WARMUP_TURNS of the period early (mod 2 pi)
            q_input = q[plant.GetJointByName(im.joint, instance).position_start()]
            # along the input's law (constant speed: speed * lead before angle0)
            th, _, _ = im.law.at_times(im.angle0, im.speed, np.array([-lead]))
            early = float(th[0]) - im.angle0
            assert abs(math.remainder(q_input - early, 2 * math.pi)) < 1e-11
            if not im.law.constant:  # plant.py's own law agrees with the compiler's
                x, _ = module.law_motion(np.array([-lead]))
                assert abs(float(x[0]) - early) < 1e-12
        world = plant.world_frame()
        assert mech.cut_joints
        for cut in (mech.joint(n) for n in mech.cut_joints):
            ends = []
            for body, point in ((cut.body_a, cut.point_a), (cut.body_b, cut.point_b)):
                frame = plant.GetBodyByName(body, instance).body_frame()
                p = np.array([[*mech.body(body).point(point), 0.0]]).T
                pos = plant.CalcPointsPositions(ctx, frame, p, world)[:, 0]
                jac = plant.CalcJacobianTranslationalVelocity(
                    ctx, JacobianWrtVariable.kV, frame, p, world, world
                )
                ends.append((pos, jac @ v))
            (pa, va), (pb, vb) = ends
            assert np.linalg.norm(pa - pb) < 1e-9, (model, cut.name)
            fastest = max(abs(im.speed) for im in mech.inputs)
            assert np.linalg.norm(va - vb) <= 1e-8 * fastest, (model, cut.name)


@pytest.mark.parametrize("build", BUILDERS.values(), ids=BUILDERS.keys())
def test_drake_inverse_dynamics_gives_the_lagrangian_input_torque(build) -> None:  # type: ignore[no-untyped-def]
    """Drake's M vdot + C v of the tree, projected onto the motion, is the torque of the
    kinematics engine's Lagrangian; a model whose coupler (connecting rod) inertia differs
    by 10 % in the SDFormat alone is told apart."""
    from compiler.model.dynamics import input_torque

    for mech in build():
        chk = check_momentum(mech, samples=120)
        lagrangian = input_torque(mech, solve(mech, chk.theta))
        peak = np.max(np.abs(lagrangian))
        assert np.max(np.abs(chk.input_torque - lagrangian)) < 1e-10 * peak
        name = "coupler" if any(b.name == "coupler" for b in mech.bodies) else "rod"
        heavier = replace(
            mech,
            bodies=tuple(
                replace(b, inertia=1.1 * b.inertia) if b.name == name else b for b in mech.bodies
            ),
        )
        wrong = check_momentum(mech, render_sdf(heavier, mech.name), samples=120)
        assert np.max(np.abs(wrong.input_torque - lagrangian)) > 1e-3 * peak


@pytest.mark.parametrize(
    ("spec", "old", "new"),
    [
        ("fourbar_rrp", "guide_angle: 0 deg", "guide_angle: 40 deg"),
        ("fourbar_rrp", "guide_angle: 0 deg", "guide_angle: -17 deg"),
        ("slider_crank_force", "axis: 0 deg", "axis: 25 deg"),
    ],
    ids=["rrp_guide_40deg", "rrp_guide_-17deg", "slider_crank_axis_25deg"],
)
def test_inclined_guides_balance_in_drake(spec: str, old: str, new: str, tmp_path: Path) -> None:
    """A guide off the axes: its direction is a named angle in the derivation (a float
    cosine once became surds whose lambdified form overflowed at 40 deg)."""
    from compiler.pipeline import load_and_compile

    text = (REPO / "specs" / f"{spec}.yaml").read_text(encoding="utf-8")
    assert text.count(old) == 1
    path = tmp_path / f"{spec}.yaml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    result = load_and_compile(str(path))
    assert any(i.symbol.name.startswith("phi_") for i in result.derivation.symbols)
    report = verify(result, tmp_path / "verify", dynamic=False)
    assert report.passed, report.table()


@pytest.mark.parametrize("spec", ["fourbar_force", "fourbar_rrr"])
def test_a_mechanism_far_from_the_origin_verifies_as_tightly(spec: str, tmp_path: Path) -> None:
    """The ground pivots 50 m from the spec's origin: SDFormat coordinates are exact doubles
    (12 significant digits alone left loop gaps of 3e-11 m at 11 m and failed the 1e-9
    torque check; found by test_robustness)."""
    from compiler.pipeline import load_and_compile

    text = (REPO / "specs" / f"{spec}.yaml").read_text(encoding="utf-8")
    old = "        O: [0, 0]\n        C: [300 mm, 0]\n"
    assert text.count(old) == 1
    path = tmp_path / f"{spec}.yaml"
    path.write_text(text.replace(old, "        O: [50, -20]\n        C: [50.3, -20]\n"), "utf-8")
    result = load_and_compile(str(path))
    report = verify(result, tmp_path / "verify", dynamic=False)
    assert report.passed, report.table()
    chk = report.exact["balanced"]
    assert chk.assembly_residual < 1e-11 and chk.closed.residual < 1e-11
    assert report.compared is not None
    assert report.compared["balanced"].point_difference < 1e-11


def test_pd_gains_that_would_overflow_are_a_design_error() -> None:
    """A design too heavy to simulate is a located error, not a non-finite plant.py."""
    from compiler.errors import DesignError
    from compiler.passes.actuators import pd_gains

    original, balanced = balanced_fourbar()
    heavy = replace(
        balanced,
        bodies=tuple(
            replace(b, mass=b.mass * 1e300) if b.name == "coupler" else b for b in balanced.bodies
        ),
    )
    with pytest.raises(DesignError, match="PD gains are not finite"):
        pd_gains(original, heavy)


def test_warm_up_of_a_fractional_number_of_steps(tmp_path: Path) -> None:
    """At 7 rev/s the quarter-turn warm-up is 357.14 steps of 1e-4 s: the recorded t is
    still the time since the input passed angle0 (crank angle = angle0 + w t), and the
    runs at dt and dt/2, whose instants no longer coincide, still extrapolate."""
    from compiler.pipeline import load_and_compile

    text = (REPO / "specs" / "fourbar_force.yaml").read_text(encoding="utf-8")
    path = tmp_path / "fourbar_7rps.yaml"
    path.write_text(text.replace("speed: 10 rev/s", "speed: 7 rev/s"), encoding="utf-8")
    result = load_and_compile(str(path))
    report = verify(result, tmp_path / "verify", dynamic=True)
    assert report.passed, report.table()
    dyn = report.dynamic
    assert dyn is not None
    speed, angle0 = result.balanced.input.speed, result.balanced.input.angle0
    lead = 0.25 * 2 * math.pi / speed  # the warm-up, s
    for series, dt in ((dyn.series, dyn.dt), (dyn.series_half, dyn.dt / 2)):
        run = series["balanced"]
        steps = round(lead / dt)
        assert abs(steps * dt - lead) > 0.1 * dt  # not a whole number of steps
        assert run["t"][0] == pytest.approx((steps + 1) * dt - lead, abs=1e-12)
        lag = run["crank_angle"] - (angle0 + speed * run["t"])
        assert np.max(np.abs(lag)) < 1e-3  # the PD-driven input's tracking error
        assert abs(run["t"][-1] - 2 * math.pi / speed) < dt
    assert dyn.extrapolated_force_ratio < 2e-3
