"""Assembly pass: the linkage assembles at the initial input angle, and (crank input) it
closes over a full input turn without reaching a singular or change-point configuration;
with several inputs, over the period of all inputs (compiler/kinematics/drive.py).

A four-bar whose crank cannot turn fully gets the Grashof statement with the lengths at
fault; other loops get the input-angle range where they fail to close.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from compiler.errors import DesignError, Diagnostic
from compiler.ir.mechanism import GROUND, Dyad, Mechanism
from compiler.kinematics import AssemblyFailure, drive, solve
from compiler.kinematics.groups import GROUPS
from compiler.passes.base import PassOrderError, State
from compiler.passes.pose_assembly import check_driven, check_ranges

TURN_SAMPLES = 3600
SINGULAR = 1e-6  # |sin| of the angle between the two directions of a dyad
GRID_SAMPLES = 200_000  # input-angle combinations when the inputs have no common period
MIN_LINK = 1e-9  # m: joints of a link closer than this coincide (a link of zero length)


def _length(mech: Mechanism, body: str, j1: str, j2: str) -> float:
    b = mech.body(body)
    p = b.point(mech.joint(j1).point_on(body))
    q = b.point(mech.joint(j2).point_on(body))
    return math.hypot(q[0] - p[0], q[1] - p[1])


def _label(role: str, body: str) -> str:
    """The role of a link and its name, once: "crank" for a body named crank, "crank
    link1" otherwise."""
    return role if body == role else f"{role} {body}"


def _angle_ranges(theta: np.ndarray, bad: np.ndarray) -> str:
    deg = np.degrees(theta[bad])
    return f"{deg.min():.1f} deg to {deg.max():.1f} deg"


def _four_bar_message(mech: Mechanism, d: Dyad) -> str | None:
    """Grashof statement if `d` closes a four-bar with the input link and the ground."""
    jl, jo = mech.joint(d.joint_link), mech.joint(d.joint_other)
    if d.kind != "RRR" or jl.other(d.link) != mech.input.body or jo.other(d.other) != GROUND:
        return None
    inp = mech.joint(mech.input.joint)
    crank = _length(mech, mech.input.body, inp.name, jl.name)
    coupler = _length(mech, d.link, jl.name, d.middle)
    rocker = _length(mech, d.other, d.middle, jo.name)
    g = mech.body(GROUND)
    p, q = g.point(inp.point_on(GROUND)), g.point(jo.point_on(GROUND))
    base = math.hypot(q[0] - p[0], q[1] - p[1])
    lengths = {"crank": crank, "coupler": coupler, "rocker": rocker, "base": base}
    label = {
        "crank": _label("crank", mech.input.body),
        "coupler": _label("coupler", d.link),
        "rocker": _label("rocker", d.other),
        "base": "base (ground)",
    }
    # ties: the first role in this order counts as the shortest / the longest
    s_role = min(lengths, key=lambda k: lengths[k])
    l_role = max((k for k in lengths if k != s_role), key=lambda k: lengths[k])
    s, long = lengths[s_role], lengths[l_role]
    pq = sum(lengths.values()) - s - long
    cond = "s + l <= p + q"
    others = [label[k] for k in lengths if k not in (s_role, l_role)]
    if s + long > pq:
        why = f"Grashof condition {cond} fails: s + l = {s:.6g} + {long:.6g} m > p + q = {pq:.6g} m"
        fix = (
            f"shorten the {label[l_role]} (l) or the {label[s_role]} (s), or lengthen the "
            f"{' or the '.join(others)} (p, q)"
        )
    elif lengths[s_role] < min(crank, base):
        why = (
            f"Grashof linkage whose shortest link is the {label[s_role]}, not the crank or the base"
        )
        fix = "make the crank the shortest link"
    else:
        why = "the loop cannot close over a full turn"
        fix = "change the link lengths"
    return (
        f"the crank cannot turn a full revolution: {why} "
        f"(crank {crank:.6g} m, coupler {coupler:.6g} m, rocker {rocker:.6g} m, "
        f"base {base:.6g} m); {fix}"
    )


def _failure(mech: Mechanism, e: AssemblyFailure, initial: bool) -> Diagnostic:
    d = e.dyad
    field = f"mechanism.joints.{d.middle}"
    if initial:
        return mech.diagnostic(
            "mechanism.input.angle",
            f"the linkage cannot assemble at the initial input angle: the loop closed at joint "
            f"{d.middle} does not close (links {d.link} and {d.other} are too short or too "
            "long for the distance between their outer joints)",
        )
    four_bar = _four_bar_message(mech, d)
    if four_bar:
        return mech.diagnostic(field, four_bar)
    where = _angle_ranges(e.theta, e.bad)
    return mech.diagnostic(field, GROUPS[d.kind].cannot_close(mech, d, where))


def _links(mech: Mechanism) -> list[tuple[str, str, str, str]]:
    """(role, body, joint, joint) of every moving link whose two joints must be apart: the
    input links (the input joint to each other joint) and the links of every dyad."""
    out = []
    for im in mech.inputs:
        out += [
            (f"the input link {im.body}", im.body, im.joint, j.name)
            for j in mech.joints
            if j.name != im.joint and im.body in (j.body_a, j.body_b)
        ]
    for d in mech.dyads:
        out.append((f"link {d.link}", d.link, d.joint_link, d.middle))
        if d.kind == "RRR":
            out.append((f"link {d.other}", d.other, d.middle, d.joint_other))
        if d.kind == "RPR":  # the pins are on different bodies: no fixed length
            out.pop()
    return out


