"""Structural rule `idler_dyad`: an idler loop between the base and a moving body (Briot &
Arakelian 2016, section 3.1: an RRR chain between the base and the platform of a parallel
robot with prismatic legs). Two links and three revolute joints: the first link pivoted at a ground
point, the second pinned to a point of the moving body, the elbow on the side the spec
names. The chain adds no degree of freedom (3 x 2 - 2 x 3 = 0): for every pose of the body
it closes as an RRR group between ground and the body, so the balancing passes can give
its links counterweights and discs that cancel the robot's momentum."""

from __future__ import annotations

import math

from compiler.ir.mechanism import GROUND, Mechanism
from compiler.ir.rules import IdlerDyad
from compiler.passes.rules.common import add_dyad, check_new, fail, taken


def add_idler_dyad(mech: Mechanism, rule: IdlerDyad) -> Mechanism:
    ground = mech.body(GROUND)
    if rule.pivot not in dict(ground.points):
        raise fail(mech, f"{rule.at}.pivot", f"ground has no point {rule.pivot!r}")
    names = [b.name for b in mech.moving_bodies]
    if rule.body not in names:
        raise fail(mech, f"{rule.at}.to", f"unknown moving body {rule.body!r}")
    if rule.point not in dict(mech.body(rule.body).points):
        raise fail(mech, f"{rule.at}.to", f"body {rule.body!r} has no point {rule.point!r}")
    for k, link in enumerate(rule.links):
        if not (link.length > 0 and math.isfinite(link.length)):
            raise fail(mech, f"{rule.at}.links.{k}.length", "must be > 0")
    used = taken(mech)
    check_new(mech, used, rule.links, rule.at)
    return add_dyad(
        mech, used, rule.links, (GROUND, rule.pivot), (rule.body, rule.point), rule.elbow
    )
