"""Lowering of a serial arm (`compiler.ir.arm`: bodies posed at the reference configuration,
joints by point and axis) into the multibody IR.

Link i's body frame is posed at its `position`, `rpy`. Joint i sits at its point and moves
link i about or along its axis, so in the child frame its origin is R_i^T (at_i - o_i) and
its axis R_i^T axis_i (for a DH arm: R_i^T (o_{i-1} - o_i) and R_i^T z_{i-1}). A disc is a
body on its carrier with a revolute axle (its own z axis, `names.disc_axle`) and a
coupling: belt, multiplier 1 to joint k; gear, multiplier `ratio` to the other disc's axle.
A counterweight is a welded solid sphere.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from compiler.ir import names
from compiler.ir.arm import ArmLink, SerialArm
from compiler.ir.multibody import (
    Coupling,
    Inertia,
    MbJoint,
    MultibodySystem,
    Pose,
    RigidBody,
    Vec3,
    Visual,
    rotation_rpy,
    rpy_of,
)

R3 = NDArray[np.float64]
_LINK_COLOUR: Vec3 = (0.55, 0.6, 0.7)
_CW_COLOUR: Vec3 = (0.8, 0.35, 0.2)
_DISC_COLOUR: Vec3 = (0.25, 0.6, 0.35)


@dataclass(frozen=True)
class LinkMass:
    """A body's inertial data: mass, centre of mass (body frame), tensor about it."""

    mass: float
    com: Vec3
    inertia: Inertia


@dataclass(frozen=True)
class PlacedCounterweight:
    link: str
    mass: float
    position: Vec3  # its centre, in the link frame
    radius: float

    @property
    def inertia(self) -> Inertia:
        i = 0.4 * self.mass * self.radius**2  # solid sphere
        return Inertia(i, i, i)


def _v(a: R3) -> Vec3:
    return (float(a[0]), float(a[1]), float(a[2]))


def frames(arm: SerialArm) -> list[tuple[R3, R3]]:
    """World (R, o) of the link frames 1..n at the reference configuration."""
    return [(rotation_rpy(lk.rpy), np.array(lk.position, dtype=float)) for lk in arm.links]


def _z_to(axis: R3) -> R3:
    """A rotation taking z onto `axis` (identity for z itself)."""
    z = np.array([0.0, 0.0, 1.0])
    a = axis / np.linalg.norm(axis)
    c = float(z @ a)
    if c > 1 - 1e-15:
        return np.eye(3)
    if c < -1 + 1e-15:
        return np.diag([1.0, -1.0, -1.0])
    v = np.cross(z, a)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1 + c)


def spec_mass(lk: ArmLink) -> LinkMass:
    return LinkMass(lk.mass, lk.com, Inertia(*lk.moments))


def build_system(
    arm: SerialArm,
    name: str,
    masses: Mapping[str, LinkMass] | None = None,
    counterweights: tuple[PlacedCounterweight, ...] = (),
    ratios: Mapping[str, float] | None = None,
    with_discs: bool = True,
) -> MultibodySystem:
    """The arm as a multibody system: links with `masses` (default: the spec's), welded
    counterweights, discs with their couplings (gear multipliers from `ratios`, else the
    spec's, else 1 as a placeholder for a ratio still to be solved)."""
    masses = masses or {}
    ratios = ratios or {}
    fr = frames(arm)
    bodies: list[RigidBody] = []
    joints: list[MbJoint] = []
    couplings: list[Coupling] = []
    for i, lk in enumerate(arm.links, start=1):
        R, o = fr[i - 1]
        at = np.array(lk.joint_at, dtype=float)
        lm = masses.get(lk.name, spec_mass(lk))
        cws = [c for c in counterweights if c.link == lk.name]
        visuals = [_bar(R, at, o, lk.name)]
        bodies.append(
            RigidBody(
                lk.name,
                "link",
                Pose(lk.position, lk.rpy),
                lm.mass,
                lm.com,
                lm.inertia,
                tuple(visuals),
            )
        )
        origin = R.T @ (at - o)
        axis = R.T @ np.array(lk.joint_axis, dtype=float)
        joints.append(
            MbJoint(lk.joint, lk.kind, lk.parent, lk.name, _v(origin), _v(axis), lk.effort_limit)
        )
        for k, c in enumerate(cws):
            cw = names.counterweight_link(lk.name, k)
            pos = o + R @ np.array(c.position)
            bodies.append(
                RigidBody(
                    cw,
                    "counterweight",
                    Pose(_v(pos), lk.rpy),
                    c.mass,
                    (0.0, 0.0, 0.0),
                    c.inertia,
                    (Visual(cw, "cylinder", Pose(), (c.radius, 2 * c.radius, 0.0), _CW_COLOUR),),
                )
            )
            joints.append(MbJoint(names.counterweight_weld(cw), "weld", lk.name, cw))
    if with_discs:
        _add_discs(arm, fr, ratios, bodies, joints, couplings)
    return MultibodySystem(name, tuple(bodies), tuple(joints), tuple(couplings), (), arm.gravity)


def _add_discs(
    arm: SerialArm,
    fr: list[tuple[R3, R3]],
    ratios: Mapping[str, float],
    bodies: list[RigidBody],
    joints: list[MbJoint],
    couplings: list[Coupling],
) -> None:
    """Each disc as a body on a revolute axle to its carrier, with its coupling."""
    link_frame = {lk.name: fr[i] for i, lk in enumerate(arm.links)}
    for d in arm.discs:
        Rc, oc = link_frame[d.carrier]
        Rd = Rc @ _z_to(np.array(d.axis))
        pos = oc + Rc @ np.array(d.position)
        radius = max(math.sqrt(2 * d.moments[2] / d.mass), 1e-3)
        bodies.append(
            RigidBody(
                d.name,
                "disc",
                Pose(_v(pos), rpy_of(Rd)),
                d.mass,
                (0.0, 0.0, 0.0),
                Inertia(*d.moments),
                (Visual(d.name, "cylinder", Pose(), (radius, 0.2 * radius, 0.0), _DISC_COLOUR),),
            )
        )
        axle = names.disc_axle(d.name)
        joints.append(MbJoint(axle, "revolute", d.carrier, d.name))
        if d.belt_from is not None:
            couplings.append(Coupling(axle, d.belt_from, 1.0))
        else:
            assert d.gear_from is not None
            ratio = ratios.get(d.name, d.ratio if d.ratio is not None else 1.0)
            couplings.append(Coupling(axle, names.disc_axle(d.gear_from), ratio))


def _bar(R: R3, at: R3, o: R3, name: str) -> Visual:
    """A box from the joint's point to the link frame's origin (a DH link's segment from
    frame i-1 to frame i), in the link frame; a short stub where it has no length."""
    start = R.T @ (at - o)
    length = float(np.linalg.norm(start))
    if length < 1e-6:
        return Visual(names.bar_visual(name, 0), "box", Pose(), (0.05, 0.05, 0.05), _LINK_COLOUR)
    mid = start / 2
    u = start / length
    Rv = _x_to(u)
    return Visual(
        names.bar_visual(name, 0),
        "box",
        Pose(_v(mid), rpy_of(Rv)),
        (length, 0.04, 0.04),
        _LINK_COLOUR,
    )


def _x_to(u: R3) -> R3:
    """A rotation taking x onto the unit vector u."""
    x = np.array([1.0, 0.0, 0.0])
    c = float(x @ u)
    if c > 1 - 1e-15:
        return np.eye(3)
    if c < -1 + 1e-15:
        return np.diag([-1.0, -1.0, 1.0])
    v = np.cross(x, u)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1 + c)
