"""Lowering of planar mechanisms to the multibody IR, and its invariants.

The Drake tests load the lowered SDFormat of a four-bar with counter-rotation discs under
strict parsing and check, against the planar kinematics engine (which knows nothing of
spanning trees), that each disc turns at carrier + ratio * drive, also in a SAP simulation
where only the model's `drake:mimic` couplings make it so.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from compiler.emit.sdf import render_sdf
from compiler.ir.mechanism import CounterRotation, IRError, Mechanism
from compiler.ir.multibody import (
    Coupling,
    Inertia,
    MbJoint,
    MultibodySystem,
    Pose,
    RigidBody,
)
from compiler.kinematics import solve
from compiler.passes.lowering import lower
from compiler.passes.structure import disc_angles, joint_states, tree_joint
from tests.builders import fourbar


def geared_fourbar(drives: tuple[tuple[str, str, float], ...]) -> Mechanism:
    """The paper's four-bar with one disc per (carrier, drive joint, ratio)."""
    m = fourbar(angle0=0.7)
    discs = tuple(
        CounterRotation(f"disc{i}", carrier, (0.05, 0.0), ratio, 0.002 + 0.001 * i, 0.5, drive)
        for i, (carrier, drive, ratio) in enumerate(drives)
    )
    return replace(m, counter_rotations=discs)


# The brief's example: a disc on the ground geared to the crank (-1), one on the crank
# driven by the coupler joint A; and a disc on the rocker driven by the middle joint B,
# which moves the cut to A and reverses the tree through B (parent rocker = body_b).
DRIVES = {
    "ground_crank": (("ground", "O", -1.0), ("crank", "A", 1.0)),
    "middle_geared": (("ground", "O", -1.0), ("rocker", "B", -2.5)),
}


def test_cut_moves_off_a_geared_joint() -> None:
    assert geared_fourbar(DRIVES["ground_crank"]).cut_joints == ("B",)
    m = geared_fourbar(DRIVES["middle_geared"])
    assert m.cut_joints == ("A",)
    tj = tree_joint(m, "B")
    assert (tj.parent, tj.child, tj.sign) == ("rocker", "coupler", -1.0)
    system = lower(m)
    assert system.coupling_of("disc1__axle") == Coupling("disc1__axle", "B", 2.5)
    assert [lc.name for lc in system.loop_closures] == ["A"]
    every = geared_fourbar((("crank", "A", 1.0), ("rocker", "B", 1.0), ("ground", "C", 1.0)))
    with pytest.raises(IRError, match="no revolute joint left to cut"):
        _ = every.cut_joints


def test_lowered_fourbar_matches_the_planar_ir() -> None:
    m = geared_fourbar(DRIVES["ground_crank"])
    system = lower(m)
    motion0 = solve(m, m.input.angle0)
    for b in m.moving_bodies:
        rb = system.body(b.name)
        assert rb.pose.position[:2] == pytest.approx(
            (motion0[b.name].origin[0].real, motion0[b.name].origin[0].imag), abs=1e-15
        )
        assert rb.inertia.izz == b.inertia and rb.com[:2] == b.com
    assert [j.name for j in system.actuated_joints] == ["O"]
    assert {c.follower: (c.leader, c.multiplier) for c in system.couplings} == {
        "disc0__axle": ("O", -1.0),
        "disc1__axle": ("A", 1.0),
    }
    C, c0 = system.coupling_matrix()
    moving = [j.name for j in system.moving_joints]
    indep = [j.name for j in system.independent_joints]
    assert C[moving.index("disc0__axle"), indep.index("O")] == -1.0
    assert not c0.any()


def test_disc_needs_mass() -> None:
    m = geared_fourbar(DRIVES["ground_crank"])
    m = replace(m, counter_rotations=(replace(m.counter_rotations[0], mass=0.0),))
    with pytest.raises(IRError, match="positive mass"):
        lower(m)