def check_link_lengths(mech: Mechanism) -> None:
    """DesignError for every link whose two joints coincide (zero length: the loop is
    degenerate and the link drives nothing), located at the second joint's point."""
    problems = []
    for role, body, j1, j2 in _links(mech):
        length = _length(mech, body, j1, j2)
        if length < MIN_LINK:
            point = mech.joint(j2).point_on(body)
            x, y = mech.body(body).point(point)
            problems.append(
                mech.diagnostic(
                    f"mechanism.bodies.{body}.points.{point}",
                    f"{role} has zero length: joints {j1} and {j2} coincide on {body} "
                    f"(at [{x:.6g}, {y:.6g}] m); move {point} away from "
                    f"{mech.joint(j1).point_on(body)}",
                )
            )
    if problems:
        raise DesignError(problems)


def check_motion(mech: Mechanism, theta: np.ndarray | None = None) -> None:
    """DesignError unless the mechanism closes, away from singularity, along `theta`
    (default: a full turn from the initial angle; several inputs: the period of all inputs,
    compiler/kinematics/drive.py, or every combination of input angles when the speeds
    have no common period)."""
    check_link_lengths(mech)
    if len(mech.inputs) > 1:
        return _check_several(mech, theta)
    try:
        solve(mech, mech.input.angle0)
    except AssemblyFailure as e:
        raise DesignError([_failure(mech, e, initial=True)]) from None
    th = (
        theta
        if theta is not None
        else mech.input.angle0 + np.linspace(0.0, 2 * math.pi, TURN_SAMPLES, endpoint=False)
    )
    try:
        motion = solve(mech, th)
    except AssemblyFailure as e:
        raise DesignError([_failure(mech, e, initial=False)]) from None
    for d in mech.dyads:
        cond = motion.conditioning[d.middle]
        i = int(np.argmin(cond))
        if cond[i] < SINGULAR:
            where = f"{math.degrees(th[i]) % 360:.2f} deg"
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.joints.{d.middle}", GROUPS[d.kind].singular(mech, d, where)
                    )
                ]
            )
    if any(j.range is not None for j in mech.joints):
        check_ranges(mech, motion, lambda i: f"input angle {math.degrees(th[i]) % 360:.2f} deg")


def _check_several(mech: Mechanism, theta: np.ndarray | None) -> None:
    q0 = np.array([[i.angle0 for i in mech.inputs]])
    try:
        solve(mech, q0)
    except AssemblyFailure as e:
        d = e.dyad
        angles = ", ".join(f"{i.joint} {math.degrees(i.angle0):.6g} deg" for i in mech.inputs)
        raise DesignError(
            [
                mech.diagnostic(
                    "mechanism.inputs",
                    f"the linkage cannot assemble at the initial input angles ({angles}): the "
                    f"loop closed at joint {d.middle} does not close (links {d.link} and "
                    f"{d.other} are too short or too long for the distance between their "
                    "outer joints)",
                )
            ]
        ) from None
    p = drive.period(mech)
    t: np.ndarray | None = None
    if theta is not None:
        q = theta
    elif p.periodic:
        t, q = drive.samples(mech, TURN_SAMPLES)
    else:
        q = drive.grid(mech, max(8, int(GRID_SAMPLES ** (1.0 / len(mech.inputs)))))

    def where(i: int, count: int | None = None) -> str:
        angles = ", ".join(
            f"{im.joint} = {math.degrees(q[i, k]) % 360:.2f} deg"
            for k, im in enumerate(mech.inputs)
        )
        at = f" at t = {t[i]:.6g} s" if t is not None else ""
        n = f"; {count} of {q.shape[0]} samples fail" if count is not None else ""
        return f"{angles}{at} (checked over {p.statement}{n})"

    try:
        motion = solve(mech, q)
    except AssemblyFailure as e:
        i = int(np.argmax(e.bad))
        msg = GROUPS[e.dyad.kind].cannot_close(mech, e.dyad, where(i, int(e.bad.sum())))
        raise DesignError([mech.diagnostic(f"mechanism.joints.{e.dyad.middle}", msg)]) from None
    for d in mech.dyads:
        cond = motion.conditioning[d.middle]
        i = int(np.argmin(cond))
        if cond[i] < SINGULAR:
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.joints.{d.middle}", GROUPS[d.kind].singular(mech, d, where(i))
                    )
                ]
            )
    if any(j.range is not None for j in mech.joints):
        check_ranges(mech, motion, where)


@dataclass(frozen=True)
class AssemblyPass:
    name: str = "assembly"

    def apply(self, state: State) -> State:
        if not state.mechanism.dyads:
            raise PassOrderError("assembly needs the topology pass")
        if state.mechanism.drive is not None:
            return replace(state, mechanism=check_driven(state.mechanism), assembled=True)
        check_motion(state.mechanism)
        return replace(state, assembled=True)
