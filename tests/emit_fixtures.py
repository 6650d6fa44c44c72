"""A hand-made compile result for the emitter tests: the four-bar of specs/fourbar_force.yaml
(Briot & Arakelian 2016, section 2.3.1), force-balanced by counterweights on crank and rocker.

Built without the loader and the pipeline, so the emitters are tested on their own."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import sympy as sp

from compiler.emit.escape import latex_symbol
from compiler.ir.config import (
    BalanceConfig,
    CounterweightRequest,
    LoadedSpec,
    VerifyConfig,
)
from compiler.ir.derivation import (
    Derivation,
    DesignValue,
    Equation,
    PaperComparison,
    Step,
    SymbolInfo,
)
from compiler.ir.mechanism import Body, Counterweight, Dyad, InputMotion, Joint, Mechanism
from compiler.ir.stages import Stage, ordered

NASTY = "Four-bar \\input{/etc/passwd} 100% $x$ a_b {c} #1 ~ ^ & line\nbreak\\\\ \\end{document}"

L1, L2, L3, BASE = 0.2, 0.27, 0.25, 0.3
M1 = M2 = M3 = 1.0
R1, R2, R3 = 0.1, 0.135, 0.125
K1, K2, K3 = 0.056, 0.135, 0.086
R_CW1, R_CW2 = -0.1, -0.25
# Mass moments: crank K1 = m1 r1 + m2 (l2 - r2)/l2 l1, rocker K3 = m3 r3 + m2 r2/l2 l3;
# each counterweight cancels its link's: m_cw r_cw = -K.
M_CW1 = -(M1 * R1 + M2 * (L2 - R2) / L2 * L1) / R_CW1  # 2 kg
M_CW2 = -(M3 * R3 + M2 * R2 / L2 * L3) / R_CW2  # 1 kg


@dataclass(frozen=True)
class FakeResult:
    spec: LoadedSpec
    original: Mechanism
    balanced: Mechanism
    derivation: Derivation

    @property
    def stages(self) -> tuple[Stage, ...]:
        return ordered(self.original, (), self.balanced)


def fourbar_mechanism() -> Mechanism:
    bodies = (
        Body("ground", 0.0, (0.0, 0.0), 0.0, (("O", (0.0, 0.0)), ("C", (BASE, 0.0)))),
        Body("crank", M1, (R1, 0.0), M1 * K1**2, (("O", (0.0, 0.0)), ("A", (L1, 0.0)))),
        Body("coupler", M2, (R2, 0.0), M2 * K2**2, (("A", (0.0, 0.0)), ("B", (L2, 0.0)))),
        Body("rocker", M3, (R3, 0.0), M3 * K3**2, (("C", (0.0, 0.0)), ("B", (L3, 0.0)))),
    )
    joints = (
        Joint("O", "revolute", "ground", "O", "crank", "O"),
        Joint("A", "revolute", "crank", "A", "coupler", "A"),
        Joint("B", "revolute", "coupler", "B", "rocker", "B"),
        Joint("C", "revolute", "ground", "C", "rocker", "C"),
    )
    mech = Mechanism(
        name="fourbar_force",
        bodies=bodies,
        joints=joints,
        inputs=(InputMotion(joint="O", body="crank", angle0=0.0, speed=20.0 * math.pi),),
        dyads=(
            Dyad(
                "RRR",
                link="coupler",
                other="rocker",
                joint_link="A",
                middle="B",
                joint_other="C",
                mode=+1,
            ),
        ),
    )
    mech.verify()
    return mech


def fourbar_inputs(description: str) -> dict[str, object]:
    def body(mass: float, com: float, k: float, pts: dict[str, list[float]]) -> dict[str, object]:
        return {"mass": mass, "com": [com, 0.0], "radius_of_gyration": k, "points": pts}

    return {
        "spec_version": 1,
        "name": "fourbar_force",
        "description": description,
        "mechanism": {
            "kind": "planar-linkage",
            "bodies": {
                "ground": {"points": {"O": [0.0, 0.0], "C": [BASE, 0.0]}},
                "crank": body(M1, R1, K1, {"O": [0.0, 0.0], "A": [L1, 0.0]}),
                "coupler": body(M2, R2, K2, {"A": [0.0, 0.0], "B": [L2, 0.0]}),
                "rocker": body(M3, R3, K3, {"C": [0.0, 0.0], "B": [L3, 0.0]}),
            },
            "joints": {
                "O": {"type": "revolute", "connects": ["ground.O", "crank.O"]},
                "A": {"type": "revolute", "connects": ["crank.A", "coupler.A"]},
                "B": {"type": "revolute", "connects": ["coupler.B", "rocker.B"]},
                "C": {"type": "revolute", "connects": ["ground.C", "rocker.C"]},
            },
            "assembly": {"B": {"left_of": ["A", "C"]}},
            "input": {"joint": "O", "angle": 0.0, "speed": 20.0 * math.pi},
        },
        "balance": {
            "strategy": "counterweights",
            "counterweights": {"crank": {"radius": 0.1}, "rocker": {"radius": 0.25}},
        },
        "verify": {"cycles": 1, "samples": 360},
    }


def _sym(name: str, base: str, sub: str, meaning: str, value: float | None, unit: str):
    s = sp.Symbol(name, real=True)
    return s, SymbolInfo(s, latex_symbol(base, sub), meaning, value, unit)


def fourbar_derivation(text: str = "") -> Derivation:
    table = {}
    for name, base, sub, meaning, value, unit in (
        ("m1", "m", "1", "mass of the crank", M1, "kg"),
        ("m2", "m", "2", "mass of the coupler", M2, "kg"),
        ("m3", "m", "3", "mass of the rocker", M3, "kg"),
        ("r1", "r", "1", "crank centre of mass from O", R1, "m"),
        ("r2", "r", "2", "coupler centre of mass from A", R2, "m"),
        ("r3", "r", "3", "rocker centre of mass from C", R3, "m"),
        ("l1", "l", "1", "crank length OA", L1, "m"),
        ("l2", "l", "2", "coupler length AB", L2, "m"),
        ("l3", "l", "3", "rocker length CB", L3, "m"),
        ("r_cw1", "r", "cw1", "crank counterweight position", R_CW1, "m"),
        ("r_cw2", "r", "cw2", "rocker counterweight position", R_CW2, "m"),
        ("m_cw1", "m", "cw1", "crank counterweight mass", M_CW1, "kg"),
        ("m_cw2", "m", "cw2", "rocker counterweight mass", M_CW2, "kg"),
        ("theta1", r"\theta", "1", "crank angle", None, "rad"),
        ("I1", "I", "1", "crank moment of inertia", M1 * K1**2, "kg m^2"),
    ):
        table[name] = _sym(name, base, sub, meaning, value, unit)
    s = {k: v[0] for k, v in table.items()}
    t = sp.Symbol("t", real=True)
    k1 = s["m1"] * s["r1"] + s["m2"] * (s["l2"] - s["r2"]) / s["l2"] * s["l1"]
    k3 = s["m3"] * s["r3"] + s["m2"] * s["r2"] / s["l2"] * s["l3"]
    th = sp.Function("theta1")(t)
    steps = (
        Step(
            "Linear momentum",
            "The momentum of the whole mechanism is linear in the point velocities. " + text,
            (
                Equation(
                    sp.Symbol("L_x"),
                    -k1 * sp.sin(th) * sp.Derivative(th, t),
                    "eq. (14)",
                ),
                Equation(s["I1"], s["m1"] * sp.Symbol("k1") ** 2),
            ),
        ),
        Step(
            "Counterweights",
            "Each counterweight cancels the mass moment of its link.",
            (
                Equation(s["m_cw1"], -k1 / s["r_cw1"], "eq. (23)"),
                Equation(s["m_cw2"], -k3 / s["r_cw2"], "eq. (24)"),
            ),
        ),
    )
    results = (
        DesignValue("counterweight.crank.mass", M_CW1, "kg", "crank counterweight mass", 2.0),
        DesignValue("counterweight.rocker.mass", M_CW2, "kg", "rocker counterweight mass", 1.1),
        DesignValue("counterweight.rocker.radius", 0.25, "m", "rocker counterweight radius"),
    )
    comparisons = (
        PaperComparison("eq. (23)", "m_cw1 = 2 kg", f"m_cw1 = {M_CW1:g} kg", True),
        PaperComparison(
            "eq. (24)",
            "sin(alpha) in the denominator",
            "cos(alpha)",
            False,
            "misprint M1 " + text,
        ),
    )
    return Derivation(
        strategy="counterweights",
        summary="Force balancing by two counterweights (crank and rocker). " + text,
        symbols=tuple(v[1] for v in table.values()),
        steps=steps,
        results=results,
        comparisons=comparisons,
        claims=("shaking_force",),
    )


def fourbar_result(description: str = "", text: str = "") -> FakeResult:
    original = fourbar_mechanism()
    cws = (
        Counterweight("cw_crank", "crank", (R_CW1, 0.0), M_CW1, 0.0, abs(R_CW1)),
        Counterweight("cw_rocker", "rocker", (R_CW2, 0.0), M_CW2, 0.0, abs(R_CW2)),
    )
    balanced = original.with_counterweights(cws, "fourbar_force_balanced")
    balanced.verify()
    desc = description or (
        "In-line four-bar of Briot & Arakelian section 2.3.1, force-balanced by counterweights."
    )
    spec = LoadedSpec(
        path="specs/fourbar_force.yaml",
        name="fourbar_force",
        description=desc,
        mechanism=replace(original, dyads=()),
        balance=BalanceConfig(
            "counterweights",
            (
                CounterweightRequest("crank", radius=0.1),
                CounterweightRequest("rocker", radius=0.25),
            ),
        ),
        verify=VerifyConfig(),
        inputs=fourbar_inputs(desc),
    )
    return FakeResult(spec, original, balanced, fourbar_derivation(text))


def slider_crank_result() -> FakeResult:
    """The slider-crank of specs/slider_crank_force.yaml, force-balanced by counterweights on
    crank and rod (rod: its mass and the slider's moved to A; crank: everything moved to O)."""
    m1, r1, k1, l1 = 0.8, 0.04, 0.035, 0.1
    m2, r2, k2, l2 = 0.6, 0.12, 0.1, 0.35
    m3, i3 = 0.5, 0.0004
    r_cw_rod, r_cw_crank = -0.1, -0.08
    m_cw_rod = -(m2 * r2 + m3 * l2) / r_cw_rod
    m_cw_crank = -(m1 * r1 + (m2 + m3 + m_cw_rod) * l1) / r_cw_crank
    bodies = (
        Body("ground", 0.0, (0.0, 0.0), 0.0, (("O", (0.0, 0.0)), ("G", (0.0, 0.0)))),
        Body("crank", m1, (r1, 0.0), m1 * k1**2, (("O", (0.0, 0.0)), ("A", (l1, 0.0)))),
        Body("rod", m2, (r2, 0.0), m2 * k2**2, (("A", (0.0, 0.0)), ("B", (l2, 0.0)))),
        Body("slider", m3, (0.0, 0.0), i3, (("B", (0.0, 0.0)),)),
    )
    joints = (
        Joint("O", "revolute", "ground", "O", "crank", "O"),
        Joint("A", "revolute", "crank", "A", "rod", "A"),
        Joint("B", "revolute", "rod", "B", "slider", "B"),
        Joint("guide", "prismatic", "ground", "G", "slider", "B", 0.0),
    )
    original = Mechanism(
        name="slider_crank_force",
        bodies=bodies,
        joints=joints,
        inputs=(InputMotion("O", "crank", math.radians(30.0), 40.0 * math.pi),),
        dyads=(Dyad("RRP", "rod", "slider", "A", "B", "guide", +1),),
    )
    original.verify()
    cws = (
        Counterweight("cw_crank", "crank", (r_cw_crank, 0.0), m_cw_crank, 0.0, abs(r_cw_crank)),
        Counterweight("cw_rod", "rod", (r_cw_rod, 0.0), m_cw_rod, 0.0, abs(r_cw_rod)),
    )
    balanced = original.with_counterweights(cws, "slider_crank_force_balanced")
    balanced.verify()
    spec = LoadedSpec(
        path="specs/slider_crank_force.yaml",
        name="slider_crank_force",
        description="In-line slider-crank force-balanced by counterweights on crank and rod.",
        mechanism=replace(original, dyads=()),
        balance=BalanceConfig(
            "counterweights",
            (CounterweightRequest("crank", radius=0.08), CounterweightRequest("rod", radius=0.1)),
        ),
        verify=VerifyConfig(),
        inputs={"name": "slider_crank_force"},
    )
    derivation = Derivation(
        strategy="counterweights",
        summary="Force balancing by two counterweights (crank and rod).",
        symbols=(),
        steps=(),
        results=(
            DesignValue("counterweight.crank.mass", m_cw_crank, "kg", "crank counterweight mass"),
            DesignValue("counterweight.rod.mass", m_cw_rod, "kg", "rod counterweight mass"),
        ),
        claims=("shaking_force",),
    )
    return FakeResult(spec, original, balanced, derivation)
