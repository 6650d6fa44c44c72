"""3-RPR with an idler loop: counterweights and counter-rotations from the momentum of the
whole robot, reactionless at random states; the paper's printed values compared."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from compiler.robots.idler_loop import (
    UNKNOWNS,
    IdlerLink,
    RobotDesignError,
    State,
    balance,
    inverse,
    momentum_terms,
    paper_robot,
    random_states,
)

P0, PHI0 = 0.05 + 0j, 0.0


def _momenta(robot, values, states):
    k = inverse(robot, states)
    L0, H0, dL, dH = momentum_terms(robot, k)
    x = np.array([values[u] for u in UNKNOWNS])
    return L0, H0, L0 + dL @ x, H0 + dH @ x


def test_reactionless_at_random_states_not_used_in_the_solve() -> None:
    robot = paper_robot(r1=0.5, rcw2=1.5)
    b = balance(robot, P0, PHI0)
    st = random_states(P0, PHI0, 500, seed=12345, spread=0.03, twist=3.0)
    L0, H0, L, H = _momenta(robot, b.values, st)
    assert np.max(np.abs(L)) < 1e-9 * np.max(np.abs(L0))
    assert np.max(np.abs(H)) < 1e-9 * np.max(np.abs(H0))
    # counterweights only (no disc): the force vanishes, the moment does not
    cw_only = dict(b.values, I_cr1=0.0, I_cr2=0.0, I_cr3=0.0, I_cr4=0.0)
    _, _, L, H = _momenta(robot, cw_only, st)
    assert np.max(np.abs(L)) < 1e-9 * np.max(np.abs(L0))
    assert np.max(np.abs(H)) > 1.0 * np.max(np.abs(H0))


def test_against_the_papers_printed_values() -> None:
    """Section 3.1.2 with r1 = 0.5 (the printed m_cw1 = 0.75 kg implies it) and the second
    counterweight beyond C_i (r_cw2 = 1.5): m_cw1, m_cw2 as printed; m_cw5 and m_cw6 are
    the printed values exchanged (eq. 65 as printed, exact); I_cr2 = I_p + 3 (m2 + m_cw2)
    l_CP^2; I_cr3 = K6 + 2 I_cr2 and I_cr4 = K5 + 2 I_cr3 (eq. 69)."""
    v = balance(paper_robot(r1=0.5, rcw2=1.5), P0, PHI0).values
    assert v["m_cw1"] == pytest.approx(0.75, rel=1e-9)
    assert v["m_cw2"] == pytest.approx(0.37, rel=1e-9)
    m_plat = 3 * (0.37 + 0.37) + 1.0
    assert v["m_cw6"] == pytest.approx((m_plat + 0.47 * 0.5) / 0.5, rel=1e-9)
    assert v["m_cw5"] == pytest.approx((m_plat + 0.42 * 0.5 + 0.47 + v["m_cw6"]) / 0.5, rel=1e-9)
    assert v["I_cr2"] == pytest.approx(0.00436 + 3 * 0.74 * 0.1**2, rel=1e-9)
    k6 = 0.00146 + (0.47 * 0.25 + v["m_cw6"] * 0.25 + m_plat) * 0.1581**2
    assert v["I_cr3"] == pytest.approx(k6 + 2 * v["I_cr2"], rel=1e-9)
    k1 = 0.00344 + 0.00025 + (0.75 * 0.25 + 0.75 * 0.25 + 0.37 * 0.25 + 0.37 * 0.25) * 0.05**2
    assert v["I_cr1"] == pytest.approx(k1, rel=1e-9)


def test_papers_counterweight_side_is_infeasible() -> None:
    with pytest.raises(RobotDesignError, match="m_cw2 would be negative"):
        balance(paper_robot(r1=2.0, rcw2=-0.5), P0, PHI0)


def test_other_dimensions_same_derivation() -> None:
    """A 3-RPR of other dimensions (base 0.5 m, platform 0.08 m, heavier links, idler
    0.2/0.25 m, off-centre E) balances through the same derivation."""
    r = paper_robot(r1=0.5, rcw2=1.5)
    ang = [math.radians(a) for a in (-80.0, 40.0, 160.0)]
    r = replace(
        r,
        base=tuple(0.5 * complex(math.cos(t), math.sin(t)) for t in ang),
        platform=tuple(0.08 * complex(math.cos(t), math.sin(t)) for t in ang),
        platform_mass=2.3,
        platform_inertia=0.011,
        pivot_e=-0.05 + 0.02j,
        link5=IdlerLink(0.6, 0.002, 0.2, 0.4, -0.6),
        link6=IdlerLink(0.5, 0.0018, 0.25, 0.45, -0.7),
        disc_mass=0.2,
    )
    p0 = 0.1 + 0.05j
    b = balance(r, p0, 0.2)
    st = random_states(p0, 0.2, 300, seed=99)
    L0, H0, L, H = _momenta(r, b.values, st)
    assert np.max(np.abs(L)) < 1e-9 * np.max(np.abs(L0))
    assert np.max(np.abs(H)) < 1e-9 * np.max(np.abs(H0))


def test_out_of_reach_pose_is_refused() -> None:
    robot = paper_robot(r1=0.5, rcw2=1.5)
    far = State(np.array([0.5 + 0j]), np.array([0.0]), np.array([0j]), np.array([0.0]))
    with pytest.raises(RobotDesignError, match="reach"):
        inverse(robot, far)
