"""Typed, immutable topology IR of a planar mechanism.

Conventions (used by every pass and emitter):
- Plane x-y, angles counter-clockwise about +z, SI units throughout (m, kg, kg m^2, rad, s).
- Every body has its own frame; its points, centre of mass and counterweights are given in
  that frame. A body's pose in the world is (origin, angle) with world = origin + R(angle) p.
- The body named `ground` is fixed: its frame is the world frame.
- A revolute joint pins point `point_a` of `body_a` to point `point_b` of `body_b`.
- A prismatic joint lets `point_b` of `body_b` slide along the line through `point_a` of
  `body_a` with direction `axis_angle` (in body_a's frame); body_b keeps its orientation
  relative to body_a (body_b is the slider; its angle is body_a's plus `axis_angle`).
- The mechanism is solved as an input link followed by class-two Assur groups (dyads),
  in `dyads` order; one joint of each dyad is cut to close its loop in the tree models
  (`Mechanism.cut_joints`: the middle joint unless a gear is driven by it), every other
  joint is a tree joint.

`Mechanism.verify()` checks the invariants; the pipeline runs it after every pass.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Literal

from compiler.errors import Diagnostic, SourceMap, locate
from compiler.ir.drive_law import CONSTANT, DriveLaw
from compiler.ir.pose_drive import PoseDrive

Vec2 = tuple[float, float]
GROUND = "ground"


class IRError(Exception):
    """An IR invariant is broken: a bug in a pass, not a user error."""


@dataclass(frozen=True)
class Counterweight:
    """A point-like (or disc-like) mass welded to a body; added by a balancing pass."""

    name: str
    body: str
    position: Vec2  # in the body's frame
    mass: float
    inertia: float = 0.0  # about its own centre of mass, kg m^2
    radius: float = 0.0  # distance from the body frame origin (design value)


@dataclass(frozen=True)
class CounterRotation:
    """A counter-rotating disc: a real body on a revolute axis of its `carrier` at
    `position` (carrier frame), geared so that its angle relative to the carrier is
    `ratio` times the drive coordinate: the relative angle of joint `drive_joint`
    (child minus parent: body_b minus body_a), or, when `drive_disc` is set, the relative
    angle of that disc to its own carrier (a gear train). Absolute angle of the disc:
    carrier angle + ratio * drive. In the models it is a link with a revolute joint to the
    carrier whose coordinate follows the drive through `drake:mimic` (so the drive must be
    a tree coordinate: the structure pass chooses the spanning tree accordingly)."""

    name: str
    carrier: str
    position: Vec2  # on the carrier, carrier frame
    ratio: float
    inertia: float  # axial, about its own centre (on the axis), kg m^2
    mass: float = 0.0  # kg; its mass moment is part of the force balance when > 0
    drive_joint: str | None = None
    drive_disc: str | None = None


@dataclass(frozen=True)
class Body:
    name: str
    mass: float
    com: Vec2
    inertia: float  # about the centre of mass, kg m^2
    points: tuple[tuple[str, Vec2], ...]
    counterweights: tuple[Counterweight, ...] = ()

    @property
    def is_ground(self) -> bool:
        return self.name == GROUND

    def point(self, name: str) -> Vec2:
        for n, p in self.points:
            if n == name:
                return p
        raise IRError(f"body {self.name!r} has no point {name!r}")

    @property
    def radius_of_gyration(self) -> float:
        return math.sqrt(self.inertia / self.mass) if self.mass > 0 else 0.0

    @property
    def total_mass(self) -> float:
        return self.mass + sum(c.mass for c in self.counterweights)


JointKind = Literal["revolute", "prismatic"]


@dataclass(frozen=True)
class Joint:
    name: str
    kind: JointKind
    body_a: str
    point_a: str
    body_b: str
    point_b: str
    axis_angle: float = 0.0  # prismatic only: guide direction in body_a's frame
    # the joint's admissible travel (lo, hi), checked along the motion: a prismatic joint's
    # coordinate (m, body_b's point along the guide from body_a's point), a revolute
    # joint's relative angle (rad, body_b's frame angle minus body_a's); None: unlimited
    range: tuple[float, float] | None = None

    def other(self, body: str) -> str:
        if body == self.body_a:
            return self.body_b
        if body == self.body_b:
            return self.body_a
        raise IRError(f"joint {self.name!r} does not touch body {body!r}")

    def point_on(self, body: str) -> str:
        if body == self.body_a:
            return self.point_a
        if body == self.body_b:
            return self.point_b
        raise IRError(f"joint {self.name!r} does not touch body {body!r}")


@dataclass(frozen=True)
class InputMotion:
    """A driven joint: a revolute joint to ground turning at constant speed. A mechanism
    has one per degree of freedom (`Mechanism.inputs`).

    A prismatic joint may be an input too (the actuated leg of a parallel robot): then
    `body` is its slider (body_b), `angle0` its coordinate at t = 0 (m) and `speed` in m/s.
    `law` is the motion the design's users run (constant speed, a servo law, start-up or
    braking); the constant-speed checks use `speed`, the law's checks the law.
    Such inputs are solved from a prescribed output-body pose (kinematics/inverse.py).

    With a pose drive (`Mechanism.drive`) the inputs are its actuated joints, of either
    kind, anywhere in the mechanism: `body` is the joint's body_b, `angle0` the joint's
    coordinate at the trajectory's start (0 until the assembly pass has solved it) and
    `speed` its rate there (0: the trajectory starts at rest); `law` is constant."""

    joint: str
    body: str  # the input link (the joint's non-ground body; the slider if prismatic)
    angle0: float  # input link angle at t = 0 (rad, relative to ground), or m if prismatic
    speed: float  # rad/s, constant (m/s if prismatic); the reference speed of `law`
    law: DriveLaw = CONSTANT  # the spec's motion law (compiler/ir/drive_law.py)


DyadKind = Literal["RRR", "RRP", "RPR"]


@dataclass(frozen=True)
class Dyad:
    """A class-two Assur group solved from already-known bodies.

    RRR: `link` (outer joint `joint_link`) and `other` (outer joint `joint_other`) are pinned
    together at `middle`; `mode` = +1 puts the middle joint on the left of the directed line
    from the link's outer joint to the other's outer joint, -1 on the right.
    RRP: `link` is pinned at `joint_link` to a known body and at `middle` to the slider
    `other`, whose prismatic joint `joint_other` guides it along a line of a known body;
    `mode` = +1 puts the middle joint ahead (along the guide direction) of the foot of the
    perpendicular from the link's outer joint, -1 behind.
    RPR: `link` and `other` are each pinned to a known body and joined by the prismatic
    joint `middle` (the leg of a parallel robot); `mode` = +1 puts the slider's pin ahead,
    along the guide, of the foot of the perpendicular from the guide body's pin, -1 behind.
    """

    kind: DyadKind
    link: str
    other: str
    joint_link: str
    middle: str
    joint_other: str
    mode: int


@dataclass(frozen=True)
class AssemblyHint:
    """The spec's choice of closure for the loop whose middle joint is `joint`:
    RRR: `joint` lies left (`side` = +1) or right (-1) of the directed line from joint
    `left_of[0]` to joint `left_of[1]` (the dyad's outer joints, in either order);
    RRP: `joint` lies ahead (+1) or behind (-1) along the guide direction."""

    joint: str
    side: int
    line: tuple[str, str] | None = None  # RRR only


@dataclass(frozen=True)
class Mechanism:
    """`dyads` is empty until the topology pass has decomposed the mechanism."""

    name: str
    bodies: tuple[Body, ...]
    joints: tuple[Joint, ...]
    inputs: tuple[InputMotion, ...]
    dyads: tuple[Dyad, ...] = ()
    assembly: tuple[AssemblyHint, ...] = ()
    counter_rotations: tuple[CounterRotation, ...] = ()
    # a prescribed trajectory of an output body; the inputs then are its actuated joints
    # and the dyads are solved from the ground and that body (None: crank inputs)
    drive: PoseDrive | None = None
    source_file: str = "<spec>"
    source_map: Mapping[str, tuple[int, int]] = field(default_factory=dict, compare=False)

    @property
    def input(self) -> InputMotion:
        """The input of a single-input mechanism (code written for one crank)."""
        if len(self.inputs) != 1:
            raise IRError(f"{self.name}: {len(self.inputs)} inputs, not one")
        return self.inputs[0]

    def counter_rotation(self, name: str) -> CounterRotation:
        for d in self.counter_rotations:
            if d.name == name:
                return d
        raise IRError(f"no counter-rotation {name!r}")

    # ---- lookup -------------------------------------------------------------------------
    def body(self, name: str) -> Body:
        for b in self.bodies:
            if b.name == name:
                return b
        raise IRError(f"no body {name!r}")

    def joint(self, name: str) -> Joint:
        for j in self.joints:
            if j.name == name:
                return j
        raise IRError(f"no joint {name!r}")

    def joints_of(self, body: str) -> tuple[Joint, ...]:
        return tuple(j for j in self.joints if body in (j.body_a, j.body_b))

    @property
    def moving_bodies(self) -> tuple[Body, ...]:
        return tuple(b for b in self.bodies if not b.is_ground)

    @property
    def counterweights(self) -> tuple[Counterweight, ...]:
        return tuple(c for b in self.bodies for c in b.counterweights)

    @property
    def cut_joints(self) -> tuple[str, ...]:
        """The joint cut to close each loop in the tree models (ball constraints), in
        `dyads` order (with a pose drive, of every group but the one that carries the
        driven body on the tree, see below): the middle joint,
        unless a counter-rotation is geared to it (a geared angle must be a tree
        coordinate); then the first of the dyad's outer joints
        that is revolute and drives no gear. Any one of a dyad's three joints opens its
        loop and leaves the bodies solved before it a tree."""
        geared = {d.drive_joint for d in self.counter_rotations}
        cuts: list[str] = []
        dyads = self.dyads
        if self.drive is not None:
            # solved from the ground and the driven body: the first group carries that
            # body on the tree (no loop); each further one closes a loop, cut at a joint
            # that is not actuated (an actuated joint has its actuator in the tree),
            # preferably the one at the driven body. The group left uncut is the first
            # whose joints all drive gears or are actuated (an idler chain geared at every
            # joint), else the first.
            geared = geared | set(self.input_joints)

            def cuttable(d: Dyad) -> bool:
                return any(
                    jn not in geared and self.joint(jn).kind == "revolute"
                    for jn in (d.middle, d.joint_link, d.joint_other)
                )

            keep = next((d for d in dyads if not cuttable(d)), dyads[0] if dyads else None)
            dyads = tuple(d for d in dyads if d is not keep)
        for d in dyads:
            order = (d.middle, d.joint_link, d.joint_other)
            if self.drive is not None:
                order = (d.middle, d.joint_other, d.joint_link)
            for jn in order:
                if jn not in geared and self.joint(jn).kind == "revolute":
                    cuts.append(jn)
                    break
            else:
                raise IRError(
                    f"the loop of the group at {d.middle} has no revolute joint left to cut: "
                    "every one drives a counter-rotation or is actuated"
                )
        return tuple(cuts)

    @property
    def input_joints(self) -> tuple[str, ...]:
        return tuple(i.joint for i in self.inputs)

    @property
    def mobility(self) -> int:
        """Grubler-Kutzbach for planar lower pairs: M = 3 (n - 1) - 2 j."""
        return 3 * (len(self.bodies) - 1) - 2 * len(self.joints)

    def with_counterweights(self, cws: tuple[Counterweight, ...], name: str) -> Mechanism:
        bodies = tuple(
            replace(b, counterweights=b.counterweights + tuple(c for c in cws if c.body == b.name))
            for b in self.bodies
        )
        return replace(self, bodies=bodies, name=name)

    def diagnostic(self, fld: str, message: str) -> Diagnostic:
        line, col = locate(self.source_map, fld)
        return Diagnostic(self.source_file, line, col, fld, message)

    # ---- invariants ---------------------------------------------------------------------
    def verify(self) -> None:
        names = [b.name for b in self.bodies]
        if len(set(names)) != len(names):
            raise IRError("duplicate body names")
        if GROUND not in names:
            raise IRError("no ground body")
        jnames = [j.name for j in self.joints]
        if len(set(jnames)) != len(jnames):
            raise IRError("duplicate joint names")
        for b in self.bodies:
            if not b.is_ground and not (b.mass > 0 and math.isfinite(b.mass)):
                raise IRError(f"body {b.name}: mass must be positive and finite")
            if b.inertia < 0 or not math.isfinite(b.inertia):
                raise IRError(f"body {b.name}: inertia must be >= 0")
            for c in b.counterweights:
                if c.body != b.name or not (c.mass > 0 and math.isfinite(c.mass)):
                    raise IRError(f"counterweight {c.name}: bad body or mass")
        for j in self.joints:
            for bn, pn in ((j.body_a, j.point_a), (j.body_b, j.point_b)):
                self.body(bn).point(pn)
            if j.body_a == j.body_b:
                raise IRError(f"joint {j.name} connects a body to itself")
        if not self.inputs or len(set(self.input_joints)) != len(self.inputs):
            raise IRError("inputs must be distinct joints, at least one")
        for j in self.joints:
            if j.range is not None and not (
                math.isfinite(j.range[0]) and math.isfinite(j.range[1]) and j.range[0] < j.range[1]
            ):
                raise IRError(f"joint {j.name}: range must be finite, lo < hi")
        self._verify_inputs()
        self._verify_counter_rotations(names, jnames)
        if self.dyads:
            self._verify_dyads(names, jnames)

    def _verify_inputs(self) -> None:
        if self.drive is not None:
            d = self.drive
            out = self.body(d.body)
            if out.is_ground:
                raise IRError("the driven body of a pose drive must move")
            if d.point is not None:
                out.point(d.point)
            problems = d.problems()
            if problems:
                raise IRError(f"pose drive: {problems[0]}")
            if len(self.inputs) != 3:
                raise IRError("a pose drive (x, y, phi) has three actuated joints")
        for im in self.inputs:
            inp = self.joint(im.joint)
            if self.drive is not None:
                if im.body != inp.body_b or not im.law.constant:
                    raise IRError(f"actuated joint {im.joint}: body_b, constant law")
                continue
            if inp.kind == "prismatic":
                if inp.body_b != im.body:
                    raise IRError(f"input {im.joint}: a prismatic input drives its body_b")
                continue
            if GROUND not in (inp.body_a, inp.body_b):
                raise IRError(f"input {im.joint} must be a revolute joint to ground or prismatic")
            if inp.other(GROUND) != im.body:
                raise IRError(f"input {im.joint}: input body mismatch")

    def _verify_dyads(self, names: list[str], jnames: list[str]) -> None:
        """Each dyad solved from known bodies, together covering every moving body once:
        from the ground and the input links, or (pose drive) the ground and the driven
        body, whose groups then hold every joint, the actuated ones too."""
        if self.drive is not None:
            known, used = {GROUND, self.drive.body}, set()
        else:
            if any(self.joint(i.joint).kind != "revolute" for i in self.inputs):
                raise IRError("dyads are solved from revolute inputs to ground only")
            known = {GROUND, *(i.body for i in self.inputs)}
            used = set(self.input_joints)
        for d in self.dyads:
            for jn in (d.joint_link, d.middle, d.joint_other):
                if jn in used:
                    raise IRError(f"dyad reuses joint {jn}")
                used.add(jn)
            jl, jm, jo = self.joint(d.joint_link), self.joint(d.middle), self.joint(d.joint_other)
            if jl.other(d.link) not in known or jo.other(d.other) not in known:
                raise IRError(f"dyad {d.middle}: outer joints must attach to known bodies")
            if {jm.body_a, jm.body_b} != {d.link, d.other}:
                raise IRError(f"dyad {d.middle}: middle joint must join its two links")
            want = {
                "RRR": ("revolute", "revolute", "revolute"),
                "RRP": ("revolute", "revolute", "prismatic"),
                "RPR": ("revolute", "prismatic", "revolute"),
            }[d.kind]
            if (jl.kind, jm.kind, jo.kind) != want:
                raise IRError(f"dyad {d.middle}: joint kinds do not match {d.kind}")
            if d.kind == "RRP" and jo.body_b != d.other:
                raise IRError(f"dyad {d.middle}: the slider must be body_b of its prismatic joint")
            if d.mode not in (-1, 1):
                raise IRError(f"dyad {d.middle}: mode must be +1 or -1")
            known |= {d.link, d.other}
        if known != set(names) or used != set(jnames):
            raise IRError("dyads do not cover the mechanism")

    def _verify_counter_rotations(self, names: list[str], jnames: list[str]) -> None:
        dnames = [d.name for d in self.counter_rotations]
        if len(set(dnames)) != len(dnames) or set(dnames) & (set(names) | set(jnames)):
            raise IRError("counter-rotation names must be unique among bodies and joints")
        for d in self.counter_rotations:
            if d.carrier not in names:
                raise IRError(f"counter-rotation {d.name}: no carrier {d.carrier!r}")
            if (d.drive_joint is None) == (d.drive_disc is None):
                raise IRError(f"counter-rotation {d.name}: give a drive joint or a drive disc")
            if d.drive_joint is not None and d.drive_joint not in jnames:
                raise IRError(f"counter-rotation {d.name}: no drive joint {d.drive_joint!r}")
            if d.drive_disc is not None and d.drive_disc not in dnames:
                raise IRError(f"counter-rotation {d.name}: no drive disc {d.drive_disc!r}")
            if not (math.isfinite(d.ratio) and d.ratio != 0):
                raise IRError(f"counter-rotation {d.name}: ratio must be finite, nonzero")
            if not (d.inertia >= 0 and d.mass >= 0 and math.isfinite(d.inertia + d.mass)):
                raise IRError(f"counter-rotation {d.name}: inertia and mass must be >= 0")
        _no_cycle(self.counter_rotations)


def _no_cycle(discs: tuple[CounterRotation, ...]) -> None:
    by = {d.name: d for d in discs}
    for d in discs:
        seen = {d.name}
        cur = d
        while cur.drive_disc is not None:
            if cur.drive_disc in seen:
                raise IRError(f"counter-rotation {d.name}: gear train drives itself")
            seen.add(cur.drive_disc)
            cur = by[cur.drive_disc]


def source_of(m: Mechanism) -> SourceMap:
    return m.source_map
