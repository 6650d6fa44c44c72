"""SDFormat emitter: one Drake-loadable model per mechanism (original or balanced).

Drake's MultibodyPlant is a tree, so each loop of the mechanism is closed the way
DRAKE-NOTES describes: the dyads' middle joints (`Mechanism.cut_joints`) are left out of
the tree and become `drake:ball_constraint`s; every other joint is a tree joint, grown
from the `ground` link (welded to the world). Links are posed in the model frame at the
assembled configuration `solve(mech, input.angle0)` (strict parsing rejects
`initial_position`), so all joint positions zero *is* that configuration and every
constraint holds at q = 0.

Link frames are the IR body frames, so points, centres of mass and counterweights keep
their IR coordinates. The joint coordinates this model defines (`joint_states`) are what
the Drake checks set from the kinematics engine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from compiler.emit.templates import render
from compiler.ir import names
from compiler.ir.mechanism import GROUND, IRError, Joint, Mechanism
from compiler.kinematics import Motion, R, input_torque, solve

# Visual dimensions (metres): display only, they carry no mass.
BAR_WIDTH = 0.02
BAR_THICKNESS = 0.01
PIN_RADIUS = 0.012
SLIDER_SIZE = (0.06, 0.04, 0.02)
GUIDE_WIDTH = 0.008
DISC_THICKNESS = 0.02
STEEL_DENSITY = 7850.0  # kg/m^3, sizes the counterweight discs
# The input actuator's effort limit: this multiple of the peak kinematic input torque over
# one turn (SAP enforces effort limits on PD-controlled actuators).
EFFORT_MARGIN = 10.0
EFFORT_SAMPLES = 360
WELD_JOINT = names.WELD_JOINT

_PALETTE = (
    (0.80, 0.33, 0.10),
    (0.12, 0.47, 0.71),
    (0.17, 0.63, 0.17),
    (0.58, 0.40, 0.74),
    (0.55, 0.34, 0.29),
    (0.89, 0.47, 0.76),
    (0.74, 0.74, 0.13),
    (0.09, 0.75, 0.81),
)
_GROUND_COLOUR = (0.45, 0.45, 0.45)
_CW_COLOUR = (0.15, 0.15, 0.15)


@dataclass(frozen=True)
class TreeJoint:
    """A joint of the spanning tree, oriented from ground outwards (parent -> child)."""

    joint: Joint
    parent: str
    child: str

    @property
    def name(self) -> str:
        return self.joint.name

    @property
    def kind(self) -> str:
        return self.joint.kind


def spanning_tree(mech: Mechanism) -> tuple[TreeJoint, ...]:
    """Every joint except the cut ones, breadth first from ground in `mech.joints` order."""
    if not mech.dyads:
        raise IRError("the mechanism must be decomposed (dyads set) before emitting SDFormat")
    cut = set(mech.cut_joints)
    tree_joints = [j for j in mech.joints if j.name not in cut]
    visited = {GROUND}
    order: list[TreeJoint] = []
    frontier = [GROUND]
    while frontier:
        nxt: list[str] = []
        for body in frontier:
            for j in tree_joints:
                if body not in (j.body_a, j.body_b) or any(t.joint is j for t in order):
                    continue
                child = j.other(body)
                if child in visited:
                    raise IRError(f"tree joint {j.name} closes a loop: it should be cut")
                visited.add(child)
                order.append(TreeJoint(j, body, child))
                nxt.append(child)
        frontier = nxt
    if len(order) != len(tree_joints) or visited != {b.name for b in mech.bodies}:
        raise IRError("the tree joints do not connect every body to ground")
    return tuple(order)


def _c(p: tuple[float, float]) -> complex:
    return complex(p[0], p[1])


def prismatic_axis_in_parent(mech: Mechanism, tj: TreeJoint, motion0: Motion) -> complex:
    """Unit guide direction in the parent link's frame (the IR gives it in body_a's)."""
    j = tj.joint
    a0 = float(motion0[j.body_a].angle[0])
    p0 = float(motion0[tj.parent].angle[0])
    return complex(np.exp(1j * (a0 + j.axis_angle - p0)))


@dataclass(frozen=True)
class JointState:
    """Position, velocity and acceleration of one tree joint's coordinate, per sample."""

    q: R
    v: R
    vdot: R


