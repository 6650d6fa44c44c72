"""The momentum synthesis (compiler/passes/momentum_balancing.py): it reproduces the
counter-rotations strategy's four-bar and the idler-loop robot's masses and inertias
(generated/rpr3_idler), names the component and the element of an infeasible design, and a spec of
strategy momentum compiles and passes `balance verify`."""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, replace
from pathlib import Path

import pytest

from compiler import api
from compiler.errors import DesignError, SpecError
from compiler.ir.config import MomentumConfig, MomentumCounterweight, MomentumDisc
from compiler.ir.mechanism import (
    GROUND,
    AssemblyHint,
    Body,
    CounterRotation,
    InputMotion,
    Joint,
    Mechanism,
)
from compiler.model.momentum import CounterweightMass, DiscInertia, Unknown
from compiler.passes.momentum_balancing import Element, placed, synthesize
from compiler.passes.momentum_solve import drive_states, trajectory_states
from compiler.passes.topology import decompose
from compiler.pipeline import run
from compiler.spec.loader import load_spec, load_text

FOURBAR = Path("specs/fourbar_counter_rotation.yaml")
MOMENTUM = Path("specs/fourbar_momentum.yaml")
ANY = ("shaking_force", "shaking_moment_any_motion")


def _same_elements(path: Path) -> tuple[Mechanism, MomentumConfig, Mechanism]:
    """The counter-rotations design of `path`, and the momentum strategy's settings with
    its elements (counterweights where that design put them, its discs) to solve."""
    spec = load_spec(str(path))
    balanced = run(spec).mechanism  # type: ignore[arg-type]
    mech = decompose(spec.mechanism)  # type: ignore[union-attr]

    def point(body: str, p: tuple[float, float]) -> str:
        return next(n for n, q in mech.body(body).points if q == p)

    cfg = MomentumConfig(
        ANY,
        tuple(MomentumCounterweight(c.body, c.position) for c in balanced.counterweights),
        tuple(
            MomentumDisc(
                d.name,
                d.carrier,
                point(d.carrier, d.position),
                d.ratio,
                d.drive_joint,
                d.drive_disc,
                None,
                d.mass,
            )
            for d in balanced.counter_rotations
        ),
    )
    return mech, cfg, balanced


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * abs(b)


def test_fourbar_matches_the_counter_rotations_strategy() -> None:
    mech, cfg, reference = _same_elements(FOURBAR)
    assert len(reference.counterweights) == 2 and len(reference.counter_rotations) == 2
    m, elements = placed(mech, cfg)
    syn = synthesize(m, elements, cfg.claims, drive_states(m))
    got = syn.design
    for c in reference.counterweights:
        (g,) = [x for x in got.counterweights if x.body == c.body]
        assert g.position == c.position and _close(g.mass, c.mass)
    for d in reference.counter_rotations:
        assert _close(got.counter_rotation(d.name).inertia, d.inertia)
    assert syn.stacked.rank == 4 and not syn.stacked.failing


# ---- the 3-RPR robot with an idler loop ------------------------------------------------------
def _xy(z: complex) -> tuple[float, float]:
    return (z.real, z.imag)


def _link(name: str, ln: object, ends: tuple[str, str]) -> Body:
    """An idler link along its frame's x axis, its centre of mass at com * length."""
    length = ln.length  # type: ignore[attr-defined]
    com = (ln.com * length, 0.0)  # type: ignore[attr-defined]
    points = ((ends[0], (0.0, 0.0)), (ends[1], (length, 0.0)))
    return Body(name, ln.mass, com, ln.inertia, points)  # type: ignore[attr-defined]


@dataclass(frozen=True)
class _Link:
    mass: float
    com: float  # idler links: fraction of the length; leg links: m from the joint
    inertia: float
    cw: float  # the counterweight's position, as com
    length: float = 0.0


