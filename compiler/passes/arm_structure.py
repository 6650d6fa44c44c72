"""Lowering of a serial arm (standard DH, `compiler.ir.arm`) into the multibody IR.

Frame i of the DH chain is the body frame of link i; at the reference configuration (every
q zero, the offsets theta_i, d_i as given) it is posed at T_{0,i} = prod_k Rz(theta_k)
Tz(d_k) Tx(a_k) Rx(alpha_k). Joint i sits on the z axis of frame i-1 (at its origin) and
moves link i about or along that axis, so in the child frame its origin is R_i^T (o_{i-1} -
o_i) and its axis R_i^T z_{i-1}. A disc is a body on its carrier with a revolute axle (its
own z axis, `names.disc_axle`) and a coupling: belt, multiplier 1 to joint k; gear,
multiplier `ratio` to the other disc's axle. A counterweight is a welded solid sphere.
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
    WORLD,
    Coupling,
    Inertia,
    MbJoint,
    MultibodySystem,
    Pose,
    RigidBody,
    Vec3,
    Visual,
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


def dh_transform(lk: ArmLink) -> tuple[R3, R3]:
    """(R, p) of T_{i-1,i} at the reference configuration."""
    ct, st = math.cos(lk.theta), math.sin(lk.theta)
    ca, sa = math.cos(lk.alpha), math.sin(lk.alpha)
    R = np.array([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]])
    p = np.array([lk.a * ct, lk.a * st, lk.d])
    return R, p


def frames(arm: SerialArm) -> list[tuple[R3, R3]]:
    """World (R, o) of frames 0..n at the reference configuration."""
    out = [(np.eye(3), np.zeros(3))]
    for lk in arm.links:
        R0, p0 = out[-1]
        R, p = dh_transform(lk)
        out.append((R0 @ R, p0 + R0 @ p))
    return out


def rpy_of(R: R3) -> Vec3:
    """SDFormat roll-pitch-yaw of R = Rz(y) Ry(p) Rx(r)."""
    sp_ = -R[2, 0]
    if abs(sp_) < 1.0 - 1e-12:
        p = math.asin(sp_)
        r = math.atan2(R[2, 1], R[2, 2])
        y = math.atan2(R[1, 0], R[0, 0])
    else:  # gimbal lock: yaw 0, roll carries the rest
        p = math.copysign(math.pi / 2, sp_)
        y = 0.0
        r = math.atan2(-R[1, 2], R[1, 1])
    return (_clean(r), _clean(p), _clean(y))


def _clean(x: float) -> float:
    return 0.0 if abs(x) < 1e-15 else x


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
        R, o = fr[i]
        Rp, op = fr[i - 1]
        lm = masses.get(lk.name, spec_mass(lk))
        parent = WORLD if i == 1 else arm.links[i - 2].name
        cws = [c for c in counterweights if c.link == lk.name]
        visuals = [_bar(lk, R, Rp, op, o, lk.name)]
        bodies.append(
            RigidBody(
                lk.name, "link", Pose(_v(o), rpy_of(R)), lm.mass, lm.com, lm.inertia, tuple(visuals)
            )
        )
        origin = R.T @ (op - o)
        axis = R.T @ Rp[:, 2]
        joints.append(
            MbJoint(lk.joint, lk.kind, parent, lk.name, _v(origin), _v(axis), lk.effort_limit)
        )
        for k, c in enumerate(cws):
            cw = names.counterweight_link(lk.name, k)
            pos = o + R @ np.array(c.position)
            bodies.append(
                RigidBody(
                    cw,
                    "counterweight",
                    Pose(_v(pos), rpy_of(R)),
                    c.mass,
                    (0.0, 0.0, 0.0),
                    c.inertia,
                    (Visual(cw, "cylinder", Pose(), (c.radius, 2 * c.radius, 0.0), _CW_COLOUR),),
                )
            )
            joints.append(MbJoint(names.counterweight_weld(cw), "weld", lk.name, cw))
    if with_discs:
        link_frame = {lk.name: fr[i] for i, lk in enumerate(arm.links, start=1)}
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
                    (
                        Visual(
                            d.name, "cylinder", Pose(), (radius, 0.2 * radius, 0.0), _DISC_COLOUR
                        ),
                    ),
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
    return MultibodySystem(name, tuple(bodies), tuple(joints), tuple(couplings), (), arm.gravity)


def _bar(lk: ArmLink, R: R3, Rp: R3, op: R3, o: R3, name: str) -> Visual:
    """A box from the previous frame's origin to this one's (the link's DH segment), in
    the link frame; a short stub where the segment has no length."""
    start = R.T @ (op - o)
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