def joint_states(mech: Mechanism, motion: Motion) -> dict[str, JointState]:
    """Tree joint coordinates of the emitted model along `motion` (zero at angle0).

    Revolute: relative angle child - parent minus its initial value, wrapped to (-pi, pi].
    Prismatic: travel of the child's joint point along the guide, measured in the parent's
    frame from where it sits at angle0.
    """
    motion0 = solve(mech, mech.input.angle0)
    out: dict[str, JointState] = {}
    for tj in spanning_tree(mech):
        par, chi = motion[tj.parent], motion[tj.child]
        par0, chi0 = motion0[tj.parent], motion0[tj.child]
        if tj.kind == "revolute":
            rel0 = float(chi0.angle[0] - par0.angle[0])
            q = np.angle(np.exp(1j * (chi.angle - par.angle - rel0)))
            out[tj.name] = JointState(q, chi.omega - par.omega, chi.alpha - par.alpha)
            continue
        p = _c(mech.body(tj.child).point(tj.joint.point_on(tj.child)))
        axis = prismatic_axis_in_parent(mech, tj, motion0)
        r, rd, rdd = chi.point(p)
        e = np.exp(-1j * par.angle)  # world -> parent frame
        d = e * (r - par.origin)
        dd = e * (rd - par.velocity) - 1j * par.omega * d
        ddd = (
            e * (rdd - par.acceleration)
            - 2j * par.omega * e * (rd - par.velocity)
            - (1j * par.alpha + par.omega**2) * d
        )
        d0 = complex(np.exp(-1j * par0.angle[0]) * (chi0.point(p)[0][0] - par0.origin[0]))
        ax = np.conj(axis)
        out[tj.name] = JointState(np.real((d - d0) * ax), np.real(dd * ax), np.real(ddd * ax))
    return out


@dataclass(frozen=True)
class Visual:
    name: str
    shape: str  # "box" or "cylinder"
    x: float
    y: float
    yaw: float
    size: tuple[float, float, float]  # box: x y z; cylinder: radius, length, unused
    colour: tuple[float, float, float]


@dataclass(frozen=True)
class Link:
    name: str
    x: float
    y: float
    yaw: float
    mass: float
    com: tuple[float, float]
    inertia: float
    visuals: tuple[Visual, ...]


@dataclass(frozen=True)
class SdfJoint:
    name: str
    kind: str  # "fixed", "revolute", "prismatic"
    parent: str
    child: str
    x: float  # joint frame origin in the child link's frame
    y: float
    axis: tuple[float, float]  # in the joint frame (child-aligned); z for revolute
    effort: float  # actuator effort limit (0: no actuator)


@dataclass(frozen=True)
class BallConstraint:
    body_a: str
    p_a: tuple[float, float]
    body_b: str
    p_b: tuple[float, float]


def counterweight_link_names(mech: Mechanism) -> dict[str, str]:
    """Counterweight name -> link name: `<body>__cw`, then `<body>__cw2`, ... on one body."""
    link_of: dict[str, str] = {}
    for b in mech.bodies:
        for i, cw in enumerate(b.counterweights):
            link_of[cw.name] = names.counterweight_link(b.name, i)
    return link_of


def input_effort_limit(mech: Mechanism) -> float:
    """EFFORT_MARGIN x the peak kinematic input torque over one turn, rounded up to two
    significant digits (a stable number in the emitted file)."""
    th = mech.input.angle0 + np.linspace(0.0, 2.0 * math.pi, EFFORT_SAMPLES, endpoint=False)
    peak = float(np.max(np.abs(input_torque(mech, solve(mech, th)))))
    limit = EFFORT_MARGIN * peak
    if not (limit > 0 and math.isfinite(limit)):
        return 1.0
    scale = 10.0 ** (math.floor(math.log10(limit)) - 1)
    return math.ceil(limit / scale - 1e-9) * scale


