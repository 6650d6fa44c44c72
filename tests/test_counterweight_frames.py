"""Counterweights on bodies whose frame origin is not at their pivot: the counterweight's
mass then rides with the pivot, its mass moment about the pivot is what the conditions
fix, and the mass follows in closed form (passes/counterweight_mass.py)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.ir.config import CounterweightRequest as Req
from compiler.ir.mechanism import Mechanism
from compiler.kinematics import solve
from compiler.model.dynamics import inertial
from compiler.passes.counterweight_mass import least_radius, mass_for_radius, solve_order
from compiler.passes.counterweights import synthesize
from compiler.pipeline import load_and_compile
from tests import shipped
from tests.builders import fourbar, slider_crank

DATA = Path(__file__).parent / "data"
TURN = np.linspace(0, 2 * np.pi, 360, endpoint=False)


def _ratio(orig: Mechanism, bal: Mechanism) -> float:
    f0 = np.abs(inertial(orig, solve(orig, TURN)).force).max()
    f1 = np.abs(inertial(bal, solve(bal, TURN)).force).max()
    return float(f1 / f0)


def _shifted(m: Mechanism, body: str, d: tuple[float, float]) -> Mechanism:
    """The same mechanism with `body`'s frame origin moved to the body point d (its
    points and centre of mass re-expressed; nothing moves in the world)."""

    def sh(p: tuple[float, float]) -> tuple[float, float]:
        return (p[0] - d[0], p[1] - d[1])

    bodies = tuple(
        replace(b, com=sh(b.com), points=tuple((n, sh(p)) for n, p in b.points))
        if b.name == body
        else b
        for b in m.bodies
    )
    return replace(m, bodies=bodies)


def test_spec_with_the_crank_frame_at_its_centre_of_mass_gives_the_shipped_design() -> None:
    moved = load_and_compile(str(DATA / "fourbar_force_crank_at_com.yaml"))
    ours = shipped.result("fourbar_force")
    cw = {c.body: c for c in moved.balanced.counterweights}
    ref = {c.body: c for c in ours.balanced.counterweights}
    assert cw["crank"].mass == pytest.approx(ref["crank"].mass, rel=1e-12)  # 2 kg
    assert cw["crank"].mass == pytest.approx(2.0, rel=1e-12)
    # 100 mm from O opposite A: 200 mm from the centre of mass, O at -100 mm
    assert cw["crank"].position == pytest.approx((-0.2, 0.0), abs=1e-12)
    assert cw["rocker"].mass == pytest.approx(ref["rocker"].mass, rel=1e-12)
    assert _ratio(moved.original, moved.balanced) < 1e-12


@pytest.mark.parametrize(
    ("body", "offset", "radius"),
    [
        ("crank", (0.1, 0.0), 0.2),  # frame at the centre of mass
        ("crank", (0.05, 0.03), 0.12),  # off the link's line
        ("crank", (0.3, 0.0), 0.35),  # the pivot farther out than half the radius
        ("rocker", (0.125, 0.0), 0.4),
        ("rocker", (-0.2, 0.1), 0.5),
    ],
)
def test_four_bar_frames_off_the_pivot_balance_exactly(
    body: str, offset: tuple[float, float], radius: float
) -> None:
    m = _shifted(fourbar(), body, offset)
    other = "rocker" if body == "crank" else "crank"
    reqs = (Req(body, radius=radius), Req(other, radius=0.1 if other == "crank" else 0.25))
    bal, _ = synthesize(m, reqs)
    cw = {c.body: c for c in bal.counterweights}
    assert np.hypot(*cw[body].position) == pytest.approx(radius, rel=1e-12)
    assert cw[body].mass > 0
    assert _ratio(m, bal) < 1e-12


def test_slider_crank_rod_frame_off_its_joint_balances_exactly() -> None:
    # the rod is placed by its joint A on the crank: its counterweight mass loads the crank
    m = _shifted(slider_crank(), "rod", (0.12, 0.02))
    bal, _ = synthesize(m, (Req("crank", radius=0.08), Req("rod", radius=0.3)))
    cw = {c.body: c for c in bal.counterweights}
    assert np.hypot(*cw["rod"].position) == pytest.approx(0.3, rel=1e-12)
    assert _ratio(m, bal) < 1e-12


def test_mass_given_on_a_shifted_frame_solves_the_radius() -> None:
    m = _shifted(fourbar(), "crank", (0.1, 0.0))
    bal, _ = synthesize(m, (Req("crank", mass=4.0), Req("rocker", radius=0.25)))
    cw = {c.body: c for c in bal.counterweights}
    # 4 kg at 50 mm from O opposite A: 150 mm from the frame origin
    assert cw["crank"].position == pytest.approx((-0.15, 0.0), abs=1e-12)
    assert _ratio(m, bal) < 1e-12


def test_unreachable_radius_names_only_that_counterweight() -> None:
    # O is 100 mm from the frame origin and the counterweight must lie beyond O, opposite
    # A: no point 50 mm from the origin is there
    m = _shifted(fourbar(), "crank", (0.1, 0.0))
    with pytest.raises(DesignError) as e:
        synthesize(m, (Req("crank", radius=0.05), Req("rocker", radius=0.25)))
    (d,) = e.value.diagnostics
    assert d.field == "balance.counterweights.crank.radius"
    assert "rocker" not in d.message
    assert "above 0.1 m" in d.message, d.message


def test_mass_for_radius_closed_form() -> None:
    rng = np.random.default_rng(7)
    for _ in range(200):
        p = complex(*rng.normal(size=2)) * 0.2
        v = complex(*rng.normal(size=2))
        r = float(rng.uniform(0.01, 0.6))
        m = float(mass_for_radius(v, p, r))
        if np.isnan(m):
            assert r <= least_radius(v, p) + 1e-12
            continue
        assert m > 0
        assert abs(p + v / m) == pytest.approx(r, rel=1e-9)
        if abs(p) < r:  # exactly one positive root
            assert r > least_radius(v, p)


def test_solve_order_puts_dependencies_first_and_refuses_cycles() -> None:
    assert solve_order({"crank": {"rod"}, "rod": set()}) == ["rod", "crank"]
    with pytest.raises(Exception, match="a, b"):
        solve_order({"a": {"b"}, "b": {"a"}})


def test_assur_study_with_the_crank_frame_at_its_centre_of_mass(tmp_path: Path) -> None:
    text = Path("specs/fourbar_rrr.yaml").read_text(encoding="utf-8")
    moved = (
        text.replace("com: [100 mm, 0]", "com: [0, 0]", 1)
        .replace("O: [0, 0]\n        A: [200 mm, 0]", "O: [-100 mm, 0]\n        A: [100 mm, 0]")
        .replace("crank: {radius: 100 mm}", "crank: {radius: 200 mm}")
    )
    assert moved.count("[-100 mm, 0]") == 1 and "radius: 200 mm" in moved
    spec = tmp_path / "rrr_crank_at_com.yaml"
    spec.write_text(moved, encoding="utf-8")
    a = load_and_compile(str(spec))
    b = shipped.result("fourbar_rrr")
    va = {r.name: r.value for r in a.derivation.results}
    vb = {r.name: r.value for r in b.derivation.results}
    for key in (
        "counterweight.crank.mass",
        "counterweight.rocker.mass",
        "counterweight.link5.mass",
        "radius_of_gyration_squared.link4",
        "radius_of_gyration_squared.link5",
    ):
        assert va[key] == pytest.approx(vb[key], rel=1e-9), key


def test_missing_counterweight_message_names_the_quantity_no_counterweight_acts_on() -> None:
    with pytest.raises(DesignError) as e:
        synthesize(fourbar(), (Req("crank", radius=0.1),))
    (d,) = e.value.diagnostics
    assert "no counterweight acts on the orientation of rocker" in d.message, d.message
    assert "orientation of crank" not in d.message, d.message
