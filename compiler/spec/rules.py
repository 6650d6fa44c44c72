"""`balance.rules`: the references of each structural rule checked against the mechanism
(stage 3 of the loader, located errors) and lowered to the IR's rule configs
(compiler/ir/rules.py). The geometry a rule needs (a leg's guide line through its pivot, a
dyad that closes) is checked by its pass (compiler/passes/rules/)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from compiler.ir.mechanism import GROUND
from compiler.ir.rules import IdlerDyad, Rule, RuleLink, ScottRussellDyad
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
