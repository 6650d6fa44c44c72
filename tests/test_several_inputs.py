"""Several inputs: a five-bar driven by two cranks through topology (mobility = inputs),
kinematics (one column per input), the period of all inputs, the assembly check and the
input torques by virtual power."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.kinematics import drive, solve
from compiler.model.dynamics import inertial, input_torques
from compiler.passes.assembly import check_motion
from compiler.passes.topology import decompose
from tests.builders import fivebar

TAU = 2 * math.pi


def test_topology_two_inputs_one_rrr_group() -> None:
    m = fivebar()
    assert [(d.kind, d.middle) for d in m.dyads] == [("RRR", "P")]
    assert m.mobility == 2
    m.verify()


def test_mobility_must_equal_the_number_of_inputs() -> None:
    m = fivebar()
    one = replace(m, inputs=m.inputs[:1], dyads=())
    with pytest.raises(DesignError) as e:
        decompose(one)
    assert "= 3(5 - 1) - 2*5 = 2; a linkage with one input needs M = 1" in str(e.value)


def test_common_period_of_two_and_three_turns_per_second() -> None:
    p = drive.period(fivebar())
    assert p.periodic and p.duration == pytest.approx(1.0, abs=1e-15)
    assert p.turns == pytest.approx((2.0, 3.0), abs=1e-12)
    assert "1 s" in p.statement and "O1 2, O2 3" in p.statement


def test_irrational_speed_ratio_states_what_is_checked() -> None:
    m = fivebar(speeds=(TAU, TAU * math.sqrt(2)))
    p = drive.period(m)
    assert not p.periodic
    assert "never repeats" in p.statement and "every combination" in p.statement
    assert p.duration == pytest.approx(1.0)  # one turn of the slower input O1
    check_motion(m)  # this five-bar assembles at every combination of crank angles


def test_velocities_and_accelerations_are_time_derivatives() -> None:
    m = fivebar()
    t = np.linspace(0.0, 1.0, 2001)[:-1]
    h = 1e-6

    def at(tt: np.ndarray):  # type: ignore[no-untyped-def]
        return solve(m, np.stack([i.angle0 + i.speed * tt for i in m.inputs], axis=1))

    mo, mp, mm = at(t), at(t + h), at(t - h)
    assert mo.theta.shape == (2000, 2)
    for body in ("link1", "link2"):
        p = 0.03 + 0.01j
        x, v, a = mo[body].point(p)
        xp, xm = mp[body].point(p)[0], mm[body].point(p)[0]
        assert np.max(np.abs(v - (xp - xm) / (2 * h))) < 1e-6 * np.max(np.abs(v))
        assert np.max(np.abs(a - (xp - 2 * x + xm) / h**2)) < 1e-3 * np.max(np.abs(a))
    # the two links meet at P
    p1 = mo["link1"].point(0.2 + 0j)[0]
    p2 = mo["link2"].point(0.19 + 0j)[0]
    assert np.max(np.abs(p1 - p2)) < 1e-14


def test_input_torques_by_virtual_power() -> None:
    """sum_k tau_k w_k = dT/dt (power balance), and each tau_k is the torque of the
    one-input mechanism obtained by holding the other crank still (same configuration)."""
    m = fivebar()
    t, q = drive.samples(m, 720)
    mo = solve(m, q)
    tau = input_torques(m, mo)
    assert tau.shape == (q.shape[0], 2)
    w = np.array([i.speed for i in m.inputs])
    power = tau @ w
    h = 1e-6
    qp = q + h * w
    qm = q - h * w
    dT = (inertial(m, solve(m, qp)).kinetic_energy - inertial(m, solve(m, qm)).kinetic_energy) / (
        2 * h
    )
    assert np.max(np.abs(power - dT)) < 1e-6 * np.max(np.abs(dT))
    # A motion with crank 2 still: the power balance gives tau_1 alone
    still = solve(m, q, omega=np.array([w[0], 0.0]), alpha=0.0)
    tau_still = input_torques(m, still)
    dT1 = (
        inertial(m, solve(m, q + h * np.array([w[0], 0.0]), omega=[w[0], 0.0])).kinetic_energy
        - inertial(m, solve(m, q - h * np.array([w[0], 0.0]), omega=[w[0], 0.0])).kinetic_energy
    ) / (2 * h)
    assert np.max(np.abs(tau_still[:, 0] * w[0] - dT1)) < 1e-6 * np.max(np.abs(dT1))


def test_failure_names_the_time_and_the_angles() -> None:
    """Couplers too short to bridge the cranks at some phase: a located error with the
    input angles, the time and the period checked."""
    m = fivebar(l1=0.12, l2=0.12, angles0=(0.0, math.pi))
    with pytest.raises(DesignError) as e:
        check_motion(m)
    msg = str(e.value)
    assert "mechanism.joints.P" in msg and "t = " in msg and "O1 = " in msg, msg
    assert "common period 1 s" in msg, msg
