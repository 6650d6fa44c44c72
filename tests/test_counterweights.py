"""Counterweight synthesis: the paper's numbers, and the shaking force of the balanced
design evaluated by the kinematics engine (independent of the symbolic derivation)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.ir.config import CounterweightRequest as Req
from compiler.kinematics import solve
from compiler.model.dynamics import inertial
from compiler.passes.counterweights import synthesize
from tests.builders import fourbar, slider_crank

TURN = np.linspace(0, 2 * np.pi, 360, endpoint=False)


def _ratio(orig, bal) -> float:  # type: ignore[no-untyped-def]
    f0 = np.abs(inertial(orig, solve(orig, TURN)).force).max()
    f1 = np.abs(inertial(bal, solve(bal, TURN)).force).max()
    return float(f1 / f0)


def test_fourbar_counterweights_match_paper_section_2_3_1() -> None:
    m = fourbar()
    bal, deriv = synthesize(m, (Req("crank", radius=0.1), Req("rocker", radius=0.25)))
    cw = {c.body: c for c in bal.counterweights}
    # Briot & Arakelian 2016, section 2.3.1: r_cw1 = -0.1 m, m_cw1 = 2 kg (eq. 23).
    assert cw["crank"].mass == pytest.approx(2.0, rel=1e-12)
    assert cw["crank"].position == pytest.approx((-0.1, 0.0), abs=1e-12)
    # eq. (5) with the counterweight: m3 r3 + m_cw3 r_cw3 = -m2 r2 l3 / l2 -> 1 kg at 0.25 m
    assert cw["rocker"].mass == pytest.approx(1.0, rel=1e-12)
    assert all(c.agrees for c in deriv.comparisons)
    assert _ratio(m, bal) < 1e-12


def test_slider_crank_counterweights_match_eq_75() -> None:
    m = slider_crank()
    bal, deriv = synthesize(m, (Req("crank", radius=0.08), Req("rod", radius=0.1)))
    cw = {c.body: c for c in bal.counterweights}
    # eq. (75) with ratios: r_cw2 = -0.1/0.35, r2 = 0.12/0.35, m3 = 0.5
    mcw2 = (0.6 * 0.12 / 0.35 + 0.5) / (0.1 / 0.35)
    mcw1 = (0.8 * 0.04 / 0.1 + 0.6 + mcw2 + 0.5) / (0.08 / 0.1)
    assert cw["rod"].mass == pytest.approx(mcw2, rel=1e-12)
    assert cw["crank"].mass == pytest.approx(mcw1, rel=1e-12)
    assert [c.agrees for c in deriv.comparisons] == [True, True]
    assert _ratio(m, bal) < 1e-12


def test_mass_given_solves_radius() -> None:
    m = fourbar()
    bal, _ = synthesize(m, (Req("crank", mass=4.0), Req("rocker", radius=0.25)))
    cw = {c.body: c for c in bal.counterweights}
    assert cw["crank"].radius == pytest.approx(0.05, rel=1e-12)
    assert _ratio(m, bal) < 1e-12


def test_off_axis_centre_of_mass_gets_a_turned_counterweight() -> None:
    from dataclasses import replace

    m = fourbar()
    bodies = tuple(replace(b, com=(0.1, 0.03)) if b.name == "crank" else b for b in m.bodies)
    m = replace(m, bodies=bodies)
    bal, _ = synthesize(m, (Req("crank", radius=0.1), Req("rocker", radius=0.25)))
    cw = {c.body: c for c in bal.counterweights}
    angle = math.degrees(math.atan2(cw["crank"].position[1], cw["crank"].position[0]))
    assert angle != pytest.approx(180.0, abs=1.0)
    assert _ratio(m, bal) < 1e-12


def test_wrong_bodies_cannot_balance() -> None:
    with pytest.raises(DesignError, match="cannot cancel the shaking force"):
        synthesize(fourbar(), (Req("crank", radius=0.1),))


@pytest.mark.parametrize("request_", [Req("crank", radius=1e-320), Req("crank", mass=1e-320)])
def test_a_counterweight_that_would_not_be_a_finite_number_is_a_design_error(
    request_: Req,
) -> None:
    """Below the loader's range (it refuses 1e-320), the pass refuses it too."""
    with pytest.raises(DesignError, match="not a finite number"):
        synthesize(fourbar(), (request_, Req("rocker", radius=0.25)))


def test_the_momentum_synthesis_checks_the_symbolic_masses() -> None:
    """The exact counterweight masses are re-solved by the momentum synthesis (the numeric
    model at sampled states); a mass off by 1e-6 is caught as an internal error."""
    from dataclasses import replace

    from compiler.passes.base import PassOrderError
    from compiler.passes.counterweights import check_by_synthesis

    m = fourbar()
    reqs = (Req("crank", radius=0.1), Req("rocker", radius=0.25))
    bal, _ = synthesize(m, reqs)
    placed = list(bal.counterweights)
    check_by_synthesis(m, reqs, placed)  # the design as synthesised passes
    wrong = [replace(placed[0], mass=placed[0].mass * (1 + 1e-6)), *placed[1:]]
    with pytest.raises(PassOrderError, match="counterweight masses differ"):
        check_by_synthesis(m, reqs, wrong)
