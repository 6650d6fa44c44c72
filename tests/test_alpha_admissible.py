"""Which alpha an added Assur group admits: the printed ranges lie inside the admissible
set (rounded inwards), every k^2 is realisable by a real link (at least l^2/12, a uniform
slender bar), the group keeps its transmission-angle margin over the motion, and the
optimiser picks only admissible designs."""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.kinematics import solve
from compiler.model.dynamics import input_torque
from compiler.studies.alpha import EDGE_TOL, admissible_ranges, build_study
from compiler.studies.alpha_report import check_alpha, fmt_ranges
from tests.builders import fourbar
from tests.test_assur import requests, rrp, rrr, run

RANGE = re.compile(r"(-?[\d.]+) deg to (-?[\d.]+) deg")


def _printed(text: str) -> list[tuple[float, float]]:
    return [(float(a), float(b)) for a, b in RANGE.findall(text)]


@pytest.mark.parametrize("kind", ["RRR", "RRP"])
@pytest.mark.parametrize("margin_deg", [2.0, 2.03, 2.05, 2.07, 5.0, 10.0, 10.04])
def test_printed_admissible_ranges_lie_inside_the_admissible_set(
    kind: str, margin_deg: float
) -> None:
    cfg = replace(rrr() if kind == "RRR" else rrp(), singularity_margin=math.radians(margin_deg))
    study = build_study(fourbar(), cfg, requests("link5" if kind == "RRR" else "link4"))
    ranges = admissible_ranges(study)
    assert ranges
    printed = _printed(fmt_ranges(ranges))
    assert len(printed) == len(ranges)
    for (lo, hi), (a, b) in zip(printed, ranges, strict=True):
        ends = np.radians([lo, hi if hi >= lo else hi + 360.0])
        assert study.admissible(ends).all(), (margin_deg, lo, hi)
        # the refined edges are admissible and within EDGE_TOL of an inadmissible alpha
        assert study.admissible(np.array([a, b])).all()
        assert not study.admissible(np.array([a - 2 * EDGE_TOL, b + 2 * EDGE_TOL])).any()


def test_alpha_just_outside_the_range_is_rejected_with_a_range_that_excludes_it() -> None:
    cfg = replace(rrp(), singularity_margin=math.radians(2.05))
    study = build_study(fourbar(), cfg, requests("link4"))
    (lo, _), _ = admissible_ranges(study)
    alpha = lo - 1e-4  # inadmissible, 0.006 deg outside the true edge
    with pytest.raises(DesignError) as e:
        check_alpha(fourbar(), study, None, alpha)
    msg = e.value.diagnostics[0].message
    printed = _printed(msg.split("admissible alpha:")[1])
    assert printed, msg  # the message gives the admissible ranges
    for a, b in printed:
        assert not a <= math.degrees(alpha) <= b, msg


def test_radius_of_gyration_below_a_uniform_bar_is_rejected() -> None:
    # alpha = 320 deg: C, P2, P3 stay clear and k4^2 = 0.024 m^2 > 0, but link4 (0.8 m)
    # as a uniform bar already has k^2 = 0.8^2/12 = 0.0533 m^2
    cfg = rrr(320.0)
    study = build_study(fourbar(), cfg, requests("link5"))
    a = np.radians([320.0])
    assert 0 < study.k_squared(a)["link4"][0] < 0.8**2 / 12
    with pytest.raises(DesignError, match=r"link4 .*uniform slender bar"):
        check_alpha(fourbar(), study, None, math.radians(320.0))


def _least_transmission_sin(state) -> float:  # type: ignore[no-untyped-def]
    m = state.mechanism
    th = m.input.angle0 + np.linspace(0, 2 * np.pi, 3600, endpoint=False)
    mo = solve(m, th)
    (middle,) = [j for j in mo.conditioning if j not in ("B",)]
    return float(mo.conditioning[middle].min())


@pytest.mark.parametrize("cfg", [rrr(None), rrp(None)], ids=["RRR", "RRP"])
def test_optimised_design_is_realisable_and_keeps_its_margin(cfg) -> None:  # type: ignore[no-untyped-def]
    state = run(cfg)
    st = state.study
    assert st is not None and st.optimum is not None
    m = state.mechanism
    links = {cfg.link.name: cfg.link, cfg.other.name: cfg.other}
    values = {r.name: r.value for r in state.derivation.results}
    for b in (cfg.link.name, cfg.other.name) if cfg.kind == "RRR" else (cfg.link.name,):
        link = links[b]
        k2 = m.body(b).inertia / link.mass
        assert k2 >= link.length**2 / 12
        bare, added = values[f"inertia.{b}.bare_link"], values[f"inertia.{b}.added_disc"]
        assert bare == pytest.approx(link.mass * link.length**2 / 12, rel=1e-12)
        assert added >= 0
        assert bare + added == pytest.approx(m.body(b).inertia, rel=1e-12)
    # the transmission angle measured on the balanced six-bar's motion
    assert _least_transmission_sin(state) >= math.sin(cfg.singularity_margin) * (1 - 1e-6)
    # the optimiser's pick is no worse than any admissible grid value
    ok = st.admissible & np.isfinite(st.peak_torque)
    assert ok.sum() >= 5
    th = m.input.angle0 + np.linspace(0, 2 * np.pi, 90, endpoint=False)
    best = float(np.abs(input_torque(m, solve(m, th))).max())
    assert 0 < best <= st.peak_torque[ok].min() * (1 + 1e-9)
    assert not st.admissible[~st.geometric].any()


def test_the_band_edge_is_where_the_transmission_angle_reaches_the_margin() -> None:
    cfg = rrp(None)
    study = build_study(fourbar(), cfg, requests("link4"))
    lo = study.band[1][0]
    six = study.design(lo + 1e-6)
    th = six.input.angle0 + np.linspace(0, 2 * np.pi, 3600, endpoint=False)
    c = solve(six, th).conditioning[study.names.joint_middle].min()
    assert c == pytest.approx(math.sin(cfg.singularity_margin), rel=1e-4)


def test_the_unrealisable_second_rrr_band_is_not_admissible() -> None:
    study = build_study(fourbar(), rrr(None), requests("link5"))
    ranges = admissible_ranges(study)
    # only the band around 120-180 deg: in 300-10 deg link4 would need k < l4/sqrt(12)
    assert len(ranges) == 1
    lo, hi = ranges[0]
    assert 100 < math.degrees(lo) < math.degrees(hi) < 200
