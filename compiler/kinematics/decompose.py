"""Assur decomposition: the class-two groups (RRR, RRP, RPR dyads), in solving order, of
the bodies not yet known, with each loop's assembly mode from the mechanism's assembly
hints. Used by the topology pass (known: ground and the input links) and by the inverse
kinematics (known: ground and an output body whose pose is prescribed)."""

from __future__ import annotations

from dataclasses import replace

from compiler.errors import Diagnostic
from compiler.ir.mechanism import GROUND, AssemblyHint, Dyad, DyadKind, Joint, Mechanism


def _outer(mech: Mechanism, body: str, known: set[str], used: set[str]) -> list[Joint]:
    return [j for j in mech.joints_of(body) if j.name not in used and j.other(body) in known]


def _mode(mech: Mechanism, dyad: Dyad, hints: dict[str, AssemblyHint]) -> Diagnostic | int:
    hint = hints.get(dyad.middle)
    fld = f"mechanism.assembly.{dyad.middle}"
    if hint is None:
        if dyad.kind == "RRR":
            want = f"{{left_of: [{dyad.joint_link}, {dyad.joint_other}]}}"
        else:
            want = "{along_guide: ahead}"
        return mech.diagnostic(
            "mechanism.assembly",
            f"no closure chosen for the loop closed at joint {dyad.middle}: add "
            f"`{dyad.middle}: {want}` (or the opposite side)",
        )
    if dyad.kind in ("RRP", "RPR"):
        if hint.line is not None:
            return mech.diagnostic(
                f"{fld}.left_of",
                f"joint {dyad.middle} closes an {dyad.kind} group (a slider): "
                "expected `along_guide: ahead|behind`",
            )
        return hint.side
    if hint.line is None:
        return mech.diagnostic(
            fld,
            f"joint {dyad.middle} closes an RRR group: expected "
            f"`left_of: [{dyad.joint_link}, {dyad.joint_other}]`",
        )
    if hint.line == (dyad.joint_link, dyad.joint_other):
        return hint.side
    if hint.line == (dyad.joint_other, dyad.joint_link):
        return -hint.side
    return mech.diagnostic(
        f"{fld}.left_of",
        f"must name the outer joints of the group closed at {dyad.middle}: "
        f"[{dyad.joint_link}, {dyad.joint_other}], got [{hint.line[0]}, {hint.line[1]}]",
    )


def find_groups(
    mech: Mechanism, known: set[str], used: set[str], what: str = "its input links"
) -> tuple[list[Dyad], list[Diagnostic]]:
    """Class-two Assur groups (RRR, RRP, RPR) in solving order, from the bodies `known`
    and with the joints `used` already accounted for; the located problems otherwise."""
    n = len(mech.bodies)
    hints = {h.joint: h for h in mech.assembly}
    known, used = set(known), set(used)
    dyads: list[Dyad] = []
    problems: list[Diagnostic] = []
    progress = True
    while progress and len(known) < n:
        progress = False
        for jm in mech.joints:
            if jm.name in used:
                continue
            a, b = jm.body_a, jm.body_b
            if a in known or b in known:
                continue
            oa, ob = _outer(mech, a, known, used), _outer(mech, b, known, used)
            if len(oa) != 1 or len(ob) != 1:
                continue
            ja, jb = oa[0], ob[0]
            kind: DyadKind
            if jm.kind == "prismatic":
                if ja.kind != "revolute" or jb.kind != "revolute":
                    continue
                kind = "RPR"
            else:
                if ja.kind == "prismatic" and jb.kind == "prismatic":
                    continue
                if ja.kind == "prismatic":
                    (a, ja), (b, jb) = (b, jb), (a, ja)
                kind = "RRP" if jb.kind == "prismatic" else "RRR"
            if kind == "RRP" and (jb.body_b != b or jb.body_a != GROUND):
                problems.append(
                    mech.diagnostic(
                        f"mechanism.joints.{jb.name}.connects",
                        "a prismatic joint connects [ground.<guide point>, <slider>.<point>]: "
                        "guides on moving links are not supported in spec v1",
                    )
                )
                return dyads, problems
            dyad = Dyad(
                kind,
                link=a,
                other=b,
                joint_link=ja.name,
                middle=jm.name,
                joint_other=jb.name,
                mode=1,
            )
            mode = _mode(mech, dyad, hints)
            if isinstance(mode, Diagnostic):
                problems.append(mode)
                mode = 1
            dyads.append(replace(dyad, mode=mode))
            known |= {a, b}
            used |= {ja.name, jm.name, jb.name}
            progress = True
            break
    if len(known) < n:
        rest = ", ".join(b.name for b in mech.bodies if b.name not in known)
        problems.append(
            mech.diagnostic(
                "mechanism.joints",
                f"cannot decompose the linkage into {what} and class-two Assur groups "
                f"(RRR, RRP, RPR dyads); bodies left unsolved: {rest}",
            )
        )
    unused = [h.joint for h in mech.assembly if h.joint not in {d.middle for d in dyads}]
    for name in unused:
        problems.append(
            mech.diagnostic(
                f"mechanism.assembly.{name}",
                f"joint {name} does not close a loop; the loops close at: "
                + ", ".join(d.middle for d in dyads),
            )
        )
    return dyads, problems
