"""Assur-group balancing (Briot & Arakelian 2016, section 2) on the paper's data: the
printed counterweights, the reference values of docs/papers.md R1, exact force and moment
cancellation along the motion (kinematics engine), and the feasibility errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.ir.config import (
    AddedLink,
    AssurGroupConfig,
    BalanceConfig,
    CounterweightRequest,
    LoadedSpec,
    VerifyConfig,
)
from compiler.kinematics import solve
from compiler.model.dynamics import inertial, input_torque
from compiler.passes.assembly import AssemblyPass
from compiler.passes.assur_group import AssurGroupInsertion
from compiler.passes.base import State
from compiler.passes.counterweights import CounterweightBalancing
from compiler.passes.moment_balancing import MomentBalancing
from compiler.studies.alpha import build_study
from compiler.studies.alpha_report import check_alpha
from tests.builders import fourbar

TURN = np.linspace(0, 2 * np.pi, 360, endpoint=False)


def rrr(alpha_deg: float | None = 164.0, m4: float = 1.5) -> AssurGroupConfig:
    return AssurGroupConfig(
        "RRR",
        "rocker",
        AddedLink("link4", 0.8, 0.4, m4),
        AddedLink("link5", 0.25, 0.125, 1.0),
        alpha=None if alpha_deg is None else math.radians(alpha_deg),
        optimize=None if alpha_deg is not None else "peak-input-torque",
    )


def rrp(alpha_deg: float | None = 240.0) -> AssurGroupConfig:
    return AssurGroupConfig(
        "RRP",
        "rocker",
        AddedLink("link4", 0.25, 0.125, 0.35),
        AddedLink("slider5", 0.0, 0.0, 0.1),
        alpha=None if alpha_deg is None else math.radians(alpha_deg),
        optimize=None if alpha_deg is not None else "peak-input-torque",
    )


def requests(third: str) -> tuple[CounterweightRequest, ...]:
    return (
        CounterweightRequest("crank", radius=0.1),
        CounterweightRequest("rocker", radius=0.25),
        CounterweightRequest(third, radius=0.125),
    )


def run(cfg: AssurGroupConfig) -> State:
    m = fourbar()
    third = "link5" if cfg.kind == "RRR" else "link4"
    spec = LoadedSpec(
        "<test>",
        "t",
        "",
        m,
        BalanceConfig(f"assur-{cfg.kind.lower()}", requests(third), cfg),
        VerifyConfig(samples=90),
    )
    state = AssemblyPass().apply(State(spec=spec, mechanism=m))
    reqs = spec.balance.counterweights
    for p in (
        AssurGroupInsertion(cfg, reqs, spec.verify.samples),
        CounterweightBalancing(reqs),
        MomentBalancing(cfg, spec.balance.strategy),
    ):
        state = p.apply(state)
        state.mechanism.verify()
    return state


def ratios(state: State) -> tuple[float, float]:
    assert state.original is not None
    i0 = inertial(state.original, solve(state.original, TURN))
    i1 = inertial(state.mechanism, solve(state.mechanism, TURN))
    return (
        float(np.abs(i1.force).max() / np.abs(i0.force).max()),
        float(np.abs(i1.moment).max() / np.abs(i0.moment).max()),
    )


def test_rrr_paper_values_and_exact_balance() -> None:
    state = run(rrr(164.0))
    cw = {c.body: c.mass for c in state.mechanism.counterweights}
    assert cw["crank"] == pytest.approx(2.0, rel=1e-9)  # paper: m_cw1 = 2 kg
    assert cw["link5"] == pytest.approx(2.5, rel=1e-9)  # paper: m_cw3 = 2.5 kg
    assert cw["rocker"] == pytest.approx(0.34729, abs=5e-6)  # docs/papers.md R1 reference
    m = state.mechanism
    assert m.body("link4").inertia / 1.5 == pytest.approx(0.07810, abs=5e-6)
    assert m.body("link5").inertia / 1.0 == pytest.approx(0.02129, abs=5e-6)
    f, mo = ratios(state)
    assert f < 1e-12 and mo < 1e-12


def test_rrr_is_crossed_and_satisfies_eq_36() -> None:
    state = run(rrr(164.0))
    mo = solve(state.mechanism, TURN)
    # theta3' - theta4' + theta5' = 0 for the anti-parallelogram (eq. 36)
    s = mo["rocker"].omega - mo["link4"].omega + mo["link5"].omega
    assert np.max(np.abs(s)) < 1e-9 * np.max(np.abs(mo["rocker"].omega))


def test_rrp_paper_values_and_exact_balance() -> None:
    state = run(rrp(240.0))
    cw = {c.body: c.mass for c in state.mechanism.counterweights}
    assert cw["crank"] == pytest.approx(2.0, rel=1e-9)  # paper: m_cw1 = 2 kg
    assert cw["link4"] == pytest.approx(0.55, rel=1e-9)  # paper: m_cw3 = 0.55 kg
    f, mo = ratios(state)
    assert f < 1e-12 and mo < 1e-12


def test_rrp_reference_values_at_210_deg() -> None:
    # docs/papers.md R1 reference values (independent of the base length)
    study = build_study(fourbar(), rrp(210.0), requests("link4"))
    a = np.radians([210.0])
    assert study.masses(a)["rocker"][0] == pytest.approx(0.51764, abs=5e-6)
    assert study.k_squared(a)["link4"][0] == pytest.approx(0.36803, abs=5e-6)


def test_alpha_in_singular_band_is_rejected_with_range() -> None:
    with pytest.raises(DesignError, match=r"collinear.*admissible alpha: .*deg to .*deg"):
        run(rrr(90.0))


def test_negative_radius_of_gyration_squared_is_rejected() -> None:
    cfg = rrr(164.0, m4=0.2)  # k4^2 = -I3/m4 - r4^2 + r4 l4 < 0
    study = build_study(fourbar(), cfg, requests("link5"))
    with pytest.raises(DesignError, match=r"k\^2 = -.* link4 \(eq\. \(33\)\).*admissible alpha"):
        check_alpha(fourbar(), study, (), math.radians(164.0))


def test_optimized_alpha_lies_in_the_admissible_range() -> None:
    state = run(rrr(None))
    st = state.study
    assert st is not None and st.optimum is not None
    assert any(lo <= st.chosen <= hi for lo, hi in st.ranges)
    ok = st.admissible & np.isfinite(st.peak_torque)
    assert ok.sum() >= 5  # the sweep found admissible alpha to compare with
    # the refined optimum's peak torque, from the balanced design's own motion, is no
    # worse than the best admissible grid value (a broken search would land above it)
    m = state.mechanism
    th = m.input.angle0 + np.linspace(0, 2 * np.pi, 90, endpoint=False)
    peak = float(np.abs(input_torque(m, solve(m, th))).max())
    assert 0 < peak <= st.peak_torque[ok].min() * (1 + 1e-9)
    f, mo = ratios(state)
    assert f < 1e-12 and mo < 1e-12


def _spec_text(old: str, new: str) -> str:
    from pathlib import Path

    text = Path("specs/fourbar_rrr.yaml").read_text(encoding="utf-8")
    assert text.count(old) == 1
    return text.replace(old, new)


def test_alpha_that_is_neither_angle_nor_optimize_gets_one_message() -> None:
    from compiler.errors import SpecError
    from compiler.spec.loader import load_text

    with pytest.raises(SpecError) as e:
        load_text(_spec_text("alpha: 164 deg", "alpha: {optimise: peak-input-torque}"), "x.yaml")
    (d,) = e.value.diagnostics
    assert d.field == "balance.group.alpha"
    assert "expected an angle (e.g. 164 deg) or {optimize: peak-input-torque}" in d.message


def test_redundant_counterweight_is_named() -> None:
    from compiler.pipeline import compile_spec
    from compiler.spec.loader import load_text

    text = _spec_text(
        "    link5: {radius: 125 mm}", "    link5: {radius: 125 mm}\n    link4: {mass: 1 kg}"
    )
    with pytest.raises(DesignError, match=r"not determined.*link4"):
        compile_spec(load_text(text, "x.yaml"))


def test_alpha_is_normalised_to_one_turn() -> None:
    from compiler.spec.loader import load_text

    spec = load_text(_spec_text("alpha: 164 deg", "alpha: 524 deg"), "x.yaml")
    assert spec.balance.assur is not None and spec.balance.assur.alpha is not None
    assert math.degrees(spec.balance.assur.alpha) == pytest.approx(164.0)


@pytest.mark.parametrize("cfg", [rrr(164.0), rrp(240.0)], ids=["RRR", "RRP"])
def test_angular_momentum_is_the_sum_of_the_derived_inertias(cfg: AssurGroupConfig) -> None:
    """The derivation's H = I1 w1 + I3 w3 + I4 w4 (+ I5 w5), evaluated with its own I_k,
    against the angular momentum of the whole balanced mechanism from the kinematics engine
    (every body and counterweight, about O): an independent check of the builder's
    coefficients and of the group's kinematic identity."""
    from compiler.kinematics.four_bar import four_bar
    from compiler.symbolic.group_moment import moment_model
    from compiler.symbolic.subs import floats as _floats

    state = run(cfg)
    m = state.mechanism
    assert state.original is not None
    fb = four_bar(state.original, cfg.attach_to)
    mm = moment_model(m, fb, cfg)
    values = {i.symbol: i.value for i in mm.symbols.values() if i.value is not None}
    ks = {
        s.symbol: float(m.body(b).inertia / m.body(b).mass)
        for b in mm.k_squared
        for s in mm.symbols.values()
        if s.symbol.name == f"ksq_{b}"
    }
    values.update(ks)
    inertia = {k: float(v.xreplace(_floats(values))) for k, v in mm.inertias.items()}
    mo = solve(m, TURN)
    h = inertial(m, mo).angular_momentum
    h_derived = (
        inertia["I3"] * mo["rocker"].omega
        + inertia["I4"] * mo[cfg.link.name].omega
        + (inertia["I5"] * mo[cfg.other.name].omega if "I5" in inertia else 0.0)
    )
    # The derived terms cancel each other (that is the design), so measure against the
    # size of one of them; the crank's share I1 w1 is constant: compare time-varying parts.
    scale = np.max(np.abs(inertia["I3"] * mo["rocker"].omega))
    assert scale > 1.0
    diff = (h - h_derived) - np.mean(h - h_derived)
    assert np.max(np.abs(diff)) < 1e-12 * scale
    assert np.max(np.abs(h - np.mean(h))) < 1e-12 * scale  # H constant: no shaking moment
    # and the decomposition is not vacuous: with k4 off by 1% it no longer holds
    bad = h_derived + 0.01 * inertia["I4"] * mo[cfg.link.name].omega
    assert np.max(np.abs((h - bad) - np.mean(h - bad))) > 1e-4 * scale
