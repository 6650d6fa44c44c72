"""Hand-built IR mechanisms for tests that must not depend on the spec loader."""

from __future__ import annotations

from typing import TYPE_CHECKING

from compiler.ir.mechanism import AssemblyHint, Body, Counterweight, InputMotion, Joint, Mechanism
from compiler.passes.topology import decompose

if TYPE_CHECKING:
    from compiler.pipeline import CompileResult


def fourbar(
    d: float = 0.30,
    l1: float = 0.2,
    l2: float = 0.27,
    l3: float = 0.25,
    side: int = 1,
    speed: float = 62.83185307179586,
    angle0: float = 0.0,
) -> Mechanism:
    """The four-bar of Briot & Arakelian section 2.3.1 (base length d chosen)."""
    bodies = (
        Body("ground", 0.0, (0.0, 0.0), 0.0, (("O", (0.0, 0.0)), ("C", (d, 0.0)))),
        Body("crank", 1.0, (0.1, 0.0), 1.0 * 0.056**2, (("O", (0.0, 0.0)), ("A", (l1, 0.0)))),
        Body("coupler", 1.0, (0.135, 0.0), 1.0 * 0.135**2, (("A", (0.0, 0.0)), ("B", (l2, 0.0)))),
        Body("rocker", 1.0, (0.125, 0.0), 1.0 * 0.086**2, (("C", (0.0, 0.0)), ("B", (l3, 0.0)))),
    )
    joints = (
        Joint("O", "revolute", "ground", "O", "crank", "O"),
        Joint("A", "revolute", "crank", "A", "coupler", "A"),
        Joint("B", "revolute", "coupler", "B", "rocker", "B"),
        Joint("C", "revolute", "ground", "C", "rocker", "C"),
    )
    m = Mechanism(
        "fourbar",
        bodies,
        joints,
        (InputMotion("O", "crank", angle0, speed),),
        assembly=(AssemblyHint("B", side, ("A", "C")),),
    )
    return decompose(m)


def slider_crank(
    r: float = 0.1,
    rod: float = 0.35,
    offset: float = 0.0,
    side: int = 1,
    speed: float = 125.66370614359172,
    angle0: float = 0.5,
) -> Mechanism:
    bodies = (
        Body("ground", 0.0, (0.0, 0.0), 0.0, (("O", (0.0, 0.0)), ("G", (0.0, offset)))),
        Body("crank", 0.8, (0.04, 0.0), 0.8 * 0.035**2, (("O", (0.0, 0.0)), ("A", (r, 0.0)))),
        Body("rod", 0.6, (0.12, 0.0), 0.6 * 0.1**2, (("A", (0.0, 0.0)), ("B", (rod, 0.0)))),
        Body("slider", 0.5, (0.0, 0.0), 0.0004, (("B", (0.0, 0.0)),)),
    )
    joints = (
        Joint("O", "revolute", "ground", "O", "crank", "O"),
        Joint("A", "revolute", "crank", "A", "rod", "A"),
        Joint("B", "revolute", "rod", "B", "slider", "B"),
        Joint("guide", "prismatic", "ground", "G", "slider", "B", 0.0),
    )
    m = Mechanism(
        "slider_crank",
        bodies,
        joints,
        (InputMotion("O", "crank", angle0, speed),),
        assembly=(AssemblyHint("B", side),),
    )
    return decompose(m)


def slotted_lever(
    r: float = 0.1,
    d: float = 0.25,
    offset: float = 0.0,
    axis: float = 0.0,
    side: int = 1,
    speed: float = 31.41592653589793,
    angle0: float = 0.3,
    pin: tuple[float, float] = (0.01, 0.02),
) -> Mechanism:
    """Crank O-A and an RPR group: the sleeve, pinned at A, slides (prismatic joint `slide`)
    on the lever, pinned to the ground at C a distance d from O (an oscillating cylinder).
    The lever's guide passes `offset` beside its pin C, at `axis` to its x axis; the
    sleeve's pin A is at `pin` from its guided point S."""
    bodies = (
        Body("ground", 0.0, (0.0, 0.0), 0.0, (("O", (0.0, 0.0)), ("C", (d, 0.0)))),
        Body("crank", 0.8, (0.04, 0.0), 0.8 * 0.035**2, (("O", (0.0, 0.0)), ("A", (r, 0.0)))),
        Body(
            "lever",
            0.9,
            (0.15, 0.01),
            0.9 * 0.11**2,
            (("C", (0.0, 0.0)), ("G", (0.05, offset))),
        ),
        Body("sleeve", 0.4, (0.02, -0.01), 0.4 * 0.03**2, (("A", pin), ("S", (0.0, 0.0)))),
    )
    joints = (
        Joint("O", "revolute", "ground", "O", "crank", "O"),
        Joint("A", "revolute", "crank", "A", "sleeve", "A"),
        Joint("slide", "prismatic", "lever", "G", "sleeve", "S", axis),
        Joint("C", "revolute", "ground", "C", "lever", "C"),
    )
    m = Mechanism(
        "slotted_lever",
        bodies,
        joints,
        (InputMotion("O", "crank", angle0, speed),),
        assembly=(AssemblyHint("slide", side),),
    )
    return decompose(m)


