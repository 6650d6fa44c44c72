"""Display geometry of a lowered planar mechanism (no mass: visuals only).

Bars between a body's points, pins at its revolute joints, a block for a one-point body, a
rail along each prismatic guide spanning the slider's travel over one input turn, steel
discs for counterweights and counter-rotations. All in body frames, in metres.
"""

from __future__ import annotations

import math

import numpy as np

from compiler.ir import names as generated
from compiler.ir.mechanism import GROUND, CounterRotation, Counterweight, Mechanism
from compiler.ir.multibody import Pose, Vec3, Visual
from compiler.kinematics.trajectory import drive_motion
from compiler.passes.structure import (
    joint_states,
    prismatic_axis_in_parent,
    reference_motion,
    spanning_tree,
)

BAR_WIDTH = 0.02
BAR_THICKNESS = 0.01
PIN_RADIUS = 0.012
SLIDER_SIZE = (0.06, 0.04, 0.02)
GUIDE_WIDTH = 0.008
DISC_THICKNESS = 0.02
STEEL_DENSITY = 7850.0  # kg/m^3, sizes the counterweight discs
TURN_SAMPLES = 360  # input positions over which a rail spans the slider's travel

_PALETTE: tuple[Vec3, ...] = (
    (0.80, 0.33, 0.10),
    (0.12, 0.47, 0.71),
    (0.17, 0.63, 0.17),
    (0.58, 0.40, 0.74),
    (0.55, 0.34, 0.29),
    (0.89, 0.47, 0.76),
    (0.74, 0.74, 0.13),
    (0.09, 0.75, 0.81),
)
GROUND_COLOUR: Vec3 = (0.45, 0.45, 0.45)
CW_COLOUR: Vec3 = (0.15, 0.15, 0.15)


def _c(p: tuple[float, float]) -> complex:
    return complex(p[0], p[1])


def _box(name: str, at: complex, yaw: float, size: Vec3, colour: Vec3) -> Visual:
    return Visual(name, "box", Pose.planar(at.real, at.imag, yaw), size, colour)


def _bars(name: str, pts: list[complex], colour: Vec3) -> list[Visual]:
    out: list[Visual] = []
    pairs = list(zip(pts, pts[1:], strict=False))
    if len(pts) > 2:
        pairs.append((pts[-1], pts[0]))
    for i, (p, q) in enumerate(pairs):
        d = q - p
        if abs(d) < 1e-12:
            continue
        size = (abs(d), BAR_WIDTH, BAR_THICKNESS)
        out.append(
            _box(
                generated.bar_visual(name, i), (p + q) / 2, math.atan2(d.imag, d.real), size, colour
            )
        )
    return out


def _pins(name: str, pts: list[tuple[str, complex]], colour: Vec3) -> list[Visual]:
    return [
        Visual(
            generated.pin_visual(name, pn),
            "cylinder",
            Pose.planar(p.real, p.imag, 0.0),
            (PIN_RADIUS, 0.012, 0.0),
            colour,
        )
        for pn, p in pts
    ]


def _guide_visuals(mech: Mechanism) -> dict[str, list[Visual]]:
    """A rail on the guide's body for each prismatic joint, spanning the slider's travel."""
    out: dict[str, list[Visual]] = {}
    motion0 = reference_motion(mech)
    states = joint_states(mech, drive_motion(mech, TURN_SAMPLES))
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
        size = (hi - lo, GUIDE_WIDTH, BAR_THICKNESS / 2)
        yaw = math.atan2(axis.imag, axis.real)
        out.setdefault(tj.parent, []).append(
            _box(generated.rail_visual(tj.name), mid, yaw, size, GROUND_COLOUR)
        )
    return out


def body_visuals(mech: Mechanism) -> dict[str, tuple[Visual, ...]]:
    """Visuals of every body of the planar mechanism, in its own frame."""
    rails = _guide_visuals(mech)
    pinned: dict[str, list[tuple[str, complex]]] = {}
    for j in mech.joints:
        if j.kind != "revolute":
            continue
        for bn, pn in ((j.body_a, j.point_a), (j.body_b, j.point_b)):
            entry = (pn, _c(mech.body(bn).point(pn)))
            if entry not in pinned.setdefault(bn, []):
                pinned[bn].append(entry)
    colour_of: dict[str, Vec3] = {GROUND: GROUND_COLOUR}
    for i, b in enumerate(mech.moving_bodies):
        colour_of[b.name] = _PALETTE[i % len(_PALETTE)]
    out: dict[str, tuple[Visual, ...]] = {}
    for b in mech.bodies:
        colour = colour_of[b.name]
        pts = [_c(p) for _, p in b.points]
        visuals: list[Visual] = []
        if not b.is_ground:
            if len(pts) >= 2:
                visuals += _bars(b.name, pts, colour)
            else:
                p = pts[0] if pts else _c(b.com)
                visuals.append(_box(generated.block_visual(b.name), p, 0.0, SLIDER_SIZE, colour))
        visuals += rails.get(b.name, [])
        visuals += _pins(b.name, pinned.get(b.name, []), colour)
        out[b.name] = tuple(visuals)
    return out


def _disc(name: str, radius: float) -> Visual:
    return Visual(
        generated.counterweight_disc(name),
        "cylinder",
        Pose(),
        (radius, DISC_THICKNESS, 0.0),
        CW_COLOUR,
    )


def counterweight_visual(link_name: str, cw: Counterweight) -> Visual:
    """A steel disc of the counterweight's mass, DISC_THICKNESS thick."""
    return _disc(link_name, math.sqrt(cw.mass / (STEEL_DENSITY * math.pi * DISC_THICKNESS)))


def counter_rotation_visual(disc: CounterRotation) -> Visual:
    """A uniform disc of the counter-rotation's mass and axial inertia (I = m r^2 / 2)."""
    return _disc(disc.name, math.sqrt(2.0 * disc.inertia / disc.mass) if disc.mass > 0 else 0.0)