@dataclass(frozen=True)
class _IdlerRobot:
    """The dimensions of specs/rpr3_idler.yaml (Briot & Arakelian 2016, section 3.1.2)."""

    base: tuple[complex, ...]
    platform: tuple[complex, ...]
    pivot_e: complex = 0j
    elbow: int = 1
    platform_mass: float = 1.0
    platform_inertia: float = 0.00436
    link1: _Link = _Link(0.75, 0.025, 0.00344, -0.025)  # the cylinder
    link2: _Link = _Link(0.37, -0.025, 0.00025, 0.025)  # the rod
    link5: _Link = _Link(0.42, 0.5, 0.00122, -0.5, 0.15)
    link6: _Link = _Link(0.47, 0.5, 0.00146, -0.5, 0.1581)
    disc_mass: float = 0.1


def _idler_robot() -> _IdlerRobot:
    angles = [math.radians(a) for a in (-90.0, 30.0, 150.0)]
    return _IdlerRobot(
        tuple(0.35 * cmath.exp(1j * a) for a in angles),
        tuple(0.1 * cmath.exp(1j * a) for a in angles),
    )


def _rpr3_idler(robot: _IdlerRobot) -> tuple[Mechanism, tuple[Element, ...]]:
    """The robot of specs/rpr3_idler.yaml as a Mechanism with its real masses:
    per leg a cylinder pinned at A_i and a rod sliding in it pinned to the platform at C_i,
    the idler E-F-P, discs on the base at A_i and E, on link 6 at P and on link 5 at F,
    each geared to its joint with ratio -1; the unknowns shared by the three legs."""
    r = robot
    l5, l6 = r.link5, r.link6
    ground = [(f"A{i + 1}", _xy(a)) for i, a in enumerate(r.base)]
    ground.append(("E", _xy(r.pivot_e)))
    plat = [(f"C{i + 1}", _xy(c)) for i, c in enumerate(r.platform)]
    bodies = [
        Body(GROUND, 0.0, (0.0, 0.0), 0.0, tuple(ground)),
        Body(
            "platform",
            r.platform_mass,
            (0.0, 0.0),
            r.platform_inertia,
            (*plat, ("P", (0.0, 0.0))),
        ),
        Body(
            "link5",
            l5.mass,
            (l5.com * l5.length, 0.0),
            l5.inertia,
            (("E", (0.0, 0.0)), ("F", (l5.length, 0.0))),
        ),
        Body(
            "link6",
            l6.mass,
            (l6.com * l6.length, 0.0),
            l6.inertia,
            (("F", (0.0, 0.0)), ("P", (l6.length, 0.0))),
        ),
    ]
    joints = [
        Joint("E", "revolute", GROUND, "E", "link5", "E"),
        Joint("F", "revolute", "link5", "F", "link6", "F"),
        Joint("P", "revolute", "link6", "P", "platform", "P"),
    ]
    inputs, hints = [], [AssemblyHint("F", -int(r.elbow), ("E", "P"))]
    c1, c2 = r.link1, r.link2
    for i in range(1, 4):
        bodies += [
            Body(f"cylinder{i}", c1.mass, (c1.com, 0.0), c1.inertia, (("A", (0.0, 0.0)),)),
            Body(f"rod{i}", c2.mass, (c2.com, 0.0), c2.inertia, (("C", (0.0, 0.0)),)),
        ]
        joints += [
            Joint(f"A{i}", "revolute", GROUND, f"A{i}", f"cylinder{i}", "A"),
            Joint(f"slide{i}", "prismatic", f"cylinder{i}", "A", f"rod{i}", "C", 0.0),
            Joint(f"C{i}", "revolute", f"rod{i}", "C", "platform", f"C{i}"),
        ]
        inputs.append(InputMotion(f"slide{i}", f"rod{i}", 0.0, 0.0))
        hints.append(AssemblyHint(f"slide{i}", 1))
    dm = r.disc_mass
    discs = [
        CounterRotation(f"cr1_{i}", GROUND, _xy(r.base[i - 1]), -1.0, 0.0, dm, f"A{i}")
        for i in range(1, 4)
    ] + [
        CounterRotation("cr2", "link6", (l6.length, 0.0), -1.0, 0.0, dm, "P"),
        CounterRotation("cr3", "link5", (l5.length, 0.0), -1.0, 0.0, dm, "F"),
        CounterRotation("cr4", GROUND, _xy(r.pivot_e), -1.0, 0.0, dm, "E"),
    ]
    mech = Mechanism(
        "rpr3_idler", tuple(bodies), tuple(joints), tuple(inputs), (), tuple(hints), tuple(discs)
    )
    mech.verify()

    def cw(name: str, bodies: list[str], x: float) -> Element:
        terms = tuple(CounterweightMass(b, (x, 0.0)) for b in bodies)
        return Element(Unknown(name, terms), f"balance.counterweights.{name}", name)

    def disc(name: str, discs: list[str]) -> Element:
        terms = tuple(DiscInertia(d) for d in discs)
        return Element(Unknown(name, terms), f"balance.discs.{name}", name)

    legs = (1, 2, 3)
    elements = (
        cw("m_cw1", [f"cylinder{i}" for i in legs], c1.cw),
        cw("m_cw2", [f"rod{i}" for i in legs], c2.cw),
        cw("m_cw5", ["link5"], l5.cw * l5.length),
        cw("m_cw6", ["link6"], l6.cw * l6.length),
        disc("I_cr1", [f"cr1_{i}" for i in legs]),
        disc("I_cr2", ["cr2"]),
        disc("I_cr3", ["cr3"]),
        disc("I_cr4", ["cr4"]),
    )
    return mech, elements