def fivebar(
    d: float = 0.2,
    r1: float = 0.06,
    r2: float = 0.05,
    l1: float = 0.2,
    l2: float = 0.19,
    speeds: tuple[float, float] = (4 * 3.141592653589793, 6 * 3.141592653589793),
    angles0: tuple[float, float] = (0.0, 1.0),
    side: int = 1,
) -> Mechanism:
    """A five-bar: cranks O1-A1 and O2-A2 (two inputs), couplers A1-P and A2-P pinned at P."""
    bodies = (
        Body("ground", 0.0, (0.0, 0.0), 0.0, (("O1", (0.0, 0.0)), ("O2", (d, 0.0)))),
        Body("crank1", 0.5, (0.02, 0.0), 0.5 * 0.025**2, (("O1", (0.0, 0.0)), ("A1", (r1, 0.0)))),
        Body("crank2", 0.4, (0.015, 0.005), 0.4 * 0.02**2, (("O2", (0.0, 0.0)), ("A2", (r2, 0.0)))),
        Body("link1", 0.7, (0.1, 0.0), 0.7 * 0.06**2, (("A1", (0.0, 0.0)), ("P", (l1, 0.0)))),
        Body("link2", 0.6, (0.09, 0.01), 0.6 * 0.055**2, (("A2", (0.0, 0.0)), ("P", (l2, 0.0)))),
    )
    joints = (
        Joint("O1", "revolute", "ground", "O1", "crank1", "O1"),
        Joint("O2", "revolute", "ground", "O2", "crank2", "O2"),
        Joint("A1", "revolute", "crank1", "A1", "link1", "A1"),
        Joint("A2", "revolute", "crank2", "A2", "link2", "A2"),
        Joint("P", "revolute", "link1", "P", "link2", "P"),
    )
    m = Mechanism(
        "fivebar",
        bodies,
        joints,
        (
            InputMotion("O1", "crank1", angles0[0], speeds[0]),
            InputMotion("O2", "crank2", angles0[1], speeds[1]),
        ),
        assembly=(AssemblyHint("P", side, ("A2", "A1")),),
    )
    return decompose(m)


def rpr3(
    base: float = 0.5,
    platform: float = 0.12,
    pin: float = 0.1,
    offset: float = 0.0,
) -> Mechanism:
    """A 3-RPR planar parallel robot: base pivots B1-B3 on a circle of radius `base`, the
    platform's pivots P1-P3 on a circle of radius `platform`; leg i is a cylinder
    `lower_i` (pinned at B_i, guide along its x axis `offset` beside B_i) and a rod
    `upper_i` (slides in it, pinned to the platform at `pin` along the guide beyond its
    guided point). Inputs: the three prismatic joints (actuated legs). Not decomposed:
    its forward kinematics is not a chain of class-two groups; its inverse is."""
    import math

    bodies = [
        Body(
            "ground",
            0.0,
            (0.0, 0.0),
            0.0,
            tuple(
                (f"B{i}", (base * math.cos(a), base * math.sin(a)))
                for i, a in ((1, math.radians(-90)), (2, math.radians(30)), (3, math.radians(150)))
            ),
        ),
        Body(
            "platform",
            1.5,
            (0.0, 0.0),
            1.5 * 0.07**2,
            tuple(
                (f"P{i}", (platform * math.cos(a), platform * math.sin(a)))
                for i, a in ((1, math.radians(-90)), (2, math.radians(30)), (3, math.radians(150)))
            ),
        ),
    ]
    joints = []
    inputs = []
    hints = []
    for i in (1, 2, 3):
        bodies.append(
            Body(
                f"lower{i}",
                0.8,
                (0.08, 0.0),
                0.8 * 0.05**2,
                (("B", (0.0, 0.0)), ("G", (0.0, offset))),
            )
        )
        bodies.append(
            Body(
                f"upper{i}", 0.5, (0.05, 0.0), 0.5 * 0.04**2, (("S", (0.0, 0.0)), ("P", (pin, 0.0)))
            )
        )
        joints += [
            Joint(f"B{i}", "revolute", "ground", f"B{i}", f"lower{i}", "B"),
            Joint(f"s{i}", "prismatic", f"lower{i}", "G", f"upper{i}", "S", 0.0),
            Joint(f"P{i}", "revolute", f"upper{i}", "P", "platform", f"P{i}"),
        ]
        inputs.append(InputMotion(f"s{i}", f"upper{i}", 0.3, 0.1))
        hints.append(AssemblyHint(f"s{i}", 1))
    m = Mechanism("rpr3", tuple(bodies), tuple(joints), tuple(inputs), assembly=tuple(hints))
    m.verify()
    return m


