"""Hand-built IR mechanisms for tests that must not depend on the spec loader."""

from __future__ import annotations

from compiler.ir.mechanism import AssemblyHint, Body, InputMotion, Joint, Mechanism
from compiler.passes.topology import decompose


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