def _idler_value(name: str) -> float:
    """A value of the committed generated/rpr3_idler/design.json (12 digits there)."""
    import json

    doc = json.loads(Path("generated/rpr3_idler/design.json").read_text())
    return next(v["value"] for v in doc["design"]["values"] if v["name"] == name)


def test_rpr3_idler_shared_unknowns_give_the_committed_values() -> None:
    """The robot of specs/rpr3_idler.yaml built by hand as a Mechanism with one unknown
    shared by the three legs (the spec has one per leg) and solved at states along and
    near its trajectory: the values of generated/rpr3_idler/design.json."""
    robot = _idler_robot()
    mech, elements = _rpr3_idler(robot)
    states = trajectory_states(mech, "platform", 0.05 + 0j, math.radians(15), near=32, seed=3)
    syn = synthesize(mech, elements, ANY, states)
    assert syn.stacked.rank == 8 and not syn.stacked.failing
    got = dict(zip((e.unknown.name for e in elements), syn.stacked.x, strict=True))
    committed = {
        "m_cw1": "counterweight.cylinder1.mass",
        "m_cw2": "counterweight.rod1.mass",
        "m_cw5": "counterweight.link5.mass",
        "m_cw6": "counterweight.link6.mass",
        "I_cr1": "disc.cr1_1.inertia",
        "I_cr2": "disc.cr2.inertia",
        "I_cr3": "disc.cr3.inertia",
        "I_cr4": "disc.cr4.inertia",
    }
    for k, name in committed.items():
        ref = _idler_value(name)
        assert abs(got[k] - ref) <= 1e-11 * abs(ref), (k, got[k], ref)  # 12 digits


# ---- an infeasible design: the message names the component and the element ---------------
def test_offset_coupler_is_named_with_the_component_that_remains() -> None:
    mech, cfg, _ = _same_elements(FOURBAR)
    bodies = tuple(replace(b, com=(0.135, 0.02)) if b.name == "coupler" else b for b in mech.bodies)
    m, elements = placed(replace(mech, bodies=bodies), cfg)
    with pytest.raises(DesignError) as e:
        synthesize(m, elements, cfg.claims, drive_states(m))
    (d,) = e.value.diagnostics
    assert d.field == "mechanism.bodies.coupler.com"
    assert (d.line, d.column) == mech.source_map["mechanism.bodies.coupler.com"]
    assert "H_z" in d.message and "L_x" in d.message and "of the original's peak" in d.message
    assert "the centre of mass of coupler moved" in d.message
    assert "rocker" not in d.message.split("vanishes with")[1]  # the cause, not a bystander


