"""Structural rules a spec asks for (`balance.rules`, docs/spec.md "Structural rules"): each
adds bodies and joints to the mechanism before the strategy's synthesis passes
(compiler/passes/rules/). SI units; `at` is the rule's field path in the spec, where its
design errors are located."""

from __future__ import annotations

import cmath
from dataclasses import dataclass

from compiler.ir.names import fresh


@dataclass(frozen=True)
class RuleLink:
    """An added link: frame origin at its first joint, x axis towards its second joint;
    centre of mass `com` along that axis from the first joint."""

    name: str
    length: float
    mass: float
    com: float
    inertia: float  # about its centre of mass, kg m^2


@dataclass(frozen=True)
class IdlerDyad:
    """Two links and three revolute joints between the ground point `pivot` and point
    `point` of the moving body `body`: the first link pivoted on ground, the second pinned
    to the body. `elbow` = +1 puts their middle joint on the left of the directed line
    pivot -> point, -1 on the right."""

    at: str
    pivot: str  # a ground point
    body: str
    point: str
    elbow: int
    links: tuple[RuleLink, RuleLink]


@dataclass(frozen=True)
class ScottRussellDyad:
    """On each prismatic joint of `legs` (guide body, slider), two links of equal length
    from the pivot A of the guide line (the guide body's revolute joint on that line, or
    the guide point when the guide is ground) to the slider's point C on the line: the
    Scott-Russell mechanism A-B-C (|AB| = |BC|, C on a line through A). `elbow` = +1 puts
    B on the left of the directed line A -> C. Leg k's links are `<name><k>` when there are
    several legs."""

    at: str
    legs: tuple[str, ...]
    elbow: int
    links: tuple[RuleLink, RuleLink]  # A-B and B-C, both of the dyad's length


Rule = IdlerDyad | ScottRussellDyad


def dyad_names(
    taken: set[str], first: str, second: str, start_point: str, end_body: str
) -> tuple[str, str, str]:
    """The three joints of an added dyad from point `start_point` to body `end_body`:
    `<first>_<start point>`, `<first>_<second>`, `<second>_<end body>` (with `_` appended
    while taken; added to `taken`). Each link's points are named after its joints. The
    spec's checks and the rule's pass name them alike."""
    return (
        fresh(taken, f"{first}_{start_point}"),
        fresh(taken, f"{first}_{second}"),
        fresh(taken, f"{second}_{end_body}"),
    )


def pick_pivot(
    guide_point: complex, axis: float, candidates: list[tuple[str, complex, bool]], length: float
) -> str | None:
    """The revolute joint of a guide body that a Scott-Russell dyad's link 1 is pinned
    coaxially with: of `candidates` (joint name, its point on the guide body, whether it
    joins the ground), those on the guide line through `guide_point` with direction `axis`
    (within 1e-9 of the dyad's size), the one to the ground first, then by name; None if
    the line passes through none."""
    u = cmath.exp(1j * axis)
    on_line = [
        (not to_ground, name)
        for name, q, to_ground in candidates
        if abs(((q - guide_point) * u.conjugate()).imag) <= 1e-9 * max(length, abs(q - guide_point))
    ]
    return min(on_line)[1] if on_line else None
