"""`balance.rules` in a spec: validated with located errors, lowered to the IR's rules and
run by the pipeline after the assembly pass and before the strategy's synthesis (a
slider-crank given Scott-Russell links on its guide, then force-balanced)."""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler.errors import SpecError
from compiler.ir.config import LoadedSpec
from compiler.ir.rules import RuleLink, ScottRussellDyad
from compiler.passes.base import State
from compiler.pipeline import run
from compiler.spec.loader import load_text

REPO = Path(__file__).resolve().parents[1]
SPEC = REPO / "tests" / "data" / "slider_crank_scott_russell.yaml"
RULE = """\
  rules:
    - scott_russell_dyad:
        legs: [guide]
        length: 250 mm
        elbow: left
        links:
          - {name: sr_crank, mass: 0.4 kg, com: 125 mm, radius_of_gyration: 72 mm}
          - {name: sr_rod, mass: 0.4 kg, com: 125 mm, radius_of_gyration: 72 mm}
"""


def test_the_rule_is_lowered_with_si_values() -> None:
    text = SPEC.read_text()
    assert RULE in text
    spec = load_text(text, "x.yaml")
    assert isinstance(spec, LoadedSpec)
    link = RuleLink("sr_crank", 0.25, 0.4, 0.125, 0.4 * 0.072**2)
    rod = RuleLink("sr_rod", 0.25, 0.4, 0.125, 0.4 * 0.072**2)
    assert spec.balance.rules == (
        ScottRussellDyad("balance.rules.0.scott_russell_dyad", ("guide",), 1, (link, rod)),
    )
    assert "rules" in spec.inputs["balance"]


def test_the_pipeline_runs_the_rule_before_the_synthesis() -> None:
    spec = load_text(SPEC.read_text(), str(SPEC))
    assert isinstance(spec, LoadedSpec)
    seen: list[tuple[str, int]] = []

    def after(name: str, state: State) -> None:
        seen.append((name, len(state.mechanism.bodies)))

    state = run(spec, after)
    assert [n for n, _ in seen][:4] == [
        "topology",
        "assembly",
        "scott-russell-dyad",
        "counterweights",
    ]
    assert [b for _, b in seen][:3] == [4, 4, 6]
    mech = state.mechanism
    assert [d.kind for d in mech.dyads] == ["RRP", "RRR"]
    assert {c.body for c in mech.counterweights} == {"crank", "rod", "sr_crank"}
    # the original design (for the comparison) already carries the added links
    assert state.original is not None and "sr_rod" in {b.name for b in state.original.bodies}


SR = "balance.rules.0.scott_russell_dyad"


def _errors(text: str) -> list[str]:
    with pytest.raises(SpecError) as e:
        load_text(text, "x.yaml")
    return [str(d) for d in e.value.diagnostics]


@pytest.mark.parametrize(
    ("old", "new", "field", "words"),
    [
        ("legs: [guide]", "legs: [gide]", SR + ".legs.0", "unknown joint 'gide'"),
        ("legs: [guide]", "legs: [A]", SR + ".legs.0", "A is a revolute joint"),
        ("{name: sr_rod,", "{name: rod,", SR + ".links.1.name", "already a body"),
        ("elbow: left", "elbow: up", SR + ".elbow", "must be one of: left, right"),
        ("- scott_russell_dyad:", "- scott_russel_dyad:", "balance.rules.0.scott_russel_dyad",
         "unknown key"),
        ("length: 250 mm", "length: -250 mm", SR + ".length", "must be > 0"),
        ("radius_of_gyration: 72 mm}\n  ", "inertia: 0.002 kg m^2, radius_of_gyration: 72 mm}\n  ",
         SR + ".links.0.radius_of_gyration", "exactly one"),
    ],
)  # fmt: skip
def test_bad_rules_are_located(old: str, new: str, field: str, words: str) -> None:
    text = SPEC.read_text()
    assert old in text
    text = text.replace(old, new, 1)
    msgs = _errors(text)
    assert any(f": {field}: " in m and words in m for m in msgs), msgs
    line = next(i for i, s in enumerate(text.splitlines(), 1) if new.split("\n")[0] in s)
    assert any(m.startswith(f"x.yaml:{line}:") for m in msgs), (line, msgs)