def test_moment_claim_without_discs_names_a_disc_on_a_joint() -> None:
    """Without the crank's disc the counterweights still balance the force, not the
    moment: the message names H_z (the force met first) and the disc that would cancel
    it, found by trying one at each joint."""
    text = MOMENTUM.read_text()
    start = text.index("    disc_crank:")
    text = text[:start] + text[text.index("    disc_rocker:") :]
    with pytest.raises(DesignError) as e:
        api.compile(load_text(text, str(MOMENTUM)))
    (d,) = e.value.diagnostics
    assert "H_z" in d.message and "L_x" not in d.message
    assert "a disc on ground at joint O geared to it (ratio -1) (0.053136 kg m^2)" in d.message
    assert d.field == "mechanism.joints.O"


def test_negative_counterweight_is_named_after_the_residual_test() -> None:
    """A counterweight on the wrong side: the residual vanishes (the mass moment is met
    with a negative mass), so the sign test speaks, at that counterweight's mass."""
    text = MOMENTUM.read_text().replace("crank: {at: [-100 mm, 0]", "crank: {at: [100 mm, 0]")
    with pytest.raises(DesignError) as e:
        api.compile(load_text(text, str(MOMENTUM)))
    (d,) = e.value.diagnostics
    assert d.field == "balance.counterweights.crank.mass"
    assert "would be negative (-2 kg)" in d.message
    assert "other side of the body: at [-100 mm, 0 mm] it solves to 2 kg" in d.message


def test_undetermined_unknown_is_named() -> None:
    text = MOMENTUM.read_text().replace(
        "inertia: solve, mass: 1 kg}\n    disc_rocker",
        "inertia: solve, mass: solve}\n    disc_rocker",
    )
    with pytest.raises(DesignError) as e:
        api.compile(load_text(text, str(MOMENTUM)))
    (d,) = e.value.diagnostics
    assert d.field == "balance.discs.disc_crank.mass"
    assert "do not determine the mass of disc disc_crank" in d.message


@pytest.mark.parametrize(
    ("old", "new", "field", "words"),
    [
        ("mass: solve}", "mass: sovle}", "balance.counterweights.crank.mass", "got 'sovle'"),
        ("[shaking_force,", "[shaking_forces,", "balance.claims.0", "shaking_force"),
        (
            "  discs:",
            "  inertias: {crank: solve, frame: solve}\n  discs:",
            "balance.inertias.frame",
            "unknown body",
        ),
        (
            "shaking_moment_any_motion]",
            "shaking_moment_any_motion, shaking_force]",
            "balance.claims.2",
            "twice",
        ),
    ],
)
def test_bad_momentum_sections_are_located(old: str, new: str, field: str, words: str) -> None:
    text = MOMENTUM.read_text()
    assert old in text
    with pytest.raises(SpecError) as e:
        load_text(text.replace(old, new, 1), str(MOMENTUM))
    d = e.value.diagnostics[0]
    assert d.field == field and words in d.message, d


def test_momentum_spec_compiles_and_verifies(tmp_path: Path) -> None:
    result = api.compile(str(MOMENTUM))
    assert result.derivation.claims == (
        "shaking_force",
        "shaking_moment_constant_speed",
        "shaking_moment_any_motion",
    )
    values = {v.name: v.value for v in result.derivation.results}
    assert _close(values["counterweight.crank.mass"], 2.0)
    assert _close(values["disc.disc_rocker.inertia"], 0.116771)
    report = api.verify(result, tmp_path / "verify")
    assert report.passed, report.table()