def _bars(name: str, pts: list[complex], colour: tuple[float, float, float]) -> list[Visual]:
    out: list[Visual] = []
    pairs = list(zip(pts, pts[1:], strict=False))
    if len(pts) > 2:
        pairs.append((pts[-1], pts[0]))
    for i, (p, q) in enumerate(pairs):
        d = q - p
        if abs(d) < 1e-12:
            continue
        mid = (p + q) / 2
        out.append(
            Visual(
                names.bar_visual(name, i),
                "box",
                mid.real,
                mid.imag,
                math.atan2(d.imag, d.real),
                (abs(d), BAR_WIDTH, BAR_THICKNESS),
                colour,
            )
        )
    return out


def _pins(
    name: str, pts: list[tuple[str, complex]], colour: tuple[float, float, float]
) -> list[Visual]:
    return [
        Visual(
            names.pin_visual(name, pn),
            "cylinder",
            p.real,
            p.imag,
            0.0,
            (PIN_RADIUS, 0.012, 0.0),
            colour,
        )
        for pn, p in pts
    ]


def _guide_visuals(mech: Mechanism, motion: Motion) -> dict[str, list[Visual]]:
    """A rail on the guide's body for each prismatic joint, spanning the slider's travel."""
    out: dict[str, list[Visual]] = {}
    motion0 = solve(mech, mech.input.angle0)
    states = joint_states(mech, motion)
    for tj in spanning_tree(mech):
        if tj.kind != "prismatic":
            continue
        axis = prismatic_axis_in_parent(mech, tj, motion0)
        par0 = motion0[tj.parent]
        p = _c(mech.body(tj.child).point(tj.joint.point_on(tj.child)))
        start = complex(
            np.exp(-1j * par0.angle[0]) * (motion0[tj.child].point(p)[0][0] - par0.origin[0])
        )
        q = states[tj.name].q
        lo, hi = float(q.min()) - SLIDER_SIZE[0], float(q.max()) + SLIDER_SIZE[0]
        mid = start + axis * (lo + hi) / 2
        out.setdefault(tj.parent, []).append(
            Visual(
                names.rail_visual(tj.name),
                "box",
                mid.real,
                mid.imag,
                math.atan2(axis.imag, axis.real),
                (hi - lo, GUIDE_WIDTH, BAR_THICKNESS / 2),
                _GROUND_COLOUR,
            )
        )
    return out


