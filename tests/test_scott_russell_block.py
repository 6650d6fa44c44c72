"""The Scott-Russell block (section 3.2.1): two counterweights and the rod's inertia
balance it completely without a counter-rotation, over a full crank turn through the
change point; the same slider-crank with a != 0 needs two counter-rotations (strategy
counter-rotations, compiled by the pipeline)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from compiler.block.scott_russell_block import UNKNOWNS, ScottRussell, balance, momentum_terms

SR = ScottRussell(0.25, (1.09, 1.1, 0.37), 0.00738, (0.5, 0.5), (-0.5, -1.0))
DATA = Path(__file__).resolve().parent / "data"


def test_full_turn_any_speed() -> None:
    v = balance(SR)
    theta = np.linspace(0.0, 2 * np.pi, 721)  # through 90 and 270 deg, the change points
    omega = np.random.default_rng(1).standard_normal(theta.size) * 20.0
    L0, H0, dL, dH = momentum_terms(SR, theta, omega)
    x = np.array([v[u] for u in UNKNOWNS])
    assert np.max(np.abs(L0 + dL @ x)) < 1e-9 * np.max(np.abs(L0))
    assert np.max(np.abs(H0 + dH @ x)) < 1e-9 * np.max(np.abs(H0))
    # without the inertia condition (the rod's inertia 0) the moment remains
    x0 = x.copy()
    x0[UNKNOWNS.index("I_S2")] = 0.0
    assert np.max(np.abs(H0 + dH @ x0)) > 0.1 * np.max(np.abs(H0))


def test_eqs_75_and_79() -> None:
    v = balance(SR)
    m1, m2, m3, l2 = 1.09, 1.1, 0.37, 0.25**2
    assert v["m_cw2"] == pytest.approx((m2 * 0.5 + m3) / 1.0, rel=1e-9)
    assert v["m_cw1"] == pytest.approx((m1 * 0.5 + m2 + v["m_cw2"] + m3) / 0.5, rel=1e-9)
    left = 0.00738 + (m1 * 0.25 + v["m_cw1"] * 0.25 + m2 + v["m_cw2"] + m3) * l2
    corrected = left - (m2 * 0.25 + v["m_cw2"] * 1.0 + m3) * l2  # m_cw2 r_cw2^2 (eq. 86)
    printed = left - (m2 * 0.25 + v["m_cw1"] * 0.25 + m3) * l2  # m_cw1 r_cw1^2 (eq. 79)
    assert v["I_S2"] == pytest.approx(corrected, rel=1e-9)
    assert abs(v["I_S2"] - printed) > 0.1 * v["I_S2"]


def test_conventional_offset_slider_crank_needs_two_counter_rotations() -> None:
    from compiler.pipeline import load_and_compile

    r = load_and_compile(str(DATA / "slider_crank_offset_conventional.yaml"))
    discs = r.balanced.counter_rotations
    assert len(discs) == 2 and all(d.inertia > 0 for d in discs)
    assert len(r.balanced.counterweights) == 2
    assert [s.name for s in r.stages] == ["original", "counterweights", "balanced"]