def test_constant_speed_claim_solves_c() -> None:
    """H = c * speed: with the discs' inertias given (not solved) and only the
    counterweights to solve, c is the angular momentum per unit speed left."""
    text = MOMENTUM.read_text().replace(
        "shaking_moment_any_motion]", "shaking_moment_constant_speed]"
    )
    text = text.replace(
        "inertia: solve, mass: 1 kg}\n    disc_rocker",
        "inertia: 0.05 kg m^2, mass: 1 kg}\n    disc_rocker",
    )
    result = api.compile(load_text(text, str(MOMENTUM)))
    values = {v.name: v.value for v in result.derivation.results}
    assert _close(values["momentum.constant"], 0.053136 - 0.05)
    assert result.derivation.claims == ("shaking_force", "shaking_moment_constant_speed")


def test_the_inertia_a_body_must_have() -> None:
    """The coupler's inertia solved: with discs only on the frame, its coefficient in H
    must vanish by itself, which makes it a physical pendulum about its joints,
    k^2 = r (l - r): I = 1 kg * 135 mm * 135 mm, the shipped coupler's value."""
    text = MOMENTUM.read_text().replace("  discs:", "  inertias: {coupler: solve}\n  discs:")
    result = api.compile(load_text(text, str(MOMENTUM)))
    values = {v.name: v.value for v in result.derivation.results}
    assert _close(values["body.coupler.inertia"], 1.0 * 0.135 * (0.270 - 0.135))
    assert _close(result.balanced.body("coupler").inertia, 0.135 * 0.135)


def test_rpr3_platform_joints_off_the_idler_pivot_are_named_at_the_platform() -> None:
    """Issue 16, item 8: rpr3_idler with the third platform joint at 140 deg (not 150):
    the platform joints' centroid leaves P, where the idler holds the platform, and no
    values of the eight elements balance the moment. The message names H_z (the force is
    met) at the platform, whose centre of mass would have to move."""
    robot = _idler_robot()
    plat = (*robot.platform[:2], 0.1 * cmath.exp(1j * math.radians(140.0)))
    assert abs(sum(plat) / 3) > 5e-3  # the centroid is off P = 0
    robot = replace(robot, platform=plat)
    mech, elements = _rpr3_idler(robot)
    states = trajectory_states(mech, "platform", 0.05 + 0j, math.radians(15), near=32, seed=3)
    with pytest.raises(DesignError) as e:
        synthesize(mech, elements, ANY, states)
    (d,) = e.value.diagnostics
    assert d.field == "mechanism.bodies.platform.com"
    assert "H_z" in d.message and "L_x" not in d.message and "L_y" not in d.message
    assert "the centre of mass of platform moved" in d.message


@pytest.mark.parametrize(
    "path",
    ["specs/fivebar_force.yaml", "specs/slider_crank_force.yaml", "specs/fourbar_force.yaml"],
)
def test_force_balance_matches_the_counterweights_strategy(path: str) -> None:
    """Strategy counterweights' designs (two inputs; a slider) re-solved for their masses
    at the positions it chose, with the claim shaking_force alone."""
    spec = load_spec(path)
    reference = run(spec).mechanism  # type: ignore[arg-type]
    assert reference.counterweights
    mech = decompose(spec.mechanism)  # type: ignore[union-attr]
    cfg = MomentumConfig(
        ("shaking_force",),
        tuple(MomentumCounterweight(c.body, c.position) for c in reference.counterweights),
    )
    m, elements = placed(mech, cfg)
    syn = synthesize(m, elements, cfg.claims, drive_states(m))
    for c in reference.counterweights:
        (g,) = [x for x in syn.design.counterweights if x.body == c.body]
        assert _close(g.mass, c.mass), (c.body, g.mass, c.mass)


