"""specs/fivebar_force.yaml: a five-bar driven by two cranks, force-balanced by
counterweights. A force-balanced mechanism keeps its centre of mass still for every
motion: its linear momentum vanishes at random configurations and random input
velocities, not only along the spec's motion (kinematics engine, and Drake on the
compiled SDF models)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from compiler.kinematics import drive, solve
from compiler.model.dynamics import inertial
from compiler.passes.structure import joint_states
from tests import shipped

REPO = Path(__file__).resolve().parents[1]
SPEC = REPO / "specs" / "fivebar_force.yaml"
GENERATED = REPO / "generated" / "fivebar_force"


@pytest.fixture(scope="module")
def result():  # type: ignore[no-untyped-def]
    return shipped.result("fivebar_force")


def _random_states(n: int, seed: int = 7) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (n, 2))
    w = rng.uniform(-30.0, 30.0, (n, 2))  # rad/s, either sense, independent of the spec's
    return q, w


def test_two_inputs_and_the_period(result) -> None:  # type: ignore[no-untyped-def]
    m = result.balanced
    assert [i.joint for i in m.inputs] == ["O1", "O2"]
    p = drive.period(m)
    assert p.periodic and p.duration == pytest.approx(1.0, abs=1e-15)
    assert len(m.counterweights) == 3


def test_linear_momentum_vanishes_for_any_motion_kinematics(result) -> None:  # type: ignore[no-untyped-def]
    q, w = _random_states(500)
    lin_b = inertial(result.balanced, solve(result.balanced, q, omega=w)).momentum
    lin_o = inertial(result.original, solve(result.original, q, omega=w)).momentum
    ratio = np.max(np.abs(lin_b)) / np.max(np.abs(lin_o))
    assert np.max(np.abs(lin_o)) > 0.5  # kg m/s: the original does move its centre of mass
    assert ratio < 1e-12, ratio


def test_linear_momentum_vanishes_for_any_motion_drake(result) -> None:  # type: ignore[no-untyped-def]
    """The compiled SDF models in Drake, at joint states the kinematics engine closes at
    random crank angles and random crank speeds (Drake's momentum, not the engine's)."""
    pytest.importorskip("pydrake")
    from compiler.verify.momentum import load_plant

    q_in, w_in = _random_states(200, seed=11)
    peaks = {}
    for model, mech in (("original", result.original), ("balanced", result.balanced)):
        plant, instance = load_plant((GENERATED / f"{model}.sdf").read_text(encoding="utf-8"))
        ctx = plant.CreateDefaultContext()
        states = joint_states(mech, solve(mech, q_in, omega=w_in))
        q = np.zeros((q_in.shape[0], plant.num_positions()))
        v = np.zeros((q_in.shape[0], plant.num_velocities()))
        for name, st in states.items():
            joint = plant.GetJointByName(name, instance)
            q[:, joint.position_start()] = st.q
            v[:, joint.velocity_start()] = st.v
        lin = np.zeros(q_in.shape[0])
        for k in range(q_in.shape[0]):
            plant.SetPositions(ctx, q[k])
            plant.SetVelocities(ctx, v[k])
            h = plant.CalcSpatialMomentumInWorldAboutPoint(ctx, np.zeros(3))
            lin[k] = np.linalg.norm(h.translational())
        peaks[model] = float(np.max(lin))
    assert peaks["original"] > 0.5
    assert peaks["balanced"] / peaks["original"] < 1e-9, peaks


def test_one_input_speed_changed_keeps_the_balance(result) -> None:  # type: ignore[no-untyped-def]
    """The design does not depend on the speeds: crank 2 still, crank 1 accelerating."""
    q = drive.cycle(result.balanced, 360)
    mo = solve(result.balanced, q, omega=np.array([9.0, 0.0]), alpha=np.array([40.0, 0.0]))
    f = inertial(result.balanced, mo).force
    fo = inertial(result.original, solve(result.original, q, omega=[9.0, 0.0], alpha=[40.0, 0.0]))
    assert np.max(np.abs(f)) < 1e-12 * np.max(np.abs(fo.force))
