"""A mechanism driven by a prescribed output pose (`mechanism.drive`): the 3-RPR robot of
specs/rpr3_idler.yaml written as bodies and joints (tests/data/rpr3_plain.yaml) is loaded,
decomposed from the ground and the platform, assembled pose by pose, and its motion is
the legs' closed form (|A_i C_i|, angle(C_i - A_i), their rates) on the trajectory;
bad drives, unreachable and singular poses and a leg beyond its stroke are located errors."""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from compiler.errors import DesignError, SpecError
from compiler.ir.config import LoadedSpec
from compiler.ir.mechanism import IRError, Mechanism
from compiler.ir.pose_drive import PoseDrive, Waypoint
from compiler.kinematics.trajectory import follow, pose_conditioning
from compiler.passes.assembly import AssemblyPass
from compiler.passes.base import State
from compiler.passes.topology import TopologyPass
from compiler.spec.loader import load_spec, load_text

SPEC = Path(__file__).parent / "data" / "rpr3_plain.yaml"
TEXT = SPEC.read_text(encoding="utf-8")


def _load(text: str = TEXT) -> LoadedSpec:
    spec = load_text(text, "rpr3_plain.yaml")
    assert isinstance(spec, LoadedSpec)
    return spec


def _assembled(mech: Mechanism, spec: LoadedSpec) -> Mechanism:
    st = State(spec=spec, mechanism=mech)
    for p in (TopologyPass(), AssemblyPass()):
        st = p.apply(st)
        st.mechanism.verify()
    return st.mechanism


def _error(exc: pytest.ExceptionInfo[DesignError] | pytest.ExceptionInfo[SpecError]) -> str:
    return "\n".join(str(d) for d in exc.value.diagnostics)


def test_the_drive_is_lowered_into_the_ir() -> None:
    spec = load_spec(str(SPEC))
    assert isinstance(spec, LoadedSpec)
    m = spec.mechanism
    assert m.drive == PoseDrive(
        "platform",
        "P",
        (Waypoint(0.0, 0.05, 0.0, np.radians(15.0)), Waypoint(0.25, 0.2, 0.0, np.radians(45.0))),
        101,
    )
    assert m.input_joints == ("slide1", "slide2", "slide3")
    assert [i.body for i in m.inputs] == ["rod1", "rod2", "rod3"]
    assert m.joint("slide2").range == (0.05, 0.5)
    m.verify()


def test_decomposed_from_ground_and_platform_and_assembled() -> None:
    spec = _load()
    m = _assembled(spec.mechanism, spec)
    assert [(d.kind, d.middle) for d in m.dyads] == [
        ("RPR", "slide1"),
        ("RPR", "slide2"),
        ("RPR", "slide3"),
    ]
    # the inputs start where the trajectory starts: leg i's length at t = 0
    mo = follow(m, np.array([0.0])).motion
    for im in m.inputs:
        assert im.angle0 == mo.slider[im.joint][0][0] and im.speed == 0.0
        assert 0.05 < im.angle0 < 0.5