def test_rpr3_idler_end_to_end_as_bodies_and_joints(tmp_path: Path) -> None:
    """tests/data/rpr3_momentum.yaml: the robot of specs/rpr3_idler.yaml written as bodies
    and joints, its idler loop added by the idler_dyad rule, its elements solved by
    strategy momentum (one unknown per leg): every leg gets the values of
    generated/rpr3_idler/design.json (compiled from specs/rpr3_idler.yaml, the same robot
    written with the legs shorthand; 12 digits there), and balance verify passes."""
    import json

    result = api.compile("tests/data/rpr3_momentum.yaml")
    got = {v.name: v.value for v in result.derivation.results}
    doc = json.loads(Path("generated/rpr3_idler/design.json").read_text())
    ref = {v["name"]: v["value"] for v in doc["design"]["values"]}
    names = [n for n in ref if n.startswith(("counterweight.", "disc."))]
    assert len(names) == 14
    for n in names:
        assert abs(got[n] - ref[n]) <= 1e-11 * abs(ref[n]), (n, got[n], ref[n])  # 12 digits
    report = api.verify(result, tmp_path / "verify")
    assert report.passed, report.table()


def test_rpr3_scott_russell_end_to_end_as_bodies_and_joints(tmp_path: Path) -> None:
    """tests/data/rpr3_sr_momentum.yaml: the robot of specs/rpr3_scott_russell.yaml as
    bodies and joints, each leg made a Scott-Russell dyad by the rule, its counterweights,
    link 2's inertia (the inertia condition) and one disc per leg solved by strategy
    momentum: the values of generated/rpr3_scott_russell/design.json on every leg (the
    rod's counterweight not needed: left out), and balance verify passes."""
    import json

    result = api.compile("tests/data/rpr3_sr_momentum.yaml")
    got = {v.name: v.value for v in result.derivation.results}
    doc = json.loads(Path("generated/rpr3_scott_russell/design.json").read_text())
    ref = {v["name"]: v["value"] for v in doc["design"]["values"]}
    names = [n for n in ref if n.startswith(("counterweight.", "disc.", "body."))]
    assert len(names) == 18
    for i in (1, 2, 3):
        assert ref[f"counterweight.rod{i}.mass"] == 0.0
        names.remove(f"counterweight.rod{i}.mass")
    for n in names:
        assert abs(got[n] - ref[n]) <= 1e-11 * abs(ref[n]), (n, got[n], ref[n])  # 12 digits
    assert not [c for c in result.balanced.counterweights if c.body.startswith("rod")]
    report = api.verify(result, tmp_path / "verify")
    assert report.passed, report.table()


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("at: link6_platform,", "at: nowhere,", "balance.discs.cr2.at"),
        ("joint: link5_link6,", "joint: link5_link7,", "balance.discs.cr3.drive.joint"),
        ("cr2: {carrier: link6,", "cr2: {carrier: link7,", "balance.discs.cr2.carrier"),
    ],
)
def test_references_to_rule_bodies_are_checked_by_the_pass(old: str, new: str, field: str) -> None:
    path = Path("tests/data/rpr3_momentum.yaml")
    text = path.read_text()
    assert old in text
    with pytest.raises((DesignError, SpecError)) as e:
        api.compile(load_text(text.replace(old, new), str(path)))
    d = e.value.diagnostics[0]
    assert d.field == field, d
    assert (d.line, d.column) != (1, 1)


def test_negative_disc_inertia_suggests_the_reversed_ratio() -> None:
    text = MOMENTUM.read_text().replace("{joint: C, ratio: -1}", "{joint: C, ratio: 1}")
    with pytest.raises(DesignError) as e:
        api.compile(load_text(text, str(MOMENTUM)))
    (d,) = e.value.diagnostics
    assert d.field == "balance.discs.disc_rocker.inertia"
    assert "would be negative (-0.116771 kg m^2)" in d.message
    assert "with ratio -1 it solves to 0.116771 kg m^2" in d.message