IDLER = """\
    - idler_dyad:
        pivot: O
        to: slider.B
        elbow: right
        links:
          - {name: i1, length: 300 mm, mass: 0.3 kg, com: 150 mm, inertia: 0.002 kg m^2}
          - {name: i2, length: 200 mm, mass: 0.3 kg, com: 100 mm, inertia: 0.002 kg m^2}
"""


@pytest.mark.parametrize(
    ("old", "new", "field", "words"),
    [
        ("pivot: O", "pivot: Q", "balance.rules.1.idler_dyad.pivot", "unknown ground point 'Q'"),
        ("to: slider.B", "to: slidr.B", "balance.rules.1.idler_dyad.to", "unknown moving body"),
        ("to: slider.B", "to: slider.Z", "balance.rules.1.idler_dyad.to", "has no point 'Z'"),
        (
            "{name: i2,",
            "{name: sr_rod,",
            "balance.rules.1.idler_dyad.links.1.name",
            "already a body",
        ),
    ],
)
def test_bad_idler_rules_are_located(old: str, new: str, field: str, words: str) -> None:
    text = SPEC.read_text().replace(RULE, RULE + IDLER)
    spec = load_text(text, "x.yaml")  # the good one loads: two rules
    assert isinstance(spec, LoadedSpec) and len(spec.balance.rules) == 2
    msgs = _errors(text.replace(old, new, 1))
    assert any(f": {field}: " in m and words in m for m in msgs), msgs


def test_a_dyad_that_cannot_close_is_a_design_error_at_the_rule() -> None:
    from compiler.errors import DesignError

    text = SPEC.read_text().replace("length: 250 mm", "length: 150 mm")  # |GC| reaches 450 mm
    spec = load_text(text, "x.yaml")
    assert isinstance(spec, LoadedSpec)
    with pytest.raises(DesignError) as e:
        run(spec)
    (d,) = e.value.diagnostics
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "- scott_russell_dyad:" in s)
    assert (d.line, d.field) == (line, SR)
    assert "sr_crank_sr_rod does not close" in d.message and "scott-russell-dyad rule" in d.message


def test_an_idler_dyad_on_a_four_bar_is_balanced_by_the_strategy() -> None:
    import numpy as np

    from compiler.kinematics import solve

    path = REPO / "tests" / "data" / "fourbar_idler.yaml"
    spec = load_text(path.read_text(), str(path))
    assert isinstance(spec, LoadedSpec)
    state = run(spec)
    mech = state.mechanism
    assert {b.name for b in mech.bodies} >= {"i1", "i2"}
    assert {c.body for c in mech.counterweights} == {"crank", "rocker", "i1"}
    mo = solve(mech, np.linspace(0, 2 * np.pi, 37))
    e = complex(0.15, -0.15)
    f = mo["i1"].point(0.2 + 0j)[0]
    m = mo["coupler"].point(0.135 + 0j)[0]
    assert np.max(np.abs(np.abs(f - e) - 0.2)) < 1e-12
    assert np.max(np.abs(np.abs(m - f) - 0.25)) < 1e-12
    assert np.all(np.imag(np.conj(m - e) * (f - e)) < 0)  # elbow right of E -> M


