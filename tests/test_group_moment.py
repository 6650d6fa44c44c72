"""The moment balancing derived on the angular-momentum builder (compiler/symbolic/
group_moment.py) against the four-bar formulas it replaced (the dynamic substitution of
each link by two point masses plus a residual inertia, written per group kind): the same
I3 and radii of gyration within 1e-9 relative, at fixed and optimised alpha."""

from __future__ import annotations

import math

import numpy as np
import pytest

from compiler.ir.config import AssurGroupConfig
from compiler.kinematics.four_bar import as_complex, four_bar
from compiler.studies.alpha import build_study
from compiler.symbolic.group_moment import moment_model
from compiler.symbolic.subs import floats
from tests.builders import fourbar
from tests.test_assur import requests, rrp, rrr, run


def _typed_in(state, cfg: AssurGroupConfig) -> tuple[float, dict[str, float]]:  # type: ignore[no-untyped-def]
    """I3 and the k^2 from the per-mechanism formulas (I4 = -I3, I5 = I3 for RRR;
    I4 = I3 for RRP, with the load m4 + m5 + m_cw3 at D)."""
    six = state.mechanism
    fb = four_bar(state.original, cfg.attach_to)
    cw = {c.body: c for c in six.counterweights}
    rocker, coupler = six.body(fb.rocker), six.body(fb.coupler)
    link, other = cfg.link, cfg.other
    m2, m3, m4, m5 = coupler.mass, rocker.mass, link.mass, other.mass
    r3 = abs(as_complex(rocker.com) - fb.p_c)

    def icw(body: str) -> float:
        c = cw.get(body)
        return c.mass * c.radius**2 + c.inertia if c else 0.0

    base = m3 * r3**2 + rocker.inertia + icw(fb.rocker) + m2 * fb.r2 / fb.l2 * fb.l3**2
    l4, r4 = link.length, link.com
    if cfg.kind == "RRR":
        i3 = base + m4 * (l4 - r4) / l4 * other.length**2
        k4 = (-i3 / m4) - r4**2 + r4 * l4
        k5 = (i3 - icw(other.name) - m4 * r4 / l4 * other.length**2) / m5 - other.com**2
        return i3, {link.name: k4, other.name: k5}
    mcw3 = cw[link.name].mass if link.name in cw else 0.0
    i3 = base + (m4 + m5 + mcw3) * l4**2
    k4 = (i3 - m5 * l4**2 - icw(link.name)) / m4 - r4**2
    return i3, {link.name: k4}


@pytest.mark.parametrize(
    "cfg", [rrr(164.0), rrr(None), rrp(240.0), rrp(None)], ids=["RRR", "RRR-opt", "RRP", "RRP-opt"]
)
def test_builder_reproduces_the_typed_in_terms(cfg: AssurGroupConfig) -> None:
    state = run(cfg)
    six = state.mechanism
    fb = four_bar(state.original, cfg.attach_to)
    mm = moment_model(six, fb, cfg)
    vals = floats({i.symbol: i.value for i in mm.symbols.values() if i.value is not None})
    i3_ref, k_ref = _typed_in(state, cfg)
    assert float(mm.inertias["I3"].xreplace(vals)) == pytest.approx(i3_ref, rel=1e-9)
    assert set(mm.k_squared) == set(k_ref)
    for b, k in k_ref.items():
        assert float(mm.k_squared[b].xreplace(vals)) == pytest.approx(k, rel=1e-9)
        assert six.body(b).inertia / six.body(b).mass == pytest.approx(k, rel=1e-9)


def test_reference_figures() -> None:
    """RRR at 164 deg: I3 = 0.12285, k4^2 = 0.07810, k5^2 = 0.02129 (the pass's results);
    RRP at 210 deg: m_cw2 = 0.51764, k4^2 = 0.36803 (the alpha study on the builder)."""
    state = run(rrr(164.0))
    res = {r.name: r.value for r in state.derivation.results}  # type: ignore[union-attr]
    assert res["inertia.I3"] == pytest.approx(0.12285, abs=5e-6)
    assert res["radius_of_gyration_squared.link4"] == pytest.approx(0.07810, abs=5e-6)
    assert res["radius_of_gyration_squared.link5"] == pytest.approx(0.02129, abs=5e-6)
    study = build_study(fourbar(), rrp(210.0), requests("link4"))
    a = np.radians([210.0])
    assert study.masses(a)["rocker"][0] == pytest.approx(0.51764, abs=5e-6)
    assert study.k_squared(a)["link4"][0] == pytest.approx(0.36803, abs=5e-6)
    assert not math.isnan(study.k_squared(a)["link4"][0])


def test_a_wrong_identity_does_not_reproduce_them(monkeypatch: pytest.MonkeyPatch) -> None:
    """The kinematic identity matters: with theta4 = theta3 + const instead of the
    Scott-Russell theta4 = -theta3 + const, k4^2 comes out different."""
    from compiler.symbolic import group_moment

    cfg = rrp(240.0)
    state = run(cfg)
    fb = four_bar(state.original, cfg.attach_to)
    wrong = ("link", lambda rocker, link, other: rocker)
    monkeypatch.setitem(group_moment.KINEMATIC_IDENTITIES, "RRP", wrong)
    mm = moment_model(state.mechanism, fb, cfg, check=False)
    vals = floats({i.symbol: i.value for i in mm.symbols.values() if i.value is not None})
    _, k_ref = _typed_in(state, cfg)
    assert abs(float(mm.k_squared["link4"].xreplace(vals)) - k_ref["link4"]) > 1e-3
