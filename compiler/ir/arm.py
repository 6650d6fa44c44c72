"""The serial-arm IR: a chain of links, each a body and the joint that moves it, their
inertial data, counter-rotating discs and the counterweights asked for.

Link i is a body whose frame is posed at `position`, `rpy` (SDFormat roll-pitch-yaw) in the
base (world) frame at the reference configuration, where every joint coordinate q is zero.
Joint i connects `parent` (link i-1, `world` for the first) to link i and moves it about
(revolute) or along (prismatic) `joint_axis` (a unit vector) through `joint_at`, both in the
base frame at the reference configuration. A link's centre of mass and principal inertias
J_x, J_y, J_z are in its own frame (the axes of the frame are principal axes). A spec's DH
table is sugar for exactly these (compiler/spec/sugar/dh.py); its row is kept beside the
link (`dh`, not compared) for the derivation's DH table.

A disc rides on its carrier link on an axle through `position` along `axis` (carrier frame,
default: the carrier's z axis through its origin, i.e. coaxial with the next joint of a DH
arm). Its angle relative to the carrier is q_k (belt from joint k) or ratio * the other
disc's relative angle (gear); a ratio of None is solved by the decoupling pass.

The arm is lowered to a `MultibodySystem` by `compiler.passes.arm_structure`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

from compiler.ir.mechanism import IRError
from compiler.ir.multibody import WORLD, Vec3

ArmJointKind = Literal["revolute", "prismatic"]


@dataclass(frozen=True)
class DHRow:
    """A link's standard DH parameters as the spec gave them (for the DH table)."""

    a: float  # m
    alpha: float  # rad
    d: float  # m
    theta: float  # rad


@dataclass(frozen=True)
class ArmLink:
    name: str
    joint: str  # the name of joint i (moves this link)
    kind: ArmJointKind
    parent: str  # link i-1, or `world`
    position: Vec3  # the link frame's origin, base frame, reference configuration
    rpy: Vec3  # its orientation (SDFormat roll-pitch-yaw)
    joint_at: Vec3  # a point of joint i's axis, base frame, reference configuration
    joint_axis: Vec3  # unit, base frame, reference configuration
    mass: float
    com: Vec3  # link frame
    moments: Vec3  # principal inertias J_x, J_y, J_z about the centre of mass
    effort_limit: float
    dh: DHRow | None = field(default=None, compare=False)  # the spec's DH row, if any


def link_length(lk: ArmLink) -> float:
    """The length of link i's segment, from joint i's point to the origin of its frame
    (sqrt(a^2 + d^2) of a DH row)."""
    if lk.dh is not None:
        return math.hypot(lk.dh.a, lk.dh.d)
    return math.dist(lk.position, lk.joint_at)


@dataclass(frozen=True)
class Disc:
    name: str
    carrier: str  # a link
    position: Vec3  # axle point, carrier frame
    axis: Vec3  # unit, carrier frame
    mass: float
    moments: Vec3  # J_x, J_y (transverse), J_z (axial)
    belt_from: str | None  # joint name: relative angle = its coordinate
    gear_from: str | None  # disc name: relative angle = ratio * that disc's
    ratio: float | None  # given gear ratio; None: solved


@dataclass(frozen=True)
class CounterweightSpec:
    link: str
    mass: float
    radius: float  # of the counterweight itself (a solid sphere, for its inertia)


@dataclass(frozen=True)
class SerialArm:
    name: str
    links: tuple[ArmLink, ...]
    discs: tuple[Disc, ...]
    counterweights: tuple[CounterweightSpec, ...]
    gravity: Vec3
    source_file: str = ""
    source_map: Mapping[str, tuple[int, int]] = field(default_factory=dict, compare=False)

    def link(self, name: str) -> ArmLink:
        for lk in self.links:
            if lk.name == name:
                return lk
        raise IRError(f"{self.name}: no link {name!r}")

    def disc(self, name: str) -> Disc:
        for d in self.discs:
            if d.name == name:
                return d
        raise IRError(f"{self.name}: no disc {name!r}")

    def counterweight(self, link: str) -> CounterweightSpec | None:
        for c in self.counterweights:
            if c.link == link:
                return c
        return None

    @property
    def joints(self) -> tuple[str, ...]:
        return tuple(lk.joint for lk in self.links)

    def verify(self) -> None:
        if not self.links:
            raise IRError(f"{self.name}: an arm needs at least one link")
        names = [lk.name for lk in self.links] + [d.name for d in self.discs]
        names += [lk.joint for lk in self.links]
        if len(set(names)) != len(names):
            raise IRError(f"{self.name}: links, joints and discs need distinct names")
        for i, lk in enumerate(self.links):
            vals = (*lk.position, *lk.rpy, *lk.joint_at, *lk.joint_axis, *lk.com, *lk.moments)
            if not all(math.isfinite(v) for v in (*vals, lk.mass)) or lk.mass <= 0:
                raise IRError(f"link {lk.name}: parameters must be finite, mass > 0")
            if abs(math.sqrt(sum(a * a for a in lk.joint_axis)) - 1.0) > 1e-9:
                raise IRError(f"joint {lk.joint}: axis must be a unit vector")
            if lk.parent != (WORLD if i == 0 else self.links[i - 1].name):
                raise IRError(f"joint {lk.joint}: the parent of a link is the previous link")
        links = {lk.name for lk in self.links}
        discs = {d.name for d in self.discs}
        for d in self.discs:
            if d.carrier not in links:
                raise IRError(f"disc {d.name}: carrier {d.carrier!r} is not a link")
            if (d.belt_from is None) == (d.gear_from is None):
                raise IRError(f"disc {d.name}: driven by a belt or a gear, exactly one")
            if d.belt_from is not None and d.belt_from not in self.joints:
                raise IRError(f"disc {d.name}: belt from unknown joint {d.belt_from!r}")
            if d.gear_from is not None and d.gear_from not in discs - {d.name}:
                raise IRError(f"disc {d.name}: gear from unknown disc {d.gear_from!r}")
            if abs(math.sqrt(sum(a * a for a in d.axis)) - 1.0) > 1e-9:
                raise IRError(f"disc {d.name}: axis must be a unit vector")
        for d in self.discs:  # every gear chain ends at a belt
            seen, cur = {d.name}, d
            while cur.gear_from is not None:
                cur = self.disc(cur.gear_from)
                if cur.name in seen:
                    raise IRError(f"disc {d.name}: gears form a cycle")
                seen.add(cur.name)
        for c in self.counterweights:
            if c.link not in links:
                raise IRError(f"counterweight on unknown link {c.link!r}")
        if not all(math.isfinite(g) for g in self.gravity):
            raise IRError("gravity must be finite")
