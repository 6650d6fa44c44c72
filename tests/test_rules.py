"""Structural rules as passes (compiler/passes/rules/): the idler dyad and the Scott-Russell
dyad add bodies and joints to any mechanism, the result passes Mechanism.verify() and the
kinematics engine solves it along the robots' trajectory (specs/rpr3_idler.yaml,
specs/rpr3_scott_russell.yaml): the links' closed-form geometry and rates."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.ir.mechanism import GROUND, AssemblyHint, Body, InputMotion, Joint, Mechanism
from compiler.ir.rules import IdlerDyad, RuleLink, ScottRussellDyad
from compiler.kinematics import solve
from compiler.kinematics.inverse import Target, inverse
from compiler.kinematics.trajectory import target
from compiler.passes.rules.idler_dyad import add_idler_dyad
from compiler.passes.rules.scott_russell_dyad import add_scott_russell_dyads
from compiler.passes.topology import decompose
from compiler.spec.loader import load_spec
from tests.test_sugar_legs import REPO


def _xy(z: complex) -> tuple[float, float]:
    return (z.real, z.imag)


def rpr(base: tuple[complex, ...], platform: tuple[complex, ...], extra: tuple = ()) -> Mechanism:
    """An n-RPR robot from bodies and joints: cylinder i pinned to ground at A_i, rod i
    sliding in it along its x axis and pinned to the platform at C_i; platform frame at P."""
    ground = Body(
        GROUND,
        0.0,
        (0.0, 0.0),
        0.0,
        tuple((f"A{i}", _xy(a)) for i, a in enumerate(base, 1)) + extra,
    )
    plat = Body(
        "platform", 1.0, (0.0, 0.0), 0.004,
        tuple((f"C{i}", _xy(c)) for i, c in enumerate(platform, 1)) + (("P", (0.0, 0.0)),),
    )  # fmt: skip
    bodies, joints, inputs, hints = [ground, plat], [], [], []
    for i in range(1, len(base) + 1):
        bodies += [
            Body(f"cylinder{i}", 0.75, (0.025, 0.0), 0.003, (("A", (0.0, 0.0)),)),
            Body(f"rod{i}", 0.37, (-0.025, 0.0), 0.0002, (("C", (0.0, 0.0)),)),
        ]
        joints += [
            Joint(f"A{i}", "revolute", GROUND, f"A{i}", f"cylinder{i}", "A"),
            Joint(f"slide{i}", "prismatic", f"cylinder{i}", "A", f"rod{i}", "C", 0.0),
            Joint(f"C{i}", "revolute", f"rod{i}", "C", "platform", f"C{i}"),
        ]
        inputs.append(InputMotion(f"slide{i}", f"rod{i}", 0.2, 0.0))
        hints.append(AssemblyHint(f"slide{i}", 1))
    m = Mechanism("rpr", tuple(bodies), tuple(joints), tuple(inputs), assembly=tuple(hints))
    m.verify()
    return m


def _paper_robot() -> tuple[tuple[complex, ...], tuple[complex, ...]]:
    """Base (350 mm) and platform (100 mm) joints at -90, 30, 150 deg (section 3.1.2)."""
    angles = [math.radians(a) for a in (-90.0, 30.0, 150.0)]
    return (
        tuple(0.35 * cmath.exp(1j * a) for a in angles),
        tuple(0.1 * cmath.exp(1j * a) for a in angles),
    )


def _trajectory(spec_path: object) -> Target:
    """The platform trajectory of a shipped robot spec, at its samples."""
    return target(load_spec(str(spec_path)).mechanism)  # type: ignore[arg-type]


IDLER_SPEC = REPO / "specs" / "rpr3_idler.yaml"


def test_the_idler_dyad_on_a_3rpr_closes_along_the_robots_trajectory() -> None:
    base, platform = _paper_robot()
    mech = rpr(base, platform, (("E", (0.0, 0.0)),))
    l5, l6 = 0.15, 0.1581
    rule = IdlerDyad(
        "balance.rules.0.idler_dyad",
        "E",
        "platform",
        "P",
        -1,  # elbow: right, as specs/rpr3_idler.yaml
        (
            RuleLink("link5", l5, 0.42, 0.075, 0.00122),
            RuleLink("link6", l6, 0.47, 0.07905, 0.00146),
        ),
    )
    out = add_idler_dyad(mech, rule)
    out.verify()
    assert out.mobility == mech.mobility == 3
    assert {j.name for j in out.joints} - {j.name for j in mech.joints} == {
        "link5_E", "link5_link6", "link6_platform"
    }  # fmt: skip
    tgt = _trajectory(IDLER_SPEC)
    sol = inverse(out, tgt)
    assert sol.route == "closed form"
    b5, b6 = sol.motion["link5"], sol.motion["link6"]
    f, fd, _ = b5.point(complex(l5))
    p, pd, _ = b6.point(complex(l6))
    # the chain ends at the platform's point P, with the platform's velocity
    assert np.max(np.abs(p - tgt.position)) < 1e-12
    assert tgt.velocity is not None
    assert np.max(np.abs(pd - tgt.velocity)) < 1e-12
    # |EF| = l5 and |FP| = l6 at every sample, and the rates keep them (F's velocity
    # perpendicular to E -> F, the relative velocity P - F perpendicular to F -> P)
    assert np.max(np.abs(np.abs(f) - l5)) < 1e-12
    assert np.max(np.abs(np.abs(p - f) - l6)) < 1e-12
    assert np.max(np.abs(np.real(np.conj(f) * fd))) < 1e-12
    assert np.max(np.abs(np.real(np.conj(p - f) * (pd - fd)))) < 1e-12
    # elbow right: F on the right of E -> P
    assert np.all(np.imag(np.conj(p) * f) < 0)
    # the other elbow is the mirror image of F about the line E -> P
    other = add_idler_dyad(mech, IdlerDyad(rule.at, "E", "platform", "P", -rule.elbow, rule.links))
    f2 = inverse(other, tgt).motion["link5"].point(complex(l5))[0]
    mirrored = np.conj(f / p) * p
    assert np.max(np.abs(f2 - mirrored)) < 1e-12
    assert np.min(np.abs(f2 - f)) > 1e-3


def test_the_idler_dyad_is_generic_in_leg_count_and_geometry() -> None:
    # a 4-RPR with an off-centre pivot: the dyad closes wherever |l1 - l2| < |E P| < l1 + l2
    base = tuple(0.4 * cmath.exp(1j * math.radians(a)) for a in (0, 80, 170, 260))
    plat = tuple(0.08 * cmath.exp(1j * math.radians(a)) for a in (10, 100, 190, 280))
    mech = rpr(base, plat, (("E", (-0.15, -0.05)),))
    links = (RuleLink("i1", 0.2, 0.3, 0.1, 0.001), RuleLink("i2", 0.15, 0.2, 0.075, 0.001))
    out = add_idler_dyad(
        mech, IdlerDyad("balance.rules.0.idler_dyad", "E", "platform", "P", 1, links)
    )
    out.verify()
    t = np.linspace(0, 1, 7)
    p = 0.02 + 0.05 * t + 0.01j * t
    sol = inverse(out, Target("platform", t, p, angle=0.1 * t, velocity=0.05 + 0.01j + 0 * p))
    f = sol.motion["i1"].point(0.2 + 0j)[0]
    e = -0.15 - 0.05j
    assert np.max(np.abs(np.abs(f - e) - 0.2)) < 1e-12
    assert np.max(np.abs(np.abs(p - f) - 0.15)) < 1e-12
    # elbow +1: F on the left of E -> P
    assert np.all(np.imag(np.conj(p - e) * (f - e)) > 0)


def test_idler_dyad_errors_are_located_at_the_rule() -> None:
    mech = rpr((0.35 + 0j, -0.2 + 0.3j, -0.2 - 0.3j), (0.1 + 0j, -0.05 + 0.08j, -0.05 - 0.08j))
    links = (RuleLink("i1", 0.2, 0.3, 0.1, 0.001), RuleLink("i2", 0.15, 0.2, 0.075, 0.001))
    at = "balance.rules.1.idler_dyad"
    cases = [
        (IdlerDyad(at, "E", "platform", "P", 1, links), f"{at}.pivot", "ground has no point 'E'"),
        (IdlerDyad(at, "A1", "platfrm", "P", 1, links), f"{at}.to", "unknown moving body"),
        (IdlerDyad(at, "A1", "platform", "Q", 1, links), f"{at}.to", "has no point 'Q'"),
        (
            IdlerDyad(
                at, "A1", "platform", "P", 1, (RuleLink("rod1", 0.2, 0.3, 0.1, 0.0), links[1])
            ),
            f"{at}.links.0.name",
            "already a body",
        ),
    ]
    for rule, field, words in cases:
        with pytest.raises(DesignError) as e:
            add_idler_dyad(mech, rule)
        (d,) = e.value.diagnostics
        assert d.field == field and words in d.message, d


SR_SPEC = REPO / "specs" / "rpr3_scott_russell.yaml"


def _sr_rule(legs: tuple[str, ...]) -> ScottRussellDyad:
    ln = 0.25  # l_AB = l_BC of specs/rpr3_scott_russell.yaml
    return ScottRussellDyad(
        "balance.rules.0.scott_russell_dyad",
        legs,
        1,  # elbow: left
        (
            RuleLink("sr_crank", ln, 1.09, 0.125, 0.00738),
            RuleLink("sr_rod", ln, 1.1, 0.125, 0.5),
        ),
    )


def test_the_scott_russell_dyad_on_prismatic_legs_is_isosceles_along_the_trajectory() -> None:
    """Each leg A_i -> C_i at angle theta with |A_i C_i| = 2 l cos(beta): link 1 at
    theta + beta, link 2 at theta - beta (eqs. 72-79), their rates relative to the leg
    opposite, beta's rate that of |A_i C_i|."""
    base, platform = _paper_robot()
    mech = rpr(base, platform)
    out = add_scott_russell_dyads(mech, _sr_rule(("slide1", "slide2", "slide3")))
    out.verify()
    assert len(out.bodies) == len(mech.bodies) + 6 and out.mobility == 3
    # link 1 is pinned coaxially with the cylinder, on ground at A_i; link 2 to the rod at C
    assert out.joint("sr_crank2_A2").body_a == GROUND
    assert (out.joint("sr_rod2_rod2").body_b, out.joint("sr_rod2_rod2").point_b) == ("rod2", "C")
    sol = inverse(out, _trajectory(SR_SPEC))
    assert sol.route == "closed form"
    ln = 0.25
    for i in (1, 2, 3):
        crank, rod, cyl, piston = (
            sol.motion[f"{n}{i}"] for n in ("sr_crank", "sr_rod", "cylinder", "rod")
        )
        a = base[i - 1]
        c, vc, _ = piston.point(0j)
        th = np.angle(c - a)
        dist = np.abs(c - a)
        beta = np.arccos(dist / (2 * ln))
        assert np.max(np.abs(np.exp(1j * crank.angle) - np.exp(1j * (th + beta)))) < 1e-12
        assert np.max(np.abs(np.exp(1j * rod.angle) - np.exp(1j * (th - beta)))) < 1e-12
        w_rel = crank.omega - cyl.omega
        dist_rate = np.real(np.conj((c - a) / dist) * vc)
        assert np.max(np.abs(w_rel + dist_rate / (2 * ln * np.sin(beta)))) < 1e-9
        assert np.max(np.abs((rod.omega - cyl.omega) + w_rel)) < 1e-9
        c_end = rod.point(complex(ln))[0]
        assert np.max(np.abs(c_end - c)) < 1e-12


