"""The mechanism tables of derivation.tex: the balanced design's bodies, joints,
counterweights, Assur groups and inputs (and its prescribed trajectory), as rows the
template prints; what the balancing added or changed is marked."""

from __future__ import annotations

import math

from compiler.emit.report import changes
from compiler.emit.tex import Tex, degrees, metres, number, turn_degrees, vector
from compiler.ir.mechanism import Body, Joint, Mechanism
from compiler.kinematics import drive


def _points(body: Body) -> list[dict[str, object]]:
    return [{"name": n, "at": vector(p)} for n, p in body.points]


def mechanism_tables(original: Mechanism, balanced: Mechanism) -> dict[str, object]:
    """The balanced design's bodies and joints, marking what the balancing added (an Assur
    group) or changed (a body's own data); counterweights are listed apart."""
    ch = changes(original, balanced)

    def mark(name: str) -> str:
        """What the template marks: "changed" (a dagger), "added" (a star) or nothing."""
        if name in ch.modified_bodies:
            return "changed"
        return "added" if name in ch.added_bodies or name in ch.added_joints else ""

    inputs = _input_rows(balanced)
    return {
        "bodies": [_body_row(b, mark(b.name)) for b in balanced.bodies],
        "joints": [
            _joint_row(j, mark(j.name) if j.name in ch.added_joints else "")
            for j in balanced.joints
        ],
        "added": bool(ch.added_bodies or ch.added_joints),
        "modified": bool(ch.modified_bodies),
        "counterweights": _counterweight_rows(balanced),
        "dyads": _dyad_rows(balanced),
        "cut_joints": ", ".join(balanced.cut_joints) or "none",
        "mobility": balanced.mobility,
        "input": inputs[0],
        "inputs": inputs,
        "angles0": Tex(", ".join(str(i["angle0"]) for i in inputs)),
        "drive": _drive(balanced),
        "period": (
            balanced.drive.statement
            if balanced.drive is not None
            else drive.period(balanced).statement
        ),
    }


def _body_row(b: Body, mark: str) -> dict[str, object]:
    return {
        "name": b.name,
        "mark": mark,
        "mass": number(b.mass) if not b.is_ground else Tex("--"),
        "com": vector(b.com) if not b.is_ground else Tex("--"),
        "gyration": number(b.radius_of_gyration) if not b.is_ground else Tex("--"),
        "points": _points(b),
    }


def _joint_row(j: Joint, mark: str) -> dict[str, object]:
    axis = number(turn_degrees(math.degrees(j.axis_angle))) if j.kind == "prismatic" else None
    return {
        "name": j.name,
        "mark": mark,
        "kind": j.kind,
        "a": f"{j.body_a}.{j.point_a}",
        "b": f"{j.body_b}.{j.point_b}",
        "axis": axis,
    }


def _counterweight_rows(balanced: Mechanism) -> list[dict[str, object]]:
    return [
        {
            "name": c.name,
            "body": c.body,
            "position": vector(c.position),
            "mass": number(c.mass),
            "radius": number(c.radius),
            "gyration": number(math.sqrt(c.inertia / c.mass)),
        }
        for c in balanced.counterweights
    ]


def _dyad_rows(balanced: Mechanism) -> list[dict[str, object]]:
    return [
        {
            "kind": d.kind,
            "link": d.link,
            "other": d.other,
            "joints": f"{d.joint_link}, {d.middle}, {d.joint_other}",
            "middle": d.middle,
            "mode": Tex(f"${d.mode:+d}$"),
        }
        for d in balanced.dyads
    ]


def _input_rows(balanced: Mechanism) -> list[dict[str, object]]:
    return [
        {
            "joint": inp.joint,
            "body": inp.body,
            "kind": balanced.joint(inp.joint).kind,
            "start": _coordinate(balanced, inp.joint, inp.angle0),
            "angle0": (
                _coordinate(balanced, inp.joint, inp.angle0)
                if balanced.drive is not None
                else degrees(math.degrees(inp.angle0))
            ),
            "speed": number(inp.speed),
            "rev": number(inp.speed / (2.0 * math.pi)),
        }
        for inp in balanced.inputs
    ]


def _coordinate(mech: Mechanism, joint: str, q: float) -> Tex:
    """A joint coordinate: a length (prismatic) or an angle in degrees (revolute)."""
    if mech.joint(joint).kind == "prismatic":
        return metres(q)
    return degrees(math.degrees(q))


def _drive(mech: Mechanism) -> dict[str, object] | None:
    d = mech.drive
    if d is None:
        return None
    return {
        "body": d.body,
        "point": "its frame origin" if d.point is None else f"point {d.point}",
        "waypoints": len(d.waypoints),
        "start": number(d.start),
        "end": number(d.end),
        "samples": d.samples,
    }
