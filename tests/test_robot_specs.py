"""The planar parallel robots of specs/rpr3_idler.yaml and specs/rpr3_scott_russell.yaml
(Briot & Arakelian 2016, sections 3.1.2 and 3.2.4) as mechanism specs: the values of the
momentum synthesis against the closed forms the paper's equations give, reactionless at
fresh states not used in the solve, the printed values compared (compiler/references/
printed_tables.py), other dimensions through the same spec, and located errors.

(Ported from the robot format's tests/test_idler_loop.py, test_scott_russell_legs.py,
test_robot_trajectory.py and test_idler_drake.py.)"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from compiler import api
from compiler.errors import CompilerError, DesignError, SpecError
from compiler.ir.mechanism import Mechanism
from compiler.model.momentum import momentum
from compiler.passes.momentum_solve import pose_states
from compiler.spec.loader import load_text

IDLER = Path("specs/rpr3_idler.yaml")
SR = Path("specs/rpr3_scott_russell.yaml")


@cache
def _compiled(path: Path) -> object:
    return api.compile(str(path))


def _values(result: object) -> dict[str, float]:
    return {v.name: v.value for v in result.derivation.results}  # type: ignore[attr-defined]


def _variant(path: Path, *edits: tuple[str, str]) -> object:
    text = path.read_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    return api.compile(load_text(text, str(path)))


def _error(path: Path, *edits: tuple[str, str]) -> CompilerError:
    with pytest.raises((DesignError, SpecError)) as e:
        _variant(path, *edits)
    return e.value


def _peaks(mech: Mechanism, states: object) -> tuple[float, float]:
    lin, ang = momentum(mech, states.motion)  # type: ignore[attr-defined]
    return float(np.max(np.abs(lin))), float(np.max(np.abs(ang)))


def _fresh_ratios(result: object, balanced: Mechanism | None = None) -> tuple[float, float]:
    """max |L|, |H| of the balanced robot over the original's at 200 seeded poses near the
    trajectory (each with three unit twists), drawn with a seed the synthesis did not use."""
    bal = balanced or result.balanced  # type: ignore[attr-defined]
    states = pose_states(bal, along=10, near=200, seed=12345)
    (l0, h0), (lb, hb) = _peaks(result.original, states), _peaks(bal, states)  # type: ignore[attr-defined]
    return lb / l0, hb / h0


def _close(a: float, b: float, rel: float = 1e-9) -> bool:
    return abs(a - b) <= rel * abs(b)


# ---- the idler loop (section 3.1.2) ---------------------------------------------------------
def test_idler_values_are_the_closed_forms_of_the_paper() -> None:
    """r1 = 0.5 and the rod's counterweight beyond C_i: m_cw1, m_cw2 as printed; m_cw5 and
    m_cw6 are the printed values exchanged (eq. 65 as printed, exact); I_cr2 = I_p + 3
    (m2 + m_cw2) l_CP^2; I_cr3 = K6 + 2 I_cr2 and I_cr4 = K5 + 2 I_cr3 (eq. 69); every leg
    gets the same value."""
    v = _values(_compiled(IDLER))
    for i in (1, 2, 3):
        assert _close(v[f"counterweight.cylinder{i}.mass"], 0.75)
        assert _close(v[f"counterweight.rod{i}.mass"], 0.37)
        k1 = 0.00344 + 0.00025 + (0.75 * 0.25 + 0.75 * 0.25 + 0.37 * 0.25 + 0.37 * 0.25) * 0.05**2
        assert _close(v[f"disc.cr1_{i}.inertia"], k1)
    m_plat = 3 * (0.37 + 0.37) + 1.0
    m_p6 = m_plat + 0.1  # the housing of disc cr2 (0.1 kg) at P on link 6
    m_cw6 = v["counterweight.link6.mass"]
    assert _close(m_cw6, (m_p6 + 0.47 * 0.5) / 0.5)
    # link 5 carries at F link 6, its counterweight and the housing of disc cr3
    assert _close(v["counterweight.link5.mass"], (m_p6 + 0.42 * 0.5 + 0.47 + m_cw6 + 0.1) / 0.5)
    i_cr2 = v["disc.cr2.inertia"]
    assert _close(i_cr2, 0.00436 + 3 * 0.74 * 0.1**2)
    k6 = 0.00146 + (0.47 * 0.25 + m_cw6 * 0.25 + m_p6) * 0.1581**2
    assert _close(v["disc.cr3.inertia"], k6 + 2 * i_cr2)
    for c in ("L_x", "L_y", "H_z"):
        assert v[f"momentum.residual.{c}"] < 1e-12


def test_idler_printed_values_are_compared_with_their_reasons() -> None:
    result = _compiled(IDLER)
    rows = {c.printed.split(" = ")[0].strip("`"): c for c in result.derivation.comparisons}  # type: ignore[attr-defined]
    assert sorted(rows) == sorted(
        ["m_cw1", "m_cw2", "m_cw5", "m_cw6", "I_cr1", "I_cr2", "I_cr3", "I_cr4"]
    )
    assert rows["m_cw1"].agrees and rows["m_cw2"].agrees
    assert not rows["m_cw5"].agrees and "exchanged" in rows["m_cw5"].note
    assert rows["I_cr2"].printed == "`I_cr2 = 0.02665 kg m^2`"
    assert rows["I_cr2"].derived == "`I_cr2 = 0.02656 kg m^2`"
    assert rows["I_cr1"].derived == "`I_cr1 = 0.00509 kg m^2` (x3)"
    assert rows["I_cr1"].reference == "sec. 3.1.2, I_cr1"
    paper = {v.name: v.paper for v in result.derivation.results}  # type: ignore[attr-defined]
    assert paper["counterweight.link5.mass"] == 6.92
    assert paper["disc.cr1_3.inertia"] == 0.01917


def test_idler_reactionless_at_fresh_states_and_counterweights_alone() -> None:
    """|L| and |H| of the balanced robot below 1e-9 of the original's at states the solve
    did not use; with the counterweights only (the discs' inertia 0) L vanishes and H
    grows beyond the original's."""
    result = _compiled(IDLER)
    lr, hr = _fresh_ratios(result)
    assert lr < 1e-9 and hr < 1e-9
    bal = result.balanced  # type: ignore[attr-defined]
    no_disc = replace(
        bal, counter_rotations=tuple(replace(d, inertia=0.0) for d in bal.counter_rotations)
    )
    lr, hr = _fresh_ratios(result, no_disc)
    assert lr < 1e-9 and hr > 1.0


def test_counterweight_stage_raises_the_moment_by_the_papers_factor() -> None:
    """Section 3.1.2: the counterweights (force balance alone, no disc) increase the peak
    shaking moment along the trajectory "by a factor 17" over the robot with the bare idler
    links (the original of the momentum strategy carries the rule's links)."""
    import json

    result = _compiled(IDLER)
    bal = result.balanced  # type: ignore[attr-defined]
    no_disc = replace(
        bal, counter_rotations=tuple(replace(d, inertia=0.0) for d in bal.counter_rotations)
    )
    stage = replace(result, balanced=no_disc)
    moment = json.loads(api.artifacts(stage)["design.json"])["shaking"]["moment"]
    assert 16.0 < moment["balanced"]["peak"] / moment["original"]["peak"] < 18.0


def test_rod_counterweight_on_the_printed_side_is_named() -> None:
    """The printed r_cw2 = -0.5 (the counterweight between A_i and C_i) cannot balance the
    moment: the message names H_z and where the rod's centre of mass would have to be."""
    e = _error(IDLER, ("rod1: {at: [25 mm", "rod1: {at: [-25 mm"))
    (d,) = e.diagnostics
    assert d.field == "mechanism.legs.bodies.rod.com"
    assert "H_z" in d.message and "rod1" in d.message


def test_platform_joints_off_the_idler_pivot_are_named_at_the_platform() -> None:
    """Issue 16, item 8, from the shipped spec: leg 3's platform joint at 140 deg (not 150;
    in leg 3's frame, -10 deg): the joints' centroid leaves P, where the idler holds the
    platform; the message names H_z at the platform's centre of mass."""
    c = f"[{100 * math.cos(math.radians(-10))!r} mm, {100 * math.sin(math.radians(-10))!r} mm]"
    e = _error(
        IDLER,
        (
            "    joints:\n      A:",
            f"    overrides:\n      3: {{points: {{platform: {{C: {c}}}}}}}\n    joints:\n      A:",
        ),
    )
    d = e.diagnostics[0]
    assert d.field == "mechanism.bodies.platform.com", d
    assert "H_z" in d.message and "the centre of mass of platform moved" in d.message


def test_other_dimensions_balance_through_the_same_spec() -> None:
    """Base 0.5 m at -80/40/160 deg, platform 0.08 m, a heavier platform, longer idler
    links, an off-centre idler pivot and disc housings of 0.2 kg: reactionless at fresh
    states."""
    result = _variant(
        IDLER,
        ("angles: [-90 deg, 30 deg, 150 deg]", "angles: [-80 deg, 40 deg, 160 deg]"),
        ("A: [350 mm, 0]", "A: [500 mm, 0]"),
        ("C: [100 mm, 0]", "C: [80 mm, 0]"),
        ("range: [50 mm, 500 mm]", "range: [50 mm, 900 mm]"),
        ("points: {E: [0 mm, 0 mm]}", "points: {E: [-50 mm, 20 mm]}"),
        (
            "mass: 1 kg\n      com: [0 mm, 0 mm]\n      inertia: 0.00436",
            "mass: 2.3 kg\n      com: [0 mm, 0 mm]\n      inertia: 0.011",
        ),
        ("length: 150 mm, mass: 0.42 kg", "length: 200 mm, mass: 0.6 kg"),
        ("length: 158.1 mm, mass: 0.47 kg", "length: 250 mm, mass: 0.5 kg"),
        ("mass: 0.1 kg}", "mass: 0.2 kg}"),
    )
    lr, hr = _fresh_ratios(result)
    assert lr < 1e-9 and hr < 1e-9


@pytest.mark.parametrize(
    ("edits", "field", "words"),
    [
        (
            (("phi: 15 deg}", "phi: 0 deg}"),),
            "mechanism.drive.waypoints.0",
            "singular pose at t = 0 s",
        ),
        (
            (("range: [50 mm, 500 mm]", "range: [50 mm, 400 mm]"),),
            "mechanism.legs.joints.slide.range",
            "outside its range",
        ),
        (
            (
                ("length: 150 mm, mass: 0.42 kg", "length: 100 mm, mass: 0.42 kg"),
                ("length: 158.1 mm", "length: 80 mm"),
            ),
            "balance.rules.0.idler_dyad",
            "unreachable",
        ),
    ],
    ids=["singular-start", "stroke", "idler-reach"],
)
def test_trajectory_errors_are_located(
    edits: tuple[tuple[str, str], ...], field: str, words: str
) -> None:
    """The paper's start (phi = 0) is singular (base and platform similar triangles with
    parallel sides); a leg beyond its range; a pose the idler cannot reach."""
    d = _error(IDLER, *edits).diagnostics[0]
    assert d.field.startswith(field), d
    assert words in d.message, d.message
    assert (d.line, d.column) != (1, 1)


# ---- Scott-Russell legs (sections 3.2.2-3.2.4) ----------------------------------------------
def test_scott_russell_values_and_the_inertia_condition() -> None:
    """r4 = 0.5 (the printed m_cw4 = 0.75 kg = m4 r4 / 0.5 implies it): the piston's
    counterweight vanishes (r3 = 0), the platform's m_p/3 rides at each C_i, and I_S2 meets
    eq. (88)'s inertia condition (with m_cw2 r_cw2^2 in the second bracket, as eq. (86)
    prints it); three discs, one per leg."""
    v = _values(_compiled(SR))
    m1, m2, m3, m4, mpi, ll = 1.09, 1.1, 0.37, 0.75, 1.0 / 3, 0.25
    for i in (1, 2, 3):
        assert _close(v[f"counterweight.cylinder{i}.mass"], m4 * 0.5 / 0.5)
        assert abs(v[f"counterweight.rod{i}.mass"]) < 1e-9
        m_cw2 = v[f"counterweight.sr_b{i}.mass"]
        assert _close(m_cw2, (m2 * 0.5 + m3 + mpi) / 1.0)
        m_cw1 = v[f"counterweight.sr_a{i}.mass"]
        assert _close(m_cw1, (m1 * 0.5 + m2 + m_cw2 + m3 + mpi) / 0.5)
        i_s2 = (
            0.00738 + (m1 * 0.25 + m_cw1 * 0.25 + m2 + m_cw2 + m3 - m2 * 0.25 - m_cw2 - m3) * ll**2
        )
        assert _close(v[f"body.sr_b{i}.inertia"], i_s2)
    assert len(_compiled(SR).balanced.counter_rotations) == 3  # type: ignore[attr-defined]
    rows = [c for c in _compiled(SR).derivation.comparisons]  # type: ignore[attr-defined]
    assert len(rows) == 6 and sum(c.agrees for c in rows) == 1  # m_cw4 only


def test_scott_russell_reactionless_at_fresh_states_and_without_discs() -> None:
    result = _compiled(SR)
    lr, hr = _fresh_ratios(result)
    assert lr < 1e-9 and hr < 1e-9
    bal = result.balanced  # type: ignore[attr-defined]
    no_disc = replace(
        bal, counter_rotations=tuple(replace(d, inertia=0.0) for d in bal.counter_rotations)
    )
    lr, hr = _fresh_ratios(result, no_disc)
    assert lr < 1e-9 and hr > 0.1


def test_scott_russell_platform_not_three_point_masses_is_named() -> None:
    """Eq. (87): the platform must be three point masses m_p/3 at the C_i (I_p = m_p
    l_CP^2); with another inertia the moment cannot be cancelled, and the message says
    which component remains."""
    e = _error(SR, ("inertia: 0.01 kg m^2", "inertia: 0.02 kg m^2"))
    d = e.diagnostics[0]
    assert "H_z" in d.message, d.message


def test_scott_russell_links_out_of_reach_are_located() -> None:
    """Links of 150 mm cannot span the legs (|AC| < 2 l fails): located at the rule."""
    d = _error(
        SR, ("length: 250 mm             # l_AB", "length: 150 mm             # l_AB")
    ).diagnostics[0]
    assert d.field == "balance.rules.0.scott_russell_dyad", d
    assert "unreachable" in d.message and "sr_a1_sr_b1" in d.message