def _slider_crank(offset_pivot: bool = True) -> Mechanism:
    """Crank O-A driven, rod A-C, slider C on a ground guide along x through G (the line
    through G is where a Scott-Russell dyad's link 1 is pinned)."""
    ground = Body(
        GROUND,
        0.0,
        (0.0, 0.0),
        0.0,
        (("O", (0.0, 0.05) if offset_pivot else (0.0, 0.0)), ("G", (0.0, 0.0))),
    )
    bodies = (
        ground,
        Body("crank", 1.0, (0.05, 0.0), 0.001, (("O", (0.0, 0.0)), ("A", (0.1, 0.0)))),
        Body("rod", 1.0, (0.15, 0.0), 0.01, (("A", (0.0, 0.0)), ("C", (0.3, 0.0)))),
        Body("slider", 0.5, (0.0, 0.0), 0.0, (("C", (0.0, 0.0)),)),
    )
    joints = (
        Joint("O", "revolute", GROUND, "O", "crank", "O"),
        Joint("A", "revolute", "crank", "A", "rod", "A"),
        Joint("C", "revolute", "rod", "C", "slider", "C"),
        Joint("guide", "prismatic", GROUND, "G", "slider", "C", 0.0),
    )
    m = Mechanism(
        "slider_crank", bodies, joints, (InputMotion("O", "crank", 0.3, 2 * math.pi),),
        assembly=(AssemblyHint("C", 1),),
    )  # fmt: skip
    return decompose(m)