def _body(name: str, inertia: Inertia | None = None) -> RigidBody:
    return RigidBody(name, "link", Pose(), 1.0, (0.1, 0.0, 0.0), inertia or Inertia(1, 1, 1))


def _system(**kw: object) -> MultibodySystem:
    base = MultibodySystem(
        "s",
        (_body("a"), _body("b")),
        (MbJoint("ja", "revolute", "world", "a"), MbJoint("jb", "revolute", "a", "b")),
    )
    return replace(base, **kw)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"bodies": (_body("a"), _body("world"))}, "reserved"),
        ({"bodies": (_body("a"), _body("ja"))}, "two links or joints"),
        ({"bodies": (_body("a"), _body("b", inertia=Inertia(1, 1, 3)))}, "triangle"),
        ({"bodies": (_body("a"), _body("b", inertia=Inertia(1, 1, 1, ixy=2)))}, "semi-definite"),
        ({"bodies": (_body("a"), replace(_body("b"), mass=0.0))}, "positive and finite"),
        ({"joints": (MbJoint("ja", "revolute", "world", "a"),)}, "without a parent joint"),
        (
            {"joints": (MbJoint("ja", "revolute", "b", "a"), MbJoint("jb", "revolute", "a", "b"))},
            "cycle",
        ),
        ({"joints": (MbJoint("ja", "weld", "world", "a", effort_limit=1.0),)}, "weld"),
        ({"couplings": (Coupling("ja", "jb", 1.0), Coupling("jb", "ja", 1.0))}, "cycle"),
        ({"couplings": (Coupling("ja", "ja", 1.0),)}, "follows one other"),
        (
            {"joints": (MbJoint("ja", "revolute", "world", "a", axis=(0, 0, 2)),)},
            "unit",
        ),
    ],
)
def test_multibody_invariants(change: dict[str, object], message: str) -> None:
    _system().verify()
    with pytest.raises(IRError, match=message):
        _system(**change).verify()


# ---- Drake ------------------------------------------------------------------------------


def _sap_plant(text: str, time_step: float = 1e-4):  # type: ignore[no-untyped-def]
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant

    plant = MultibodyPlant(time_step)
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)
    parser = Parser(plant)
    parser.SetStrictParsing()
    (instance,) = parser.AddModelsFromString(text, "sdf")
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    plant.Finalize()
    return plant, instance


def _yaw(plant, ctx, instance, body: str) -> float:  # type: ignore[no-untyped-def]
    R = plant.GetBodyByName(body, instance).EvalPoseInWorld(ctx).rotation().matrix()
    return math.atan2(R[1, 0], R[0, 0])


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


