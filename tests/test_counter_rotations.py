"""Strategy counter-rotations: counterweights plus geared discs, checked on the motion of
the kinematics engine (discs included by compiler.model.dynamics), and in Drake."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.ir.mechanism import Mechanism
from compiler.kinematics import solve
from compiler.kinematics.discs import disc_motion
from compiler.model.dynamics import inertial as inertial_with_discs
from compiler.model.dynamics import input_torque as input_torque_with_discs
from compiler.model.planar_symbolic import angular_momentum, split_identity_residual
from compiler.pipeline import CompileResult, compile_spec
from compiler.spec.loader import load_text
from compiler.symbolic.planar import Symbols
from tests import shipped

REPO = Path(__file__).resolve().parents[1]
FOURBAR = REPO / "specs" / "fourbar_counter_rotation.yaml"
SLIDER = REPO / "tests" / "data" / "slider_crank_counter_rotation.yaml"


def _compile(path: Path, *edits: tuple[str, str]) -> CompileResult:
    text = path.read_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    return compile_spec(load_text(text, str(path)))


def _worst(bal: Mechanism, orig: Mechanism, w: float, a: float) -> tuple[float, float, float]:
    """(max |H|, peak moment ratio, peak force ratio) over a turn at crank speed w and
    acceleration a (a state of the motion, not only the spec's constant speed)."""
    th = bal.input.angle0 + np.linspace(0.0, 2 * np.pi, 240, endpoint=False)
    ib = inertial_with_discs(bal, solve(bal, th, w, a))
    io = inertial_with_discs(orig, solve(orig, th, w, a))
    return (
        float(np.abs(ib.angular_momentum).max()),
        float(np.abs(ib.moment).max() / np.abs(io.moment).max()),
        float(np.abs(ib.force).max() / np.abs(io.force).max()),
    )


def test_split_link_identity_holds() -> None:
    assert split_identity_residual() == 0


@pytest.mark.parametrize("path", [FOURBAR, SLIDER], ids=["fourbar", "slider_crank"])
def test_design_is_reactionless_for_any_motion(path: Path) -> None:
    r = _compile(path)
    assert r.balanced.counter_rotations
    for w, a in ((62.83, 0.0), (7.0, 150.0), (-30.0, -400.0)):
        h, moment, force = _worst(r.balanced, r.original, w, a)
        assert h < 1e-12, (w, a, h)
        assert moment < 1e-12 and force < 1e-12, (w, a, moment, force)
    # without its discs the moment is not balanced
    _, moment, _ = _worst(replace(r.balanced, counter_rotations=()), r.original, 62.83, 0.0)
    assert moment > 1e-3


def test_fourbar_default_arrangement_and_inertias() -> None:
    """Two discs on the frame, ratio -1, geared to crank and rocker (the coupler, a
    physical pendulum, needs none); each inertia is the moment of inertia of its pivoted
    subsystem about its pivot (the crank: I1 + m1 r1^2 + m_cw1 r_cw1^2 + m2 (1 - r2/l2) l1^2)."""
    r = _compile(FOURBAR)
    discs = {d.name: d for d in r.balanced.counter_rotations}
    assert sorted(discs) == ["disc_crank", "disc_rocker"]
    assert all(d.carrier == "ground" and d.ratio == -1.0 for d in discs.values())
    i_crank = 1.0 * 0.056**2 + 1.0 * 0.1**2 + 2.0 * 0.1**2 + 1.0 * (1 - 0.135 / 0.27) * 0.2**2
    assert discs["disc_crank"].inertia == pytest.approx(i_crank, rel=1e-12)
    values = {v.name: v.value for v in r.derivation.results}
    assert values["gear_pairs"] == 2.0
    assert values["angular_momentum.coefficient.coupler"] == pytest.approx(0.0, abs=1e-15)
    # the disc turns at -omega_crank
    mo = solve(r.balanced, np.array([0.3, 1.0]))
    dm = disc_motion(r.balanced, mo)["disc_crank"]
    assert np.allclose(dm.omega, -mo["crank"].omega)


def test_slider_crank_needs_two_counterweights_and_two_gear_pairs() -> None:
    """Section 3.2.1: a general slider-crank (offset guide) needs two counterweights and two
    pairs of counter-rotations: one disc on the frame geared to the crank, one on the crank
    geared to the connecting rod (joint A)."""
    r = _compile(SLIDER)
    assert sorted(c.body for c in r.balanced.counterweights) == ["crank", "rod"]
    by_carrier = {d.carrier: d for d in r.balanced.counter_rotations}
    assert set(by_carrier) == {"ground", "crank"}
    assert by_carrier["crank"].drive_joint == "A" and by_carrier["crank"].ratio == -1.0
    values = {v.name: v.value for v in r.derivation.results}
    assert values["gear_pairs"] == 2.0
    # the crank-carried disc's mass is part of the force balance (0.5 kg at A)
    assert by_carrier["crank"].mass == 0.5


def test_non_pendulum_coupler_gets_a_disc_on_the_crank() -> None:
    """k2^2 > r2 (l2 - r2): the coupler's coefficient is positive, so the rule puts a disc
    on the crank at A geared to joint A, ratio -1; its 2 I_d lands on the crank's disc."""
    r = _compile(FOURBAR, ("radius_of_gyration: 135 mm", "radius_of_gyration: 150 mm"))
    discs = {d.name: d for d in r.balanced.counter_rotations}
    assert discs["disc_coupler"].carrier == "crank" and discs["disc_coupler"].drive_joint == "A"
    assert discs["disc_coupler"].inertia == pytest.approx(0.15**2 + 0.135**2 - 0.135 * 0.27)
    h, moment, _ = _worst(r.balanced, r.original, 20.0, 80.0)
    assert h < 1e-12 and moment < 1e-12


def test_symbolic_coefficients_match_the_numeric_momentum() -> None:
    """The builder's H = sum C_k omega_k of the balanced four-bar, evaluated at the engine's
    angular velocities, equals the engine's angular momentum (discs included)."""
    r = _compile(FOURBAR)
    sy = Symbols()
    design = replace(r.balanced, counter_rotations=())
    am = angular_momentum(design, sy)
    vals = {k: float(v) for k, v in sy.values().items()}
    th = np.linspace(0.0, 2 * np.pi, 7)
    mo = solve(design, th)
    h = sum(float(c.xreplace(vals)) * mo[b].omega for b, c in am.coefficients.items())
    ref = inertial_with_discs(design, mo).angular_momentum
    assert np.allclose(h, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_negative_inertia_is_a_located_error() -> None:
    """A disc geared to the crank with ratio +1 would need a negative inertia: the error
    names the disc and its ratio, at the ratio's line."""
    discs = (
        "  disc_mass: 1 kg",
        "  disc_mass: 1 kg\n  discs:\n"
        "    d1: {carrier: ground, at: O, drive: {joint: O, ratio: 2}}\n"
        "    d2: {carrier: ground, at: C, drive: {joint: C, ratio: -1}}",
    )
    with pytest.raises(DesignError) as e:
        _compile(FOURBAR, discs)
    (d,) = e.value.diagnostics
    assert d.field == "balance.discs.d1.drive.ratio"
    assert "d1" in d.message and "negative axial inertia" in d.message and "ratio 2" in d.message
    assert d.line > 1


def test_missing_disc_is_a_located_error() -> None:
    discs = (
        "  disc_mass: 1 kg",
        "  disc_mass: 1 kg\n  discs:\n"
        "    d1: {carrier: ground, at: O, drive: {joint: O, ratio: -1}}",
    )
    with pytest.raises(DesignError) as e:
        _compile(FOURBAR, discs)
    assert "rocker" in str(e.value.diagnostics[0].message)


def test_input_torque_with_discs_is_the_power_balance() -> None:
    """tau omega = dT/dt: the engine's torque with discs against a finite difference of the
    kinetic energy along the motion."""
    r = _compile(SLIDER)
    m = r.balanced
    w = m.input.speed
    th = np.linspace(0.0, 2 * np.pi, 2001)
    ke = inertial_with_discs(m, solve(m, th)).kinetic_energy
    dt = (th[1] - th[0]) / w
    tau = input_torque_with_discs(m, solve(m, th))
    fd = np.gradient(ke, dt) / w
    assert np.allclose(tau[5:-5], fd[5:-5], atol=2e-4 * np.abs(tau).max())


@pytest.mark.parametrize("path", [FOURBAR, SLIDER], ids=["fourbar", "slider_crank"])
def test_drake_finds_force_and_moment_balanced(path: Path) -> None:
    pytest.importorskip("pydrake")
    from compiler.verify.momentum import check_momentum

    r = _compile(path)
    orig = check_momentum(r.original)
    bal = check_momentum(r.balanced)
    assert bal.peak_force / orig.peak_force < 1e-9
    assert bal.peak_moment / orig.peak_moment < 1e-9
    assert bal.angular_momentum_difference < 1e-9 * bal.angular_momentum_scale


def test_linear_momentum_builder_matches_the_engine() -> None:
    """L = d(M r_G)/dt from the builder, at the engine's angular velocities, equals the
    engine's linear momentum (original four-bar), and vanishes for the balanced one."""
    from compiler.model.planar_symbolic import linear_momentum, omega_symbol
    from compiler.symbolic.planar import build_model

    r = _compile(FOURBAR)
    th = np.linspace(0.0, 2 * np.pi, 5)
    for mech in (r.original, replace(r.balanced, counter_rotations=())):
        sy = Symbols()
        model = build_model(mech, sy)
        lin = linear_momentum(mech, sy, model)
        vals = {k: float(v) for k, v in sy.values().items()}
        mo = solve(mech, th)
        ref = inertial_with_discs(mech, mo).momentum
        for i in range(th.shape[0]):
            rep = dict(vals)
            for b in ("crank", "rocker"):
                rep[sy.info[f"e_{b}"].symbol] = complex(np.exp(1j * mo[b].angle[i]))
                rep[omega_symbol(sy, b)] = float(mo[b].omega[i])
            got = complex(lin.xreplace(rep))
            assert abs(got - ref[i]) < 1e-12 * (1 + np.abs(ref).max())


def test_gear_train_spin_in_the_builder_matches_the_engine() -> None:
    """A disc driven by another disc (a gear train): the builder's H with given inertias,
    at the engine's angular velocities, equals the engine's angular momentum."""
    from compiler.ir.mechanism import CounterRotation

    r = _compile(SLIDER)
    trains = (
        CounterRotation("t1", "ground", (0.0, 0.0), -1.0, 0.02, 0.3, drive_joint="O"),
        CounterRotation("t2", "crank", (0.1, 0.0), 2.0, 0.03, 0.4, drive_disc="t1"),
        CounterRotation("t3", "rod", (0.05, 0.0), -3.0, 0.01, 0.2, drive_joint="A"),
    )
    mech = replace(r.balanced, counter_rotations=r.balanced.counter_rotations + trains)
    mech.verify()
    from compiler.model.momentum import fold_disc_masses

    sy = Symbols()
    am = angular_momentum(fold_disc_masses(mech), sy)
    vals = {k: float(v) for k, v in sy.values().items()}
    th = np.linspace(0.0, 2 * np.pi, 9)
    mo = solve(mech, th, 11.0, 40.0)
    ref = inertial_with_discs(mech, mo).angular_momentum
    h = np.zeros_like(th)
    for i in range(th.shape[0]):
        rep = dict(vals)
        for b in am.omegas:
            rep[sy.info[f"omega_{b}"].symbol] = float(mo[b].omega[i])
        for b in am.tree.parent:
            rep[sy.info[f"e_{b}"].symbol] = complex(np.exp(1j * mo[b].angle[i]))
        h[i] = complex(am.total.xreplace(rep)).real
    assert np.allclose(h, ref, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("name", ["crank__cw", "__d__", "coupler", "O"])
def test_disc_names_that_clash_are_spec_errors(name: str) -> None:
    from compiler.errors import SpecError

    text = FOURBAR.read_text().replace(
        "  disc_mass: 1 kg",
        f"  disc_mass: 1 kg\n  discs:\n    {name}: {{carrier: ground, at: O, drive: "
        "{joint: O, ratio: -1}}",
    )
    with pytest.raises(SpecError) as e:
        load_text(text, "x.yaml")
    assert any(d.field == f"balance.discs.{name}" for d in e.value.diagnostics)


def test_compared_solutions_are_the_shipped_assur_designs() -> None:
    """balance.compare holds the balance sections of fourbar_rrr.yaml and fourbar_rrp.yaml
    (their published references aside), and the compared figures are those designs'."""
    from compiler.model.dynamics import input_torque as torque
    from compiler.spec.loader import load_spec

    spec = load_spec(str(FOURBAR))
    assert spec.balance.counter_rotation is not None
    compare = dict(spec.balance.counter_rotation.compare)
    r = _compile(FOURBAR)
    rows = {f.label: f for f in r.derivation.solutions}
    for label, name in (("rrr", "fourbar_rrr"), ("rrp", "fourbar_rrp")):
        as_shipped = load_spec(str(REPO / "specs" / f"{name}.yaml"))
        assert compare[label] == replace(as_shipped.balance, references={})
        design = shipped.result(name).balanced
        th = np.linspace(0.0, 2 * np.pi, 360, endpoint=False)
        peak = float(np.abs(torque(design, solve(design, th))).max())
        assert rows[label].peak_input_torque == pytest.approx(peak, rel=1e-12)
    assert rows["counter-rotations"].gear_pairs == 2 and rows["rrr"].gear_pairs == 0


def test_the_momentum_synthesis_checks_the_symbolic_inertias() -> None:
    """The exact disc inertias are re-solved by the momentum synthesis (the numeric model
    at sampled states, H = 0); an inertia off by 1e-6 is caught as an internal error."""
    from compiler.passes.base import PassOrderError
    from compiler.passes.counter_rotations import check_by_synthesis

    r = _compile(FOURBAR)
    exact = {d.name: d.inertia for d in r.balanced.counter_rotations}
    assert len(exact) == 2 and min(exact.values()) > 0.01
    check_by_synthesis(r.balanced, exact, max(exact.values()))
    wrong = {**exact, "disc_crank": exact["disc_crank"] * (1 + 1e-6)}
    with pytest.raises(PassOrderError, match="disc inertias differ"):
        check_by_synthesis(r.balanced, wrong, max(exact.values()))


def test_offset_coupler_centre_is_named_at_the_coupler_not_the_rocker() -> None:
    """Issue 16 item 8: the coupler's centre of mass 20 mm off its joint line leaves a
    configuration-dependent coefficient of the rocker's angular velocity; the error names
    the cause (mechanism.bodies.coupler.com, at its line in the spec), not the rocker."""
    path = REPO / "specs" / "fourbar_counter_rotation.yaml"
    text = path.read_text(encoding="utf-8")
    assert text.count("com: [135 mm, 0]") == 1
    text = text.replace("com: [135 mm, 0]", "com: [135 mm, 20 mm]")
    with pytest.raises(DesignError) as e:
        compile_spec(load_text(text, "offset.yaml"))
    (d,) = e.value.diagnostics
    assert d.field == "mechanism.bodies.coupler.com"
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "135 mm, 20 mm" in s)
    assert d.line == line
    assert "20 mm off the line of its joints" in d.message and "rocker" not in d.message


def test_coincident_ground_pivots_are_a_located_error_not_an_internal_one() -> None:
    """Found by `make fuzz`: with C on O the discs geared to crank and rocker are not
    determined by H = 0 (both turn about one point), so the synthesis' cross-check of the
    exact disc inertias must check that they meet the claim, not that least squares picked
    the same values (it raised an internal error, exit 3); the design error is located."""
    path = REPO / "specs" / "fourbar_counter_rotation.yaml"
    text = path.read_text(encoding="utf-8")
    assert text.count("        C: [300 mm, 0]") == 1
    text = text.replace("        C: [300 mm, 0]", "        C: [0.0 mm, 0]")
    with pytest.raises(DesignError) as e:
        compile_spec(load_text(text, "coincident.yaml"))
    (d,) = e.value.diagnostics
    assert d.field == "mechanism.bodies.ground" and "O and C coincide" in d.message