def test_the_scott_russell_dyad_on_a_slider_crank_closes_and_moves_over_a_turn() -> None:
    mech = _slider_crank()
    links = (RuleLink("sr1", 0.25, 1.0, 0.125, 0.005), RuleLink("sr2", 0.25, 1.0, 0.125, 0.05))
    rule = ScottRussellDyad("balance.rules.0.scott_russell_dyad", ("guide",), 1, links)
    out = decompose(add_scott_russell_dyads(mech, rule))
    out.verify()
    assert [d.kind for d in out.dyads] == ["RRP", "RRR"]
    theta = np.linspace(0, 2 * np.pi, 73)
    mo = solve(out, theta)
    c = mo["slider"].point(0j)[0]
    a1, a2 = mo["sr1"], mo["sr2"]
    # C on the guide line through G, |GB| = |BC| = l, the links' angles mirror about it
    assert np.max(np.abs(c.imag)) < 1e-12
    b = a1.point(0.25 + 0j)[0]
    assert np.max(np.abs(np.abs(b) - 0.25)) < 1e-12 and np.max(np.abs(np.abs(c - b) - 0.25)) < 1e-12
    assert np.max(np.abs(np.exp(1j * a2.angle) - np.exp(-1j * a1.angle))) < 1e-12
    assert np.max(np.abs(a2.omega + a1.omega)) < 1e-9  # theta_2' = -theta_1' (eq. 79)
    assert np.all(b.imag > 0)  # elbow +1: B left of G -> C