def model(mech: Mechanism) -> tuple[list[Link], list[SdfJoint], list[BallConstraint]]:
    """The SDFormat model as plain records (what the template prints)."""
    tree = spanning_tree(mech)
    motion0 = solve(mech, mech.input.angle0)
    th = mech.input.angle0 + np.linspace(0.0, 2.0 * math.pi, EFFORT_SAMPLES, endpoint=False)
    rails = _guide_visuals(mech, solve(mech, th))
    pinned: dict[str, list[tuple[str, complex]]] = {}
    for j in mech.joints:
        if j.kind != "revolute":
            continue
        for bn, pn in ((j.body_a, j.point_a), (j.body_b, j.point_b)):
            entry = (pn, _c(mech.body(bn).point(pn)))
            if entry not in pinned.setdefault(bn, []):
                pinned[bn].append(entry)
    cw_names = counterweight_link_names(mech)
    links: list[Link] = []
    joints: list[SdfJoint] = [SdfJoint(WELD_JOINT, "fixed", "world", GROUND, 0.0, 0.0, (0, 0), 0)]
    colour_of: dict[str, tuple[float, float, float]] = {GROUND: _GROUND_COLOUR}
    for i, b in enumerate(mech.moving_bodies):
        colour_of[b.name] = _PALETTE[i % len(_PALETTE)]
    for b in mech.bodies:
        bm = motion0[b.name]
        z0, phi0 = complex(bm.origin[0]), float(bm.angle[0])
        colour = colour_of[b.name]
        pts = [_c(p) for _, p in b.points]
        visuals: list[Visual] = []
        if not b.is_ground:
            if len(pts) >= 2:
                visuals += _bars(b.name, pts, colour)
            else:
                p = pts[0] if pts else _c(b.com)
                visuals.append(
                    Visual(
                        names.block_visual(b.name), "box", p.real, p.imag, 0.0, SLIDER_SIZE, colour
                    )
                )
        visuals += rails.get(b.name, [])
        visuals += _pins(b.name, pinned.get(b.name, []), colour)
        links.append(Link(b.name, z0.real, z0.imag, phi0, b.mass, b.com, b.inertia, tuple(visuals)))
        for cw in b.counterweights:
            ln = cw_names[cw.name]
            zc = z0 + _c(cw.position) * complex(np.exp(1j * phi0))
            radius = math.sqrt(cw.mass / (STEEL_DENSITY * math.pi * DISC_THICKNESS))
            disc = Visual(
                names.counterweight_disc(ln),
                "cylinder",
                0.0,
                0.0,
                0.0,
                (radius, DISC_THICKNESS, 0.0),
                _CW_COLOUR,
            )
            links.append(Link(ln, zc.real, zc.imag, phi0, cw.mass, (0.0, 0.0), cw.inertia, (disc,)))
            joints.append(
                SdfJoint(names.counterweight_weld(ln), "fixed", b.name, ln, 0.0, 0.0, (0, 0), 0)
            )
    effort = input_effort_limit(mech)
    for tj in tree:
        p = _c(mech.body(tj.child).point(tj.joint.point_on(tj.child)))
        if tj.kind == "revolute":
            axis = (0.0, 0.0)
        else:
            a_par = prismatic_axis_in_parent(mech, tj, motion0)
            rel = float(motion0[tj.parent].angle[0] - motion0[tj.child].angle[0])
            a = a_par * complex(np.exp(1j * rel))  # parent frame -> child frame
            axis = (a.real, a.imag)
        joints.append(
            SdfJoint(
                tj.name,
                tj.kind,
                tj.parent,
                tj.child,
                p.real,
                p.imag,
                axis,
                effort if tj.name == mech.input.joint else 0.0,
            )
        )
    constraints = []
    for name in mech.cut_joints:
        j = mech.joint(name)
        if j.kind != "revolute":
            raise IRError(f"cut joint {name} must be revolute (a ball constraint closes it)")
        constraints.append(
            BallConstraint(
                j.body_a,
                mech.body(j.body_a).point(j.point_a),
                j.body_b,
                mech.body(j.body_b).point(j.point_b),
            )
        )
    # links and joints share one namespace, the visuals of each link another; the loader
    # rejects every spec that would break this (compiler.ir.names), so this is a backstop
    _check_names([lk.name for lk in links] + [j.name for j in joints], "link or joint")
    for lk in links:
        _check_names([v.name for v in lk.visuals], f"visual of link {lk.name}")
    return links, joints, constraints


def _check_names(given: list[str], what: str) -> None:
    """SDFormat needs unique names in a scope and reserves some (`names.is_reserved`)."""
    seen: set[str] = set()
    for n in given:
        if names.is_reserved(n):
            raise IRError(f"{what} name {n!r} is reserved in SDFormat")
        if n in seen:
            raise IRError(f"two SDFormat elements ({what}) would be named {n!r}")
        seen.add(n)


def render_sdf(mech: Mechanism, model_name: str) -> str:
    """SDFormat 1.9 text of `mech`, loadable under Drake's strict parsing."""
    links, joints, constraints = model(mech)
    return render(
        "model.sdf.j2",
        model_name=model_name,
        links=links,
        joints=joints,
        constraints=constraints,
    )
