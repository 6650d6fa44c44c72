"""The kinematics engine against closed-form positions and differentiated positions."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.kinematics import AssemblyFailure, solve
from tests.builders import fourbar, slider_crank


def test_fourbar_positions_match_closed_form() -> None:
    m = fourbar()
    th = np.linspace(0, 2 * np.pi, 721)
    mo = solve(m, th)
    a = 0.2 * np.exp(1j * th)
    c = 0.30
    b = mo["rocker"].point(0.25 + 0j)[0]
    # Closed form: B = A + l2 e^{i psi} from the triangle A-C-B, B left of A->C
    dv = c - a
    dist = np.abs(dv)
    cos_psi = (0.27**2 + dist**2 - 0.25**2) / (2 * 0.27 * dist)
    b_ref = a + 0.27 * np.exp(1j * (np.angle(dv) + np.arccos(cos_psi)))
    assert np.max(np.abs(b - b_ref)) < 1e-14
    assert np.allclose(np.abs(b - a), 0.27, atol=1e-14, rtol=0)
    assert np.allclose(np.abs(b - c), 0.25, atol=1e-14, rtol=0)
    # left of A -> C
    assert np.all(np.imag(np.conj(c - a) * (b - a)) > 0)
    # coupler point B seen from the coupler equals the rocker's B
    assert np.max(np.abs(mo["coupler"].point(0.27 + 0j)[0] - b)) < 1e-14


@pytest.mark.parametrize("build", [fourbar, slider_crank])
def test_velocities_and_accelerations_are_derivatives(build) -> None:  # type: ignore[no-untyped-def]
    m = build()
    w = m.input.speed
    th = np.linspace(0, 2 * np.pi, 2001)[:-1]
    h = 1e-5
    mo, mp, mm = solve(m, th), solve(m, th + h), solve(m, th - h)
    for body in ("crank", "coupler" if "coupler" in mo.bodies else "rod"):
        for p in (0.05 + 0.02j,):
            x, v, a = mo[body].point(p)
            xp, xm = mp[body].point(p)[0], mm[body].point(p)[0]
            v_fd = (xp - xm) / (2 * h) * w
            a_fd = (xp - 2 * x + xm) / h**2 * w**2
            assert np.max(np.abs(v - v_fd)) < 1e-6 * np.max(np.abs(v))
            assert np.max(np.abs(a - a_fd)) < 1e-3 * np.max(np.abs(a))


def test_slider_crank_closed_form() -> None:
    m = slider_crank()
    th = np.linspace(0, 2 * np.pi, 360)
    mo = solve(m, th)
    s = np.real(mo["slider"].origin)
    s_ref = 0.1 * np.cos(th) + np.sqrt(0.35**2 - (0.1 * np.sin(th)) ** 2)
    assert np.max(np.abs(s - s_ref)) < 1e-14
    assert np.max(np.abs(np.imag(mo["slider"].origin))) < 1e-15


def test_nongrashof_crank_fails_to_turn() -> None:
    m = fourbar(l1=0.3)  # s + l = 0.25 + 0.3... crank 0.3 = base: cannot make a full turn
    with pytest.raises(AssemblyFailure):
        solve(m, np.linspace(0, 2 * np.pi, 360))


def test_throughput_smoke() -> None:
    m = fourbar()
    mo = solve(m, np.linspace(0, 2 * np.pi, 100_000))
    assert mo.theta.shape == (100_000,)
