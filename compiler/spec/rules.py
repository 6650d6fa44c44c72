"""`balance.rules`: the references of each structural rule checked against the mechanism
(stage 3 of the loader, located errors) and lowered to the IR's rule configs
(compiler/ir/rules.py). The geometry a rule needs (a leg's guide line through its pivot, a
dyad that closes) is checked by its pass (compiler/passes/rules/)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from compiler.ir.mechanism import GROUND
from compiler.ir.rules import IdlerDyad, Rule, RuleLink, ScottRussellDyad, dyad_names, pick_pivot
from compiler.spec.rules_model import DyadLinkSpec, RuleSpec
from compiler.spec.units import show

Err = Callable[[str, str], None]


def rule_links(balance: Any) -> list[tuple[str, str]]:
    """The bodies the rules add (leg suffixes included), each with the field naming it."""
    out: list[tuple[str, str]] = []
    for k, r in enumerate(getattr(balance, "rules", None) or ()):
        spec = r.idler_dyad if r.idler_dyad is not None else r.scott_russell_dyad
        n = len(spec.legs) if r.idler_dyad is None else 1
        for i, link in enumerate(spec.links):
            fld = f"balance.rules.{k}.{r.key}.links.{i}.name"
            for leg in range(1, n + 1):
                out.append((f"{link.name}{leg}" if n > 1 else link.name, fld))
    return out


def check_rules(
    balance: Any, bodies: dict[str, Any], joints: dict[str, Any], err: Err
) -> dict[str, str]:
    """Located errors for the rules' references; the bodies they add (see rule_links)."""
    rules: list[RuleSpec] = list(getattr(balance, "rules", None) or ())
    taken = {GROUND, *bodies, *joints}
    added: dict[str, str] = {}
    for k, r in enumerate(rules):
        at = f"balance.rules.{k}.{r.key}"
        if r.idler_dyad is not None:
            _check_idler(r.idler_dyad, at, bodies, err)
        else:
            assert r.scott_russell_dyad is not None
            for i, leg in enumerate(r.scott_russell_dyad.legs):
                j = joints.get(leg)
                if j is None:
                    err(
                        f"{at}.legs.{i}", f"unknown joint {show(leg)} (joints: {', '.join(joints)})"
                    )
                elif j.type != "prismatic":
                    err(f"{at}.legs.{i}", f"{leg} is a {j.type} joint: give prismatic legs")
    for name, fld in rule_links(balance):
        if name in taken or name in added:
            err(fld, f"{show(name)} is already a body or joint: the added links need new names")
        added[name] = fld
    return added


def _check_idler(spec: Any, at: str, bodies: dict[str, Any], err: Err) -> None:
    ground = bodies[GROUND].points
    if spec.pivot not in ground:
        err(
            f"{at}.pivot",
            f"unknown ground point {show(spec.pivot)} (ground points: {', '.join(ground)})",
        )
    b, _, p = spec.to.partition(".")
    if b == GROUND or b not in bodies:
        moving = [n for n in bodies if n != GROUND]
        err(f"{at}.to", f"unknown moving body {show(b)} (bodies: {', '.join(moving) or 'none'})")
    elif p not in bodies[b].points:
        err(
            f"{at}.to",
            f"body {show(b)} has no point {show(p)} (its points: {', '.join(bodies[b].points)})",
        )


def _link(x: DyadLinkSpec, length: float) -> RuleLink:
    inertia = x.inertia if x.inertia is not None else x.mass * (x.radius_of_gyration or 0.0) ** 2
    return RuleLink(x.name, length, x.mass, x.com, inertia)


def lower_rules(balance: Any) -> tuple[Rule, ...]:
    out: list[Rule] = []
    for k, r in enumerate(getattr(balance, "rules", None) or ()):
        at = f"balance.rules.{k}.{r.key}"
        if r.idler_dyad is not None:
            s = r.idler_dyad
            a, b = (_link(x, x.length) for x in s.links)
            body, _, point = s.to.partition(".")
            out.append(IdlerDyad(at, s.pivot, body, point, 1 if s.elbow == "left" else -1, (a, b)))
        else:
            t = r.scott_russell_dyad
            assert t is not None
            a, b = (_link(x, t.length) for x in t.links)
            elbow = 1 if t.elbow == "left" else -1
            out.append(ScottRussellDyad(at, tuple(t.legs), elbow, (a, b)))
    return tuple(out)


@dataclass(frozen=True)
class AddedBody:
    """A body a rule adds, as the later checks see it (its point names)."""

    points: dict[str, None]


@dataclass(frozen=True)
class AddedJoint:
    type: str
    connects: list[str]


def with_rules(
    balance: Any, mech: Any, bodies: dict[str, Any], joints: dict[str, Any]
) -> tuple[dict[str, Any], dict[str, Any]]:
    """`bodies` and `joints` with what the rules will add, named as their passes name them
    (compiler/ir/rules.py: dyad_names, pick_pivot), so that discs and counterweights may
    name the added links, their points and joints. A rule whose geometry its pass refuses
    (a guide line through no pivot) adds nothing here."""
    xb, xj = dict(bodies), dict(joints)
    taken = set(xb) | set(xj)
    for r in getattr(balance, "rules", None) or ():
        if r.idler_dyad is not None:
            s = r.idler_dyad
            body = s.to.partition(".")[0]
            ends = [((GROUND, s.pivot), (body, s.to.partition(".")[2]))]
            pairs = [(s.links[0].name, s.links[1].name)]
        else:
            t = r.scott_russell_dyad
            several = len(t.legs) > 1
            pairs, ends = [], []
            for k, leg in enumerate(t.legs, 1):
                j, start = xj.get(leg), None
                if j is not None and getattr(j, "type", None) == "prismatic":
                    start = _spec_pivot(mech, j, xb, xj, t.length)
                if start is None or j is None:
                    continue
                sfx = str(k) if several else ""
                pairs.append((t.links[0].name + sfx, t.links[1].name + sfx))
                ends.append((start, tuple(j.connects[1].split("."))))
        for (a, b), (start, end) in zip(pairs, ends, strict=True):
            taken |= {a, b}
            j1, j2, j3 = dyad_names(taken, a, b, start[1], end[0])
            xb[a], xb[b] = AddedBody({j1: None, j2: None}), AddedBody({j2: None, j3: None})
            xj[j1] = AddedJoint("revolute", [f"{start[0]}.{start[1]}", f"{a}.{j1}"])
            xj[j2] = AddedJoint("revolute", [f"{a}.{j2}", f"{b}.{j2}"])
            xj[j3] = AddedJoint("revolute", [f"{b}.{j3}", ".".join(end)])
    return xb, xj


def _spec_pivot(
    mech: Any, leg: Any, bodies: dict[str, Any], joints: dict[str, Any], length: float
) -> tuple[str, str] | None:
    g, _, p = leg.connects[0].partition(".")
    if g == GROUND:
        return (GROUND, p)
    guide = bodies.get(g)
    if guide is None or not isinstance(guide.points.get(p), list):
        return None
    candidates, other = [], {}
    for name, j in joints.items():
        refs = [r.partition(".") for r in j.connects]
        mine = [q for b, _, q in refs if b == g]
        if (
            j.type != "revolute"
            or len(mine) != 1
            or not isinstance(guide.points.get(mine[0]), list)
        ):
            continue
        far = next((b, q) for b, _, q in refs if b != g)
        other[name] = far
        candidates.append((name, complex(*guide.points[mine[0]]), far[0] == GROUND))
    pivot = pick_pivot(complex(*guide.points[p]), leg.axis, candidates, length)
    return None if pivot is None else other[pivot]