# ---- balanced by hand: counterweights from the paper's conditions, not the synthesis pass
def _c(p: tuple[float, float]) -> complex:
    return complex(p[0], p[1])


def _counterweight(body: str, w: complex, r: float, scale: float = 1.0) -> Counterweight:
    """The counterweight of mass moment w (body frame) at distance r from the origin."""
    pos = r * w / abs(w)
    return Counterweight(f"{body}__cw", body, (pos.real, pos.imag), scale * abs(w) / r, 0.0, r)


def balanced_fourbar(scale: float = 1.0) -> tuple[Mechanism, Mechanism]:
    m = fourbar()
    crank, coupler, rocker = m.body("crank"), m.body("coupler"), m.body("rocker")
    l1 = _c(crank.point("A"))
    l2 = abs(_c(coupler.point("B")) - _c(coupler.point("A")))
    l3 = _c(rocker.point("B"))
    s2 = _c(coupler.com)
    w1 = -(crank.mass * _c(crank.com) + coupler.mass * l1 * (1 - s2 / l2))
    w3 = -(rocker.mass * _c(rocker.com) + coupler.mass * s2 * l3 / l2)
    cws = (_counterweight("crank", w1, 0.1, scale), _counterweight("rocker", w3, 0.25))
    return m, m.with_counterweights(cws, "fourbar_balanced")


def balanced_slider_crank(scale: float = 1.0) -> tuple[Mechanism, Mechanism]:
    m = slider_crank()
    crank, rod, slider = m.body("crank"), m.body("rod"), m.body("slider")
    length = abs(_c(rod.point("B")) - _c(rod.point("A")))
    # Rod (frame at A, x to B) plus slider: their mass moment about A must vanish.
    w2 = -(rod.mass * _c(rod.com) + slider.mass * length)
    cw2 = _counterweight("rod", w2, 0.1)
    # Then rod, its counterweight and the slider act as a point mass at A on the crank.
    w1 = -(crank.mass * _c(crank.com) + (rod.mass + cw2.mass + slider.mass) * _c(crank.point("A")))
    cws = (_counterweight("crank", w1, 0.08, scale), cw2)
    return m, m.with_counterweights(cws, "slider_crank_balanced")


def compile_result(original: Mechanism, balanced: Mechanism) -> CompileResult:
    """The two models as the pipeline's result (no derivation), for the emitters."""
    from compiler.ir.config import BalanceConfig, LoadedSpec, VerifyConfig
    from compiler.ir.derivation import Derivation
    from compiler.passes.simulation import choose
    from compiler.pipeline import CompileResult

    spec = LoadedSpec(
        path="<test>",
        name=original.name,
        description="",
        mechanism=original,
        balance=BalanceConfig("counterweights", ()),
        verify=VerifyConfig(),
    )
    return CompileResult(
        spec,
        original,
        balanced,
        Derivation("counterweights", "", (), (), (), claims=("shaking_force",)),
        choose(
            {"original": original, "balanced": balanced},
            spec.verify.tolerances.dynamic_time_step,
            spec.verify.cycles,
        ),
    )
