"""What the structural rules share: the added link as a body, fresh names, located design
errors, and the pass that applies a rule and re-decomposes the result."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from compiler.errors import DesignError
from compiler.ir.mechanism import AssemblyHint, Body, Joint, Mechanism
from compiler.ir.names import fresh
from compiler.ir.rules import RuleLink
from compiler.passes.base import State


def fail(mech: Mechanism, at: str, message: str) -> DesignError:
    return DesignError([mech.diagnostic(at, message)])


def taken(mech: Mechanism) -> set[str]:
    """Names in the models' one namespace: bodies, joints, counter-rotations."""
    names = {b.name for b in mech.bodies} | {j.name for j in mech.joints}
    return names | {d.name for d in mech.counter_rotations}


def check_new(mech: Mechanism, names: set[str], links: tuple[RuleLink, ...], at: str) -> None:
    """The added links need names of their own (DesignError at `at`.links.k.name)."""
    for k, link in enumerate(links):
        if link.name in names:
            raise fail(
                mech, f"{at}.links.{k}.name", f"{link.name!r} is already a body or joint name"
            )
        names.add(link.name)


def link_body(link: RuleLink, first: str, second: str) -> Body:
    """The link as a body: origin at its first joint, x axis towards the second."""
    return Body(
        link.name,
        link.mass,
        (link.com, 0.0),
        link.inertia,
        ((first, (0.0, 0.0)), (second, (link.length, 0.0))),
    )


def add_dyad(
    mech: Mechanism,
    names: set[str],
    links: tuple[RuleLink, RuleLink],
    start: tuple[str, str],
    end: tuple[str, str],
    elbow: int,
) -> Mechanism:
    """An RRR dyad from point `start` (body, point) to point `end`: links[0] pinned at
    start, links[1] at end, the middle joint left (elbow +1) or right (-1) of the line
    start -> end. Joints named `<link1>_<start point>`, `<link1>_<link2>`,
    `<link2>_<end body>`; each link's points are named after its joints."""
    first, second = links
    j_start = fresh(names, f"{first.name}_{start[1]}")
    j_mid = fresh(names, f"{first.name}_{second.name}")
    j_end = fresh(names, f"{second.name}_{end[0]}")
    bodies = (link_body(first, j_start, j_mid), link_body(second, j_mid, j_end))
    joints = (
        Joint(j_start, "revolute", start[0], start[1], first.name, j_start),
        Joint(j_mid, "revolute", first.name, j_mid, second.name, j_mid),
        Joint(j_end, "revolute", second.name, j_end, end[0], end[1]),
    )
    return replace(
        mech,
        bodies=mech.bodies + bodies,
        joints=mech.joints + joints,
        dyads=(),
        assembly=mech.assembly + (AssemblyHint(j_mid, elbow, (j_start, j_end)),),
    )


def settle(before: Mechanism, after: Mechanism) -> Mechanism:
    """`after` decomposed again and its motion checked as the assembly pass checks it
    (over the inputs' turn, or pose by pose along a prescribed trajectory) when `before`
    was decomposed; left undecomposed otherwise."""
    if not before.dyads:
        return after
    from compiler.passes.assembly import check_motion
    from compiler.passes.topology import decompose

    out = decompose(after)
    if out.drive is not None:  # a prescribed output pose: the trajectory's checks
        from compiler.passes.pose_assembly import check_driven

        return check_driven(out)
    check_motion(out)
    return out


@dataclass(frozen=True)
class RulePass:
    rule: Any
    add: Callable[[Mechanism, Any], Mechanism]
    name: str

    def apply(self, state: State) -> State:
        mech = state.mechanism
        added = self.add(mech, self.rule)
        try:
            return replace(state, mechanism=settle(mech, added))
        except DesignError as e:  # the added loop does not close or is singular
            raise DesignError(
                [
                    mech.diagnostic(
                        self.rule.at,
                        f"{d.message} (a loop this {self.name} rule adds: change its lengths, "
                        "its elbow or the motion)",
                    )
                    for d in e.diagnostics
                ]
            ) from None
