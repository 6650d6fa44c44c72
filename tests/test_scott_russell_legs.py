"""3-RPR with Scott-Russell legs (sections 3.2.2-3.2.4): from the momentum of the whole
robot, four counterweights per leg, link 2's inertia (the inertia condition) and one
counter-rotation per leg; reactionless at fresh random states."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from compiler.robots.idler_loop import RobotDesignError, random_states
from compiler.robots.scott_russell_legs import UNKNOWNS, balance, momentum_terms, paper_robot

P0, PHI0 = 0.05 + 0j, math.radians(15)


def _check(robot, values, p0, phi0) -> tuple[float, float]:
    st = random_states(p0, phi0, 400, seed=4242, spread=0.03, twist=2.0)
    L0, H0, dL, dH = momentum_terms(robot, st)
    x = np.array([values[u] for u in UNKNOWNS])
    return (
        float(np.max(np.abs(L0 + dL @ x)) / np.max(np.abs(L0))),
        float(np.max(np.abs(H0 + dH @ x)) / np.max(np.abs(H0))),
    )


def test_reactionless_at_fresh_random_states() -> None:
    robot = paper_robot(r4=0.5)
    v = balance(robot, P0, PHI0).values
    lr, hr = _check(robot, v, P0, PHI0)
    assert lr < 1e-9 and hr < 1e-9
    no_disc = dict(v, I_cr=0.0)
    lr, hr = _check(robot, no_disc, P0, PHI0)
    assert lr < 1e-9 and hr > 0.1


def test_values_and_the_inertia_condition() -> None:
    """r4 = 0.5 (the printed m_cw4 = 0.75 kg = m4 r4 / 0.5 implies it; r4 = 4 gives 6 kg).
    The derived conditions: the piston's counterweight vanishes (r3 = 0), the platform's
    m_p/3 rides at each C_i, and I_S2 meets eq. (88)'s inertia condition (with
    m_cw2 r_cw2^2 in the second bracket, as eq. (86) prints it; eq. (79) prints
    m_cw1 r_cw1^2 there)."""
    v = balance(paper_robot(r4=0.5), P0, PHI0).values
    m1, m2, m3, m4, mpi, ll = 1.09, 1.1, 0.37, 0.75, 1.0 / 3, 0.25
    assert v["m_cw4"] == pytest.approx(m4 * 0.5 / 0.5, rel=1e-9)
    assert v["m_cw3"] == pytest.approx(0.0, abs=1e-9)
    assert v["m_cw2"] == pytest.approx((m2 * 0.5 + m3 + mpi) / 1.0, rel=1e-9)
    assert v["m_cw1"] == pytest.approx((m1 * 0.5 + m2 + v["m_cw2"] + m3 + mpi) / 0.5, rel=1e-9)
    i_s2 = (
        0.00738
        + (m1 * 0.25 + v["m_cw1"] * 0.25 + m2 + v["m_cw2"] + m3 - m2 * 0.25 - v["m_cw2"] - m3)
        * ll**2
    )
    assert v["I_S2"] == pytest.approx(i_s2, rel=1e-9)
    assert balance(paper_robot(r4=4.0), P0, PHI0).values["m_cw4"] == pytest.approx(6.0)


def test_platform_must_be_three_point_masses() -> None:
    robot = replace(paper_robot(r4=0.5), platform_inertia=0.02)
    with pytest.raises(RobotDesignError, match="eq. 87"):
        balance(robot, P0, PHI0)


def test_other_dimensions() -> None:
    ang = [math.radians(t) for t in (-100.0, 20.0, 140.0)]
    robot = replace(
        paper_robot(r4=0.5),
        base=tuple(0.4 * complex(math.cos(t), math.sin(t)) for t in ang),
        platform=tuple(0.12 * complex(math.cos(t), math.sin(t)) for t in ang),
        link=0.2,
        platform_mass=1.8,
        platform_inertia=1.8 * 0.12**2,
        m=(0.9, 1.3, 0.5, 0.6),
    )
    v = balance(robot, 0.02 + 0.01j, 0.3).values
    lr, hr = _check(robot, v, 0.02 + 0.01j, 0.3)
    assert lr < 1e-9 and hr < 1e-9
