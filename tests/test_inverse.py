"""Inverse kinematics from a prescribed output-body pose or point: closed form through
the groups (3-RPR: the legs are RPR groups between base and platform) and Newton on the
forward kinematics (five-bar: the output point P), with the failures named by pose and
time."""

from __future__ import annotations

import math

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.kinematics import solve
from compiler.kinematics.groups import joint_gap
from compiler.kinematics.inverse import InverseFailure, Target, inverse
from compiler.passes.topology import decompose
from tests.builders import fivebar, rpr3


def _quintic(t: np.ndarray, T: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """s(t) = 10 x^3 - 15 x^4 + 6 x^5 with x = t / T, and its time derivatives."""
    x = t / T
    s = 10 * x**3 - 15 * x**4 + 6 * x**5
    sd = (30 * x**2 - 60 * x**3 + 30 * x**4) / T
    sdd = (60 * x - 180 * x**2 + 120 * x**3) / T**2
    return s, sd, sdd


def _platform_path(n: int = 401, T: float = 1.0) -> Target:
    t = np.linspace(0.0, T, n)
    s, sd, sdd = _quintic(t, T)
    z0, z1 = 0.02 - 0.03j, -0.05 + 0.06j
    a0, a1 = math.radians(-10), math.radians(25)
    return Target(
        "platform",
        t,
        z0 + (z1 - z0) * s,
        a0 + (a1 - a0) * s,
        velocity=(z1 - z0) * sd,
        acceleration=(z1 - z0) * sdd,
        omega=(a1 - a0) * sd,
        alpha=(a1 - a0) * sdd,
    )


def test_3rpr_closed_form_from_the_platform_pose() -> None:
    m = rpr3()
    tg = _platform_path()
    sol = inverse(m, tg)
    assert sol.route == "closed form" and sol.q.shape == (401, 3)
    mo = sol.motion
    for j in m.joints:
        assert np.max(joint_gap(m, mo, j.name)) < 1e-14, j.name
    # independent: leg i's slide = |P_i - B_i| - pin (in-line guide, pin 0.1 m)
    plat = m.body("platform")
    ground = m.body("ground")
    for k in (1, 2, 3):
        p = complex(*plat.point(f"P{k}"))
        b = complex(*ground.point(f"B{k}"))
        pw = tg.position + p * np.exp(1j * tg.angle)
        assert np.max(np.abs(sol.q[:, k - 1] - (np.abs(pw - b) - 0.1))) < 1e-14
    # the platform is where it was asked to be
    assert np.max(np.abs(mo["platform"].origin - tg.position)) < 1e-15
    # velocities and accelerations against finite differences in time
    dt = tg.t[1] - tg.t[0]
    fd_v = np.gradient(sol.q, dt, axis=0, edge_order=2)
    fd_a = (sol.q[2:] - 2 * sol.q[1:-1] + sol.q[:-2]) / dt**2
    assert np.max(np.abs(sol.qd - fd_v)) < 1e-4 * np.max(np.abs(sol.qd))
    assert np.max(np.abs(sol.qdd[1:-1] - fd_a)) < 1e-3 * np.max(np.abs(sol.qdd))


def test_3rpr_is_not_a_forward_chain_of_dyads() -> None:
    with pytest.raises(DesignError) as e:
        decompose(rpr3())
    assert "prismatic inputs (s1, s2, s3)" in str(e.value)


def test_3rpr_unreachable_pose_names_the_time_and_the_pose() -> None:
    """Guides 30 mm beside the base pivots: a platform pivot cannot come closer to its base
    pivot than 30 mm. Drive the platform so that P1 lands on B1 at t = 1 s."""
    m = rpr3(offset=0.03)
    t = np.linspace(0.0, 1.0, 101)
    b1 = complex(*m.body("ground").point("B1"))
    p1 = complex(*m.body("platform").point("P1"))
    z = np.linspace(0.0, 1.0, 101) * (b1 - p1)  # platform angle 0: P1 at z + p1
    with pytest.raises(InverseFailure) as e:
        inverse(m, Target("platform", t, z, np.zeros(101)))
    msg = str(e.value)
    assert "unreachable" in msg and "RPR group closed at joint s1" in msg, msg
    assert e.value.time > 0.7 and f"t = {e.value.time:.6g} s" in msg, msg
    assert "m of platform at (" in msg and "angle 0 deg" in msg, msg


def test_3rpr_singular_pose_is_named() -> None:
    """With the guide offset h, leg 1 is singular where |P1 - B1| = h (its pins at the
    closest approach): pose the platform exactly there at t = 0.5 s."""
    h = 0.03
    m = rpr3(offset=h)
    b1 = complex(*m.body("ground").point("B1"))
    p1 = complex(*m.body("platform").point("P1"))
    # upper1's pin P is 0.1 m along the guide from S: P1 = B1 + h i e^{i phi} + s e^{i phi}
    # with s = -0.1 at the closest approach along the guide, lower1 at angle 0
    z_sing = b1 + (1j * h) - p1
    z = np.array([0.0, z_sing, 0.0])
    with pytest.raises(InverseFailure) as e:
        inverse(m, Target("platform", np.array([0.0, 0.5, 1.0]), z, np.zeros(3)))
    msg = str(e.value)
    assert "singular" in msg and "t = 0.5 s" in msg and "s1" in msg, msg


def test_fivebar_newton_puts_the_output_point_on_a_path() -> None:
    m = fivebar()
    # a circle of the output point P inside both legs' annuli (|P - O1| and |P - O2| in
    # [0.14, 0.24] m), 1 turn in 1 s; Newton starts from the initial crank angles
    t = np.linspace(0.0, 1.0, 201)
    c = 0.1 - 0.17j
    w = 2 * math.pi
    z = c + 0.02 * np.exp(1j * w * t)
    tg = Target(
        "link1",
        t,
        z,
        point=0.2 + 0j,
        velocity=1j * w * (z - c),
        acceleration=-(w**2) * (z - c),
    )
    sol = inverse(m, tg)
    assert sol.route == "Newton" and 1 <= sol.iterations <= 10
    x = sol.motion["link1"].point(0.2 + 0j)
    assert np.max(np.abs(x[0] - z)) < 1e-12
    assert np.max(np.abs(x[1] - tg.velocity)) < 1e-9 * w * 0.02
    assert np.max(np.abs(x[2] - tg.acceleration)) < 1e-9 * w**2 * 0.02
    # the forward kinematics from the solved inputs closes the loop at P
    assert np.max(joint_gap(m, sol.motion, "P")) < 1e-14
    # continuous branch: inputs change little between samples (after the first)
    assert np.max(np.abs(np.diff(sol.q, axis=0))) < 0.1


def test_fivebar_unreachable_point_names_the_time() -> None:
    m = fivebar()
    t = np.linspace(0.0, 1.0, 51)
    mo0 = solve(m, np.array([[i.angle0 for i in m.inputs]]))
    p0 = complex(mo0["link1"].point(0.2 + 0j)[0][0])
    z = p0 + 1j * 0.5 * t  # 0.5 m straight up: beyond the reach r1 + l1 = 0.26 m
    with pytest.raises(InverseFailure) as e:
        inverse(m, Target("link1", t, z, point=0.2 + 0j))
    msg = str(e.value)
    assert "unreachable" in msg and f"t = {e.value.time:.6g} s" in msg, msg
    assert 0.0 < e.value.time < 1.0


def test_a_point_does_not_fix_three_inputs() -> None:
    m = rpr3()
    with pytest.raises(InverseFailure) as e:
        inverse(m, Target("platform", np.zeros(1), np.zeros(1, complex)))
    assert "does not fix the 3 inputs" in str(e.value)
