"""Platform trajectories (eqs. 70-71, waypoints) and their located errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from compiler.robots.idler_loop import RobotDesignError, inverse, paper_robot
from compiler.robots.trajectory import (
    Trajectory,
    Waypoint,
    check_legs,
    leg_accelerations,
    line_with_rotation,
)

ROBOT = paper_robot(r1=0.5, rcw2=1.5)
STROKE = (0.05, 0.6)


def test_fifth_order_law_and_rates() -> None:
    tr = line_with_rotation(0.05 + 0j, 0.2 + 0j, 0.0, math.radians(30), 0.25)
    st, pdd, phidd = tr.sample(np.array([0.0, 0.125, 0.25]))
    assert st.p[0] == pytest.approx(0.05) and st.p[2] == pytest.approx(0.2)
    assert st.p[1] == pytest.approx(0.125)  # s(1/2) = 1/2
    assert abs(st.pd[0]) == 0 and abs(st.pd[2]) == pytest.approx(0, abs=1e-12)
    assert abs(pdd[0]) == 0 and abs(pdd[2]) == pytest.approx(0, abs=1e-9)
    # peak speed of eq. (71): 15/8 (x_f - x_0) / t_f at t_f / 2
    assert st.pd[1].real == pytest.approx(15 / 8 * 0.15 / 0.25)


def test_leg_rates_and_accelerations_against_differences() -> None:
    tr = Trajectory(
        (
            Waypoint(0.0, 0.05, 0.0, math.radians(15)),
            Waypoint(0.2, 0.15, 0.03, math.radians(35)),
            Waypoint(0.35, 0.2, -0.02, math.radians(45)),
        )
    )
    t = np.linspace(0.01, 0.34, 50)
    h = 1e-5
    st, pdd, phidd = tr.sample(t)
    k = inverse(ROBOT, st)
    kp = inverse(ROBOT, tr.sample(t + h)[0])
    km = inverse(ROBOT, tr.sample(t - h)[0])
    assert np.max(np.abs((kp.rho - km.rho) / (2 * h) - k.rhod)) < 1e-6
    acc = leg_accelerations(ROBOT, st, pdd, phidd)
    assert np.max(np.abs((kp.rhod - km.rhod) / (2 * h) - acc)) < 1e-4 * np.max(np.abs(acc))


def test_the_papers_start_is_singular_and_named() -> None:
    tr = line_with_rotation(0.05 + 0j, 0.2 + 0j, 0.0, math.radians(30), 0.25)
    with pytest.raises(RobotDesignError, match=r"waypoint 0 to 1, t = 0 s: singular"):
        check_legs(ROBOT, tr, STROKE)


def test_shifted_rotation_is_accepted() -> None:
    tr = line_with_rotation(0.05 + 0j, 0.2 + 0j, math.radians(15), math.radians(45), 0.25)
    check_legs(ROBOT, tr, STROKE)


def test_stroke_and_reach_are_located() -> None:
    tr = Trajectory(
        (
            Waypoint(0.0, 0.05, 0.0, math.radians(15)),
            Waypoint(0.2, 0.15, 0.0, math.radians(30)),
            Waypoint(0.4, 0.32, 0.0, math.radians(30)),  # |EP| > l5 + l6 = 0.3081 m
        )
    )
    with pytest.raises(RobotDesignError, match=r"waypoint 1 to 2, t = 0\.\d+ s: unreachable"):
        check_legs(ROBOT, tr, STROKE)
    tr2 = line_with_rotation(0.05 + 0j, 0.2 + 0j, math.radians(15), math.radians(45), 0.25)
    with pytest.raises(RobotDesignError, match=r"leg \d would be .* outside its stroke"):
        check_legs(ROBOT, tr2, (0.05, 0.3))


def test_waypoint_times_must_increase() -> None:
    with pytest.raises(RobotDesignError, match="waypoint 1"):
        Trajectory((Waypoint(0.0, 0, 0, 0), Waypoint(0.0, 0.1, 0, 0)))