@pytest.mark.parametrize("case", DRIVES.keys())
def test_geared_discs_in_drake(case: str) -> None:
    """Strict parsing; at kinematic states the discs turn at carrier + ratio * drive
    (angles and rates from the planar engine); in a SAP simulation the mimic couplings
    keep them there."""
    m = geared_fourbar(DRIVES[case])
    plant, instance = _sap_plant(render_sdf(m, "geared"))
    assert plant.num_constraints() == len(m.counter_rotations) + 1  # couplers + ball
    assert plant.num_actuators() == 1
    ctx = plant.CreateDefaultContext()
    theta = m.input.angle0 + np.array([0.3, 1.9, 4.0])
    motion = solve(m, theta)
    states = joint_states(m, motion)
    angles = disc_angles(m, motion)
    assert len(states) == plant.num_velocities()
    for k in range(theta.size):
        for name, st in states.items():
            joint = plant.GetJointByName(name, instance)
            plant.SetPositions(ctx, instance, _set(plant, ctx, instance, joint, st.q[k], True))
            plant.SetVelocities(ctx, instance, _set(plant, ctx, instance, joint, st.v[k], False))
        for d in m.counter_rotations:
            carrier = motion[d.carrier]
            want = float(carrier.angle[k] + angles[d.name][k])
            assert _wrap(_yaw(plant, ctx, instance, d.name) - want) == pytest.approx(0, abs=1e-12)
            drive = m.joint(d.drive_joint or "")
            rate = motion[drive.body_b].omega[k] - motion[drive.body_a].omega[k]
            w = plant.GetBodyByName(d.name, instance).EvalSpatialVelocityInWorld(ctx)
            want_w = float(carrier.omega[k] + d.ratio * rate)
            assert w.rotational()[2] == pytest.approx(want_w, rel=1e-12, abs=1e-12)
    # Simulate from the kinematic state at angle0, unactuated: only the couplings turn the
    # discs. Over 0.02 s the crank turns ~0.4 rad.
    from pydrake.systems.analysis import Simulator

    plant.get_actuation_input_port(instance).FixValue(ctx, np.zeros(1))
    plant.SetPositions(ctx, instance, np.zeros(plant.num_positions()))
    start = joint_states(m, solve(m, m.input.angle0))
    for name, st in start.items():
        joint = plant.GetJointByName(name, instance)
        plant.SetVelocities(ctx, instance, _set(plant, ctx, instance, joint, st.v[0], False))
    sim = Simulator(plant, ctx)
    sim.AdvanceTo(0.02)
    q = plant.GetPositions(ctx, instance)
    system = lower(m)
    turned = 0.0
    for c in system.couplings:
        qf = q[plant.GetJointByName(c.follower, instance).position_start()]
        ql = q[plant.GetJointByName(c.leader, instance).position_start()]
        turned = max(turned, abs(ql))
        assert abs(qf - c.multiplier * ql) < 1e-4 * abs(c.multiplier * ql)
    assert turned > 0.1  # the mechanism moved
    assert m.counter_rotations
    for d in m.counter_rotations:  # and the absolute relation holds in the simulated plant
        drive = m.joint(d.drive_joint or "")
        rel = _yaw(plant, ctx, instance, drive.body_b) - _yaw(plant, ctx, instance, drive.body_a)
        want = _yaw(plant, ctx, instance, d.carrier) + d.ratio * rel
        assert abs(_wrap(_yaw(plant, ctx, instance, d.name) - want)) < 1e-4


def _set(plant, ctx, instance, joint, value: float, position: bool):  # type: ignore[no-untyped-def]
    x = plant.GetPositions(ctx, instance) if position else plant.GetVelocities(ctx, instance)
    x = x.copy()
    x[joint.position_start() if position else joint.velocity_start()] = value
    return x


def test_plant_script_starts_discs_on_their_gears(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """plant.py sets every moving joint, disc axles included, from the kinematics, so the
    couplings hold from the first step; the script runs a whole turn of the geared model."""
    from compiler.emit.plant import render_plant
    from compiler.passes.simulation import initial_state
    from compiler.verify.dynamic import load_plant_module
    from tests.test_drake import compile_result

    original = fourbar(angle0=0.7)
    geared = replace(geared_fourbar(DRIVES["middle_geared"]), name="geared")
    x0 = {name: (q, v) for name, q, v in initial_state(geared)}
    assert list(x0)[-2:] == ["disc0__axle", "disc1__axle"]
    for c in lower(geared).couplings:
        assert x0[c.follower][1] == pytest.approx(c.multiplier * x0[c.leader][1], rel=1e-11)
        assert abs(x0[c.leader][1]) > 1.0
    (tmp_path / "plant.py").write_text(render_plant(compile_result(original, geared)))
    (tmp_path / "original.sdf").write_text(render_sdf(original, "original"))
    (tmp_path / "balanced.sdf").write_text(render_sdf(geared, "balanced"))
    module = load_plant_module(tmp_path / "plant.py")
    result = module.simulate(tmp_path / "balanced.sdf", 1e-4, 1)
    assert np.all(np.isfinite(result["fx"])) and np.all(np.isfinite(result["torque"]))
    assert np.ptp(result["crank_angle"]) > 6.0  # a whole turn was simulated