def _legs(m: Mechanism, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closed form of the legs at the drive's poses: C_i (world), C_i's velocity, A_i."""
    assert m.drive is not None
    p = m.drive.at(t)
    assert p.angle is not None and p.velocity is not None and p.omega is not None
    plat, ground = m.body("platform"), m.body("ground")
    c_loc = np.array([complex(*plat.point(f"C{i}")) for i in (1, 2, 3)])
    a = np.array([complex(*ground.point(f"A{i}")) for i in (1, 2, 3)])
    e = np.exp(1j * p.angle)[:, None]
    c = p.position[:, None] + e * c_loc
    vc = p.velocity[:, None] + 1j * p.omega[:, None] * e * c_loc
    return c, vc, a


def test_motion_is_the_legs_closed_form_on_the_trajectory() -> None:
    spec = _load()
    m = _assembled(spec.mechanism, spec)
    assert m.drive is not None
    t = m.drive.times()
    sol = follow(m)
    ours = sol.motion
    c, vc, a = _legs(m, t)
    for i in (1, 2, 3):
        u = (c[:, i - 1] - a[i - 1]) / np.abs(c[:, i - 1] - a[i - 1])
        cyl, rod = ours[f"cylinder{i}"], ours[f"rod{i}"]
        assert np.max(np.abs(np.exp(1j * cyl.angle) - u)) < 1e-12
        assert np.max(np.abs(np.exp(1j * rod.angle) - u)) < 1e-12
        assert np.max(np.abs(rod.origin - c[:, i - 1])) < 1e-12
        assert np.max(np.abs(rod.velocity - vc[:, i - 1])) < 1e-12
        s, sd, _ = ours.slider[f"slide{i}"]
        assert np.max(np.abs(s - np.abs(c[:, i - 1] - a[i - 1]))) < 1e-12
        assert np.max(np.abs(sd - np.real(np.conj(u) * vc[:, i - 1]))) < 1e-12
        # the leg turns at the rate of C_i's velocity across it
        w = np.imag(np.conj(u) * vc[:, i - 1]) / np.abs(c[:, i - 1] - a[i - 1])
        assert np.max(np.abs(cyl.omega - w)) < 1e-12
        # the actuated joints' travel is the legs' slide
        assert np.max(np.abs(ours.inputs[f"slide{i}"][0] - s)) < 1e-15
    assert sol.q.shape == (101, 3) and sol.qdd.shape == (101, 3)


def test_the_pose_singularity_measure_is_the_legs_wrench_determinant_over_row_norms() -> None:
    """|det| of the legs' unit wrenches (u_i, (C_i - P) x u_i / L), each row divided by its
    norm sqrt(1 + ((C_i - P) x u_i / L)^2), L the platform's size."""
    spec = _load()
    m = _assembled(spec.mechanism, spec)
    assert m.drive is not None
    t = m.drive.times()
    p = m.drive.at(t)
    c, _, a = _legs(m, t)
    u = (c - a[None, :]) / np.abs(c - a[None, :])
    arm = c - p.position[:, None]
    size = 0.1  # the platform joints' distance from P
    moment = np.imag(np.conj(arm) * u) / size
    rows = np.stack([u.real, u.imag, moment], axis=2)
    theirs = np.abs(np.linalg.det(rows)) / np.prod(np.sqrt(1.0 + moment**2), axis=1)
    ours = np.abs(pose_conditioning(m, t))
    assert np.max(np.abs(ours - theirs)) < 1e-12


def _with(old: str, new: str) -> str:
    assert old in TEXT
    return TEXT.replace(old, new, 1)


def test_a_leg_beyond_its_stroke_names_the_time_and_the_joint() -> None:
    """Leg 3 grows from 297 mm to 453 mm: a stroke of 400 mm ends inside the motion."""
    spec = _load(_with("range: [50 mm, 500 mm]}\n    C3", "range: [50 mm, 400 mm]}\n    C3"))
    with pytest.raises(DesignError) as e:
        _assembled(spec.mechanism, spec)
    msg = _error(e)
    assert re.search(r"rpr3_plain\.yaml:\d+:\d+: mechanism\.joints\.slide3\.range: at t = ", msg)
    assert "joint slide3 would be at 0.40" in msg and "outside its range 0.05 m .. 0.4 m" in msg
    assert "between waypoints 0 and 1" in msg


def test_a_singular_pose_inside_the_motion_names_the_pose() -> None:
    """At phi = 0 base and platform are similar triangles with parallel sides: the legs'
    lines meet at one point (the reason rpr3_idler rotates 15 -> 45 deg)."""
    spec = _load(_with("phi: 15 deg}", "phi: -15 deg}"))
    with pytest.raises(DesignError) as e:
        _assembled(spec.mechanism, spec)
    msg = _error(e)
    assert re.search(r"mechanism\.drive\.waypoints\.[01]: singular pose at t = ", msg)
    assert "do not fix the pose of platform" in msg
    phi = float(re.search(r"phi (-?[0-9.e-]+) deg", msg).group(1))  # type: ignore[union-attr]
    assert abs(phi) < 2.0


@pytest.mark.parametrize(
    ("old", "new", "where", "what"),
    [
        (
            "output: platform",
            "output: plate",
            "mechanism.drive.output",
            "unknown moving body 'plate'",
        ),
        ("output: platform", "output: ground", "mechanism.drive.output", "ground is fixed"),
        ("point: P", "point: Q", "mechanism.drive.point", "has no point 'Q'"),
        (
            "actuated: [slide1, slide2, slide3]",
            "actuated: [slide1, slide2]",
            "mechanism.drive.actuated",
            "by 3 actuated joints, got 2",
        ),
        (
            "actuated: [slide1, slide2, slide3]",
            "actuated: [slide1, slide2, slide9]",
            "mechanism.drive.actuated.2",
            "unknown joint 'slide9'",
        ),
        (
            "actuated: [slide1, slide2, slide3]",
            "actuated: [slide1, slide1, slide3]",
            "mechanism.drive.actuated.1",
            "already actuated",
        ),
        ("t: 0.25 s", "t: 0 s", "mechanism.drive.waypoints.1.t", "must be after waypoint 0's time"),
        (
            "range: [50 mm, 500 mm]}\n    C1",
            "range: [500 mm, 50 mm]}\n    C1",
            "mechanism.joints.slide1.range",
            "expected [lowest, highest]",
        ),
        ("samples: 101", "samples: 2", "mechanism.drive.samples", ">= 3"),
        (
            "  drive:\n",
            "  input: {joint: A1, speed: 1 rev/s}\n  drive:\n",
            "mechanism.drive",
            "exactly one of input, inputs or drive",
        ),
    ],
)
def test_bad_drives_are_located(old: str, new: str, where: str, what: str) -> None:
    with pytest.raises(SpecError) as e:
        _load(_with(old, new))
    msg = _error(e)
    assert re.search(rf"rpr3_plain\.yaml:\d+:\d+: {re.escape(where)}: ", msg), msg
    assert what in msg, msg


def test_verify_rejects_a_drive_that_breaks_the_invariants() -> None:
    m = _load().mechanism
    assert m.drive is not None
    with pytest.raises(IRError):
        replace(m, drive=replace(m.drive, body="ground")).verify()
    with pytest.raises(IRError):
        replace(m, inputs=m.inputs[:2]).verify()
    decomposed = _assembled(m, _load())
    with pytest.raises(IRError):  # dyads that leave a body unsolved
        replace(decomposed, dyads=decomposed.dyads[:2]).verify()


def test_compiles_through_the_one_pipeline_with_the_drive_recorded() -> None:
    """`balance check` runs this: the pipeline (IR verified after every pass), the
    simulation choices, every artifact rendered."""
    import json

    from compiler.emit import artifacts
    from compiler.pipeline import compile_spec

    result = compile_spec(_load())
    assert result.balanced.cut_joints == ("C2", "C3")  # leg 1 carries the platform
    tab = result.simulation.tabulated
    assert tab is not None and tab.joints == ("slide1", "slide2", "slide3")
    assert len(tab.t) == 101 and tab.position[0] == (0.0, 0.0, 0.0)
    files = artifacts(result)
    doc = json.loads(files["design.json"])
    drive = doc["verification"]["drive"]
    assert drive["pose"]["body"] == "platform" and len(drive["pose"]["waypoints"]) == 2
    assert drive["pose"]["waypoints"][1] == {"t": 0.25, "x": 0.2, "y": 0.0, "phi": np.radians(45)}
    assert [i["law"] for i in drive["inputs"]] == ["tabulated"] * 3
    legs = follow(result.balanced).motion
    for k, name in enumerate(("slide1", "slide2", "slide3")):
        travel = np.array([row[k] for row in drive["tabulated"]["position"]])
        s = legs.slider[name][0]
        assert np.max(np.abs(travel - (s - s[0]))) < 1e-11
    assert "TABLE_T = (" in files["plant.py"] and "def table_motion(t):" in files["plant.py"]
    values = {v["name"]: v["value"] for v in doc["design"]["values"]}
    assert values["unbalance.x"] > 1.0  # as built: the robot is not force-balanced
    assert values["shaking_force.peak"] == pytest.approx(29.838, rel=1e-4)


def test_a_range_is_checked_on_a_crank_driven_linkage_too() -> None:
    text = (Path(__file__).parents[1] / "specs" / "slider_crank_force.yaml").read_text()
    old = "guide: {type: prismatic, connects: [ground.G, slider.B], axis: 0 deg}"
    assert old in text
    spec = load_text(text.replace(old, old[:-1] + ", range: [-1 m, 1 mm]}"), "sc.yaml")
    assert isinstance(spec, LoadedSpec)
    with pytest.raises(DesignError) as e:
        _assembled(spec.mechanism, spec)
    msg = _error(e)
    assert re.search(r"sc\.yaml:\d+:\d+: mechanism\.joints\.guide\.range: at input angle ", msg)
    assert "outside its range -1 m .. 0.001 m" in msg
    wide = load_text(text.replace(old, old[:-1] + ", range: [-1 m, 1 m]}"), "sc.yaml")
    assert isinstance(wide, LoadedSpec)
    _assembled(wide.mechanism, wide)  # within its range over the whole turn


def test_the_studies_refuse_a_pose_drive_located() -> None:
    from compiler.documents import require_mechanism

    for command in ("study", "tolerance", "sweep"):
        with pytest.raises(SpecError) as e:
            require_mechanism(str(SPEC), command)
        msg = _error(e)
        assert re.search(rf"rpr3_plain\.yaml:\d+:3: mechanism\.drive: {command} takes a ", msg)
    require_mechanism(str(Path(__file__).parents[1] / "specs" / "fivebar_force.yaml"), "study")


def test_revolute_actuated_joints_follow_the_same_trajectory() -> None:
    """The base pivots actuated instead of the slides: the same motion of every body; the
    inputs are the cylinders' angles (their coordinate at the start: the leg's direction)."""
    spec = _load(_with("actuated: [slide1, slide2, slide3]", "actuated: [A1, A2, A3]"))
    m = _assembled(spec.mechanism, spec)
    assert m.input_joints == ("A1", "A2", "A3") and m.cut_joints == ("C2", "C3")
    ref = _load()
    ours, theirs = follow(m).motion, follow(_assembled(ref.mechanism, ref)).motion
    for body in ("platform", "cylinder2", "rod3"):
        assert np.max(np.abs(ours[body].acceleration - theirs[body].acceleration)) < 1e-12
    for k, im in enumerate(m.inputs):
        angle = theirs[f"cylinder{k + 1}"].angle[0]
        assert abs(np.angle(np.exp(1j * (im.angle0 - angle)))) < 1e-14
        assert np.array_equal(ours.inputs[im.joint][1], ours[f"cylinder{k + 1}"].omega)


def test_the_momentum_synthesis_samples_the_trajectory_and_finds_the_legs_cannot_balance() -> None:
    """strategy momentum on the robot (states: poses along and near the trajectory, the
    platform at unit twist): L = 0 is met only with negative masses: each rod's total mass
    must vanish less a third of the platform's, -(0.37 + 1/3) kg of counterweight at its
    tip (the platform's mass lumped at its three pins C_i, cancelled there), which is why
    a 3-RPR needs an idler loop to be force-balanced."""
    text = TEXT.replace(
        "balance:\n  strategy: given\n",
        "balance:\n  strategy: momentum\n  claims: [shaking_force]\n  counterweights:\n"
        + "".join(
            f"    cylinder{i}: {{at: [-50 mm, 0], mass: solve}}\n"
            f"    rod{i}: {{at: [50 mm, 0], mass: solve}}\n"
            for i in (1, 2, 3)
        ),
    )
    from compiler.pipeline import compile_spec

    with pytest.raises(DesignError) as e:
        compile_spec(_load(text))
    msg = _error(e)
    for i in (1, 2, 3):
        assert re.search(
            rf"balance\.counterweights\.rod{i}\.mass: the mass of the counterweight on rod{i} "
            r"at \[50 mm, 0 mm\] would be negative \(-0\.703333 kg\)",
            msg,
        ), msg
