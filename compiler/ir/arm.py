"""The serial-arm IR: a chain of links given by standard Denavit-Hartenberg parameters,
their inertial data, counter-rotating discs and the counterweights asked for.

Convention (standard DH, as Coutinho & Hess Coelho use it): frame i is fixed to link i and
T_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i); joint i moves link i about (revolute,
coordinate theta_i - theta_offset_i) or along (prismatic, coordinate d_i - d_offset_i) the
z axis of frame i-1; frame 0 is the base (world) frame. The coordinate q_i is zero at the
reference configuration given by the offsets. A link's centre of mass and principal
inertias J_x, J_y, J_z are in frame i (axes of frame i are principal axes).

A disc rides on its carrier link on an axle through `position` along `axis` (carrier frame,
default: the carrier's z axis through its origin, i.e. coaxial with the next joint). Its
angle relative to the carrier is q_k (belt from joint k) or ratio * the other disc's
relative angle (gear); a ratio of None is solved by the decoupling pass.

The arm is lowered to a `MultibodySystem` by `compiler.passes.arm_structure`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

from compiler.ir.mechanism import IRError
from compiler.ir.multibody import Vec3

ArmJointKind = Literal["revolute", "prismatic"]


@dataclass(frozen=True)
class ArmLink:
    name: str
    joint: str  # the name of joint i (moves this link)
    kind: ArmJointKind
    a: float  # m
    alpha: float  # rad
    d: float  # m (the offset of a prismatic joint)
    theta: float  # rad (the offset of a revolute joint)
    mass: float
    com: Vec3  # frame i
    moments: Vec3  # principal inertias J_x, J_y, J_z about the centre of mass
    effort_limit: float


def link_length(lk: ArmLink) -> float:
    """The length of link i's segment, from joint i to the origin of its frame."""
    return math.hypot(lk.a, lk.d)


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
        for lk in self.links:
            vals = (lk.a, lk.alpha, lk.d, lk.theta, *lk.com, *lk.moments, lk.mass)
            if not all(math.isfinite(v) for v in vals) or lk.mass <= 0:
                raise IRError(f"link {lk.name}: parameters must be finite, mass > 0")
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