def test_a_scott_russell_dyad_made_reactionless_by_the_momentum_synthesis() -> None:
    """Discs and counterweights on the links a rule adds, named as its pass names them; the
    balanced slider-crank's L and H vanish at any crank angle and speed (recomputed here
    from the design by the momentum model, not read from the synthesis)."""
    import numpy as np

    from compiler.kinematics import solve
    from compiler.model.momentum import momentum

    path = REPO / "tests" / "data" / "slider_crank_sr_reactionless.yaml"
    spec = load_text(path.read_text(), str(path))
    assert isinstance(spec, LoadedSpec)
    state = run(spec)
    mech, original = state.mechanism, state.original
    assert original is not None
    assert mech.counter_rotation("d_g").drive_joint == "sr_crank_G"
    assert {c.body for c in mech.counterweights} == {"crank", "rod", "sr_crank"}
    rng = np.random.default_rng(5)
    theta = rng.uniform(0, 2 * np.pi, 40)
    omega = rng.normal(size=40)
    l_bal, h_bal = momentum(mech, solve(mech, theta, omega))
    l_orig, h_orig = momentum(original, solve(original, theta, omega))
    assert np.max(np.abs(l_bal)) < 1e-12 * np.max(np.abs(l_orig))
    assert np.max(np.abs(h_bal)) < 1e-12 * np.max(np.abs(h_orig))
    assert np.max(np.abs(h_orig)) > 1e-2 and np.max(np.abs(l_orig)) > 1e-2  # unbalanced


def _check_errors(text: str) -> list[str]:
    """The located errors of `balance check`: of the loader, or of the passes (a disc on a
    link a rule adds is checked where the link exists)."""
    from compiler.errors import CompilerError

    with pytest.raises(CompilerError) as e:
        spec = load_text(text, "x.yaml")
        assert isinstance(spec, LoadedSpec)
        run(spec)
    return [str(d) for d in e.value.diagnostics]


def test_a_disc_on_a_point_the_rule_does_not_add_is_located() -> None:
    path = REPO / "tests" / "data" / "slider_crank_sr_reactionless.yaml"
    good = path.read_text()
    text = good.replace("drive: {joint: sr_crank_G,", "drive: {joint: sr_crank_H,")
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "sr_crank_H" in s)
    (msg,) = _check_errors(text)
    assert msg.startswith(f"x.yaml:{line}:")
    assert "balance.discs.d_g.drive.joint: unknown joint 'sr_crank_H'" in msg
    text = good.replace("carrier: crank, at: A,", "carrier: sr_rod, at: A,")
    (msg,) = _check_errors(text)
    assert "balance.discs.d_rod.at: body 'sr_rod' has no point 'A'" in msg


def test_a_robot_written_with_legs_and_an_idler_rule_is_force_balanced_as_eq_65_says() -> None:
    """Legs shorthand + idler_dyad rule + momentum synthesis on a pose-driven 3-RPR: the
    counterweights solved at random poses near the start equal the closed form of
    Briot & Arakelian eq. (65) with no counterweight on the rods (m_cw2 = 0)."""
    path = REPO / "tests" / "data" / "rpr3_legs_force.yaml"
    spec = load_text(path.read_text(), str(path))
    assert isinstance(spec, LoadedSpec)
    state = run(spec)
    masses = {c.body: c.mass for c in state.mechanism.counterweights}
    m1, m2, mp, m5, m6 = 0.75, 0.37, 1.0, 0.42, 0.47
    r1, r2, rcw1 = 0.025, 0.025, -0.025  # A S1, the rod's com from C towards A, A M1 (m)
    r5 = r6 = 0.5  # centres of mass at half of E F and F P
    rcw5 = rcw6 = -0.5  # counterweights at -0.5 E F and -0.5 F P
    m_cw1 = -(m1 * r1 - m2 * r2) / rcw1
    m_cw6 = -(3 * m2 + mp + m6 * r6) / rcw6
    m_cw5 = -(3 * m2 + mp + m5 * r5 + m6 + m_cw6) / rcw5
    for i in (1, 2, 3):
        assert masses[f"cylinder{i}"] == pytest.approx(m_cw1, rel=1e-9)
    assert masses["link6"] == pytest.approx(m_cw6, rel=1e-9)
    assert masses["link5"] == pytest.approx(m_cw5, rel=1e-9)
    assert (m_cw1, m_cw5, m_cw6) == pytest.approx((0.38, 14.96, 4.69), rel=1e-12)