def test_scott_russell_dyad_needs_the_guide_line_through_a_pivot() -> None:
    mech = rpr((0.35 + 0j, -0.2 + 0.3j, -0.2 - 0.3j), (0.1 + 0j, -0.05 + 0.08j, -0.05 - 0.08j))
    bodies = tuple(
        Body(b.name, b.mass, b.com, b.inertia, (("A", (0.0, 0.0)), ("G", (0.0, 0.01))))
        if b.name == "cylinder2" else b
        for b in mech.bodies
    )  # fmt: skip
    joints = tuple(
        Joint(j.name, j.kind, j.body_a, "G", j.body_b, j.point_b) if j.name == "slide2" else j
        for j in mech.joints
    )
    off = Mechanism(mech.name, bodies, joints, mech.inputs, assembly=mech.assembly)
    links = (RuleLink("s", 0.25, 1.0, 0.1, 0.0), RuleLink("t", 0.25, 1.0, 0.1, 0.0))
    at = "balance.rules.2.scott_russell_dyad"
    with pytest.raises(DesignError) as e:
        add_scott_russell_dyads(off, ScottRussellDyad(at, ("slide1", "slide2"), 1, links))
    (d,) = e.value.diagnostics
    assert (
        d.field == f"{at}.legs.1" and "passes through no revolute joint of cylinder2" in d.message
    )
    with pytest.raises(DesignError) as e:
        add_scott_russell_dyads(mech, ScottRussellDyad(at, ("A1",), 1, links))
    assert "A1 is a revolute joint" in e.value.diagnostics[0].message
