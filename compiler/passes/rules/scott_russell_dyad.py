"""Structural rule `scott_russell_dyad`: a prismatic leg made a Scott-Russell mechanism
(Briot & Arakelian 2016, section 3.2, Figs. 13-15 and 18).

On a prismatic joint (guide body g, slider s) whose guide line passes through the pivot A
of g (its revolute joint on that line; A is the guide point itself when g is the ground),
the rule adds link 1 from A to B, pinned coaxially with g's pivot to the body g turns on,
and link 2 from B to the slider's point C, with |AB| = |BC| = l. Since C stays on a line
through A, link 1 turns at theta + beta and link 2 at theta - beta, theta the angle of
A -> C (the leg's angle) and |AC| = 2 l cos(beta): the relative rates of the two links are
opposite, which is what lets counterweights and the inertia condition (eq. 79) cancel the
leg's shaking moment with one counter-rotation per leg (eqs. 84-88). The pair is an RRR
group between the pivot's body and the slider (no degree of freedom added); it closes
while 0 < |AC| < 2 l."""

from __future__ import annotations

from dataclasses import replace

from compiler.ir.mechanism import GROUND, Joint, Mechanism
from compiler.ir.rules import RuleLink, ScottRussellDyad, pick_pivot
from compiler.passes.rules.common import add_dyad, check_new, fail, taken


def _pivot(mech: Mechanism, leg: Joint, at: str, length: float) -> tuple[str, str]:
    """(body, point) where link 1 is pinned: the guide point on ground, or the point on the
    body the guide body turns on of the guide body's revolute joint on the guide line."""
    if leg.body_a == GROUND:
        return GROUND, leg.point_a
    g = mech.body(leg.body_a)
    candidates = [
        (j.name, complex(*g.point(j.point_on(g.name))), j.other(g.name) == GROUND)
        for j in mech.joints_of(g.name)
        if j.kind == "revolute"
    ]
    name = pick_pivot(complex(*g.point(leg.point_a)), leg.axis_angle, candidates, length)
    if name is None:
        raise fail(
            mech,
            at,
            f"the guide line of {leg.name} passes through no revolute joint of {g.name}: a "
            "Scott-Russell dyad needs the slider's line through the pivot of its guide "
            "(a = 0), where link 1 is pinned",
        )
    j = mech.joint(name)
    base = j.other(g.name)
    return base, j.point_on(base)


def add_scott_russell_dyads(mech: Mechanism, rule: ScottRussellDyad) -> Mechanism:
    used = taken(mech)
    several = len(rule.legs) > 1
    for k, leg_name in enumerate(rule.legs):
        at = f"{rule.at}.legs.{k}"
        if leg_name not in {j.name for j in mech.joints}:
            raise fail(mech, at, f"unknown joint {leg_name!r}")
        leg = mech.joint(leg_name)
        if leg.kind != "prismatic":
            raise fail(mech, at, f"{leg_name} is a {leg.kind} joint: the rule takes prismatic legs")
        links = tuple(
            replace(link, name=f"{link.name}{k + 1}") if several else link for link in rule.links
        )
        assert len(links) == 2
        check_new(mech, used, links, rule.at)
        start = _pivot(mech, leg, at, links[0].length)
        mech = add_dyad(
            mech, used, (links[0], links[1]), start, (leg.body_b, leg.point_b), rule.elbow
        )
    return mech


__all__ = ["RuleLink", "add_scott_russell_dyads"]
