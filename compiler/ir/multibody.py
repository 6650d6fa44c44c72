"""The multibody IR: rigid bodies in 3D, joints with axes, gears, loop closures.

This is the one model that the SDFormat emitter formats, Drake verifies and the spatial
symbolic back end (`compiler.model.spatial`) derives from. Planar linkages reach it
through the lowering pass (`compiler.passes.lowering`); spatial serial arms are built in it
directly. Conventions:

- SI units; right-handed frames. The `world` frame is implicit (SDFormat's own name).
- Every body has a frame. `pose` is that frame in the world at the *reference
  configuration* (the assembled mechanism), where every joint coordinate is zero. A pose is
  a position and SDFormat's roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
- `com` is the centre of mass in the body frame; `inertia` is the full tensor about the
  centre of mass, in body-frame axes.
- A joint connects `parent` (a body or `world`) to `child`. Its frame sits at `origin` in the
  child's frame, with the child frame's orientation (SDFormat: the joint pose is relative to
  the child). `axis` is a unit vector in that frame. Coordinate: revolute, the rotation of
  the child relative to the parent about `axis` (right hand); prismatic, the travel of the
  child along `axis`; weld, none. Zero at the reference configuration.
- The joints form a spanning tree rooted at the world: each body is the child of exactly
  one joint. Loops are closed by `LoopClosure`s (ball constraints at cut revolute joints).
- A `Coupling` (gear or belt) makes a follower joint's coordinate `multiplier * leader +
  offset`; in SDFormat it is a `drake:mimic` element of the follower joint.
- An actuated joint has `effort_limit > 0` (Drake reads effort 0 as "no actuator").

`MultibodySystem.verify()` checks every invariant; the lowering pass runs it on its result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from compiler.ir import names as generated
from compiler.ir.mechanism import IRError

Vec3 = tuple[float, float, float]
WORLD = "world"
Role = Literal["ground", "link", "counterweight", "disc"]
ROLES = ("ground", "link", "counterweight", "disc")
MbJointKind = Literal["revolute", "prismatic", "weld"]
_TOL = 1e-9  # relative tolerance of the tensor and axis checks


def rpy_of(R: NDArray[np.float64]) -> Vec3:
    """SDFormat roll-pitch-yaw of R = Rz(y) Ry(p) Rx(r) (the inverse of `rotation_rpy`);
    angles below 1e-15 are 0."""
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
    return 0.0 if abs(x) < 1e-15 else float(x)


def rotation_rpy(rpy: Vec3) -> NDArray[np.float64]:
    """SDFormat's rotation: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


@dataclass(frozen=True)
class Pose:
    position: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)

    @staticmethod
    def planar(x: float, y: float, yaw: float) -> Pose:
        return Pose((x, y, 0.0), (0.0, 0.0, yaw))

    def rotation(self) -> NDArray[np.float64]:
        return rotation_rpy(self.rpy)


@dataclass(frozen=True)
class Inertia:
    """Inertia tensor about the centre of mass, body-frame axes (kg m^2)."""

    ixx: float
    iyy: float
    izz: float
    ixy: float = 0.0
    ixz: float = 0.0
    iyz: float = 0.0

    @staticmethod
    def planar(izz: float) -> Inertia:
        """A planar body's scalar inertia about z, emitted as the isotropic tensor (a
        physically valid tensor whose x and y moments a planar motion never excites)."""
        return Inertia(izz, izz, izz)

    @staticmethod
    def disc(axial: float) -> Inertia:
        """A thin disc about its axis z: transverse moments half the axial one."""
        return Inertia(axial / 2.0, axial / 2.0, axial)

    def matrix(self) -> NDArray[np.float64]:
        return np.array(
            [
                [self.ixx, self.ixy, self.ixz],
                [self.ixy, self.iyy, self.iyz],
                [self.ixz, self.iyz, self.izz],
            ]
        )

    def problem(self) -> str | None:
        """Why the tensor is not physically valid, or None: finite, positive semi-definite,
        and its principal moments satisfy the triangle inequality."""
        values = (self.ixx, self.iyy, self.izz, self.ixy, self.ixz, self.iyz)
        if not all(math.isfinite(v) for v in values):
            return "inertia tensor has a non-finite entry"
        moments = np.linalg.eigvalsh(self.matrix())
        scale = max(float(np.max(np.abs(moments))), 1e-300)
        if moments[0] < -_TOL * scale:
            return (
                f"inertia tensor is not positive semi-definite (principal moment {moments[0]:.6g})"
            )
        a, b, c = moments
        if c > a + b + _TOL * scale:
            return (
                f"principal moments {a:.6g}, {b:.6g}, {c:.6g} violate the triangle "
                "inequality (no mass distribution has them)"
            )
        return None


@dataclass(frozen=True)
class Visual:
    """Display geometry of a body (no mass): a box (size x y z) or a cylinder (size:
    radius, length, unused) along its frame's z axis."""

    name: str
    shape: Literal["box", "cylinder"]
    pose: Pose  # in the body frame
    size: Vec3
    colour: Vec3


@dataclass(frozen=True)
class RigidBody:
    name: str
    role: Role
    pose: Pose  # body frame in the world at the reference configuration
    mass: float
    com: Vec3  # body frame
    inertia: Inertia  # about the centre of mass
    visuals: tuple[Visual, ...] = ()


@dataclass(frozen=True)
class MbJoint:
    name: str
    kind: MbJointKind
    parent: str  # a body name or WORLD
    child: str
    origin: Vec3 = (0.0, 0.0, 0.0)  # joint frame origin in the child frame
    axis: Vec3 = (0.0, 0.0, 1.0)  # unit, in the joint (= child-aligned) frame
    effort_limit: float = 0.0  # > 0: an actuator with this effort limit (N m or N)

    @property
    def actuated(self) -> bool:
        return self.effort_limit > 0

    @property
    def dof(self) -> int:
        return 0 if self.kind == "weld" else 1


@dataclass(frozen=True)
class Coupling:
    """q_follower = multiplier * q_leader + offset (a gear or belt; `drake:mimic`)."""

    follower: str
    leader: str
    multiplier: float
    offset: float = 0.0


@dataclass(frozen=True)
class LoopClosure:
    """A cut joint: point `point_a` of `body_a` and `point_b` of `body_b` (body frames)
    coincide (a ball constraint; exact for a cut revolute of a planar loop)."""

    name: str  # the cut joint
    body_a: str
    point_a: Vec3
    body_b: str
    point_b: Vec3


@dataclass(frozen=True)
class MultibodySystem:
    name: str
    bodies: tuple[RigidBody, ...]
    joints: tuple[MbJoint, ...]  # tree joints (welds included), in emission order
    couplings: tuple[Coupling, ...] = ()
    loop_closures: tuple[LoopClosure, ...] = ()
    gravity: Vec3 = (0.0, 0.0, -9.81)  # m/s^2, world frame

    # ---- lookup -------------------------------------------------------------------------
    def body(self, name: str) -> RigidBody:
        for b in self.bodies:
            if b.name == name:
                return b
        raise IRError(f"{self.name}: no body {name!r}")

    def joint(self, name: str) -> MbJoint:
        for j in self.joints:
            if j.name == name:
                return j
        raise IRError(f"{self.name}: no joint {name!r}")

    def parent_joint(self, body: str) -> MbJoint:
        for j in self.joints:
            if j.child == body:
                return j
        raise IRError(f"{self.name}: body {body!r} has no parent joint")

    @property
    def moving_joints(self) -> tuple[MbJoint, ...]:
        """The single-dof joints: one coordinate each, in `joints` order."""
        return tuple(j for j in self.joints if j.dof == 1)

    @property
    def actuated_joints(self) -> tuple[MbJoint, ...]:
        return tuple(j for j in self.joints if j.actuated)

    def coupling_of(self, joint: str) -> Coupling | None:
        for c in self.couplings:
            if c.follower == joint:
                return c
        return None

    @property
    def independent_joints(self) -> tuple[MbJoint, ...]:
        """The moving joints that follow no other (the coordinates of C q_independent)."""
        return tuple(j for j in self.moving_joints if self.coupling_of(j.name) is None)

    def ancestors(self, body: str) -> tuple[MbJoint, ...]:
        """The tree joints from the world out to `body` (root first)."""
        chain: list[MbJoint] = []
        cur = body
        while cur != WORLD:
            j = self.parent_joint(cur)
            chain.append(j)
            cur = j.parent
            if len(chain) > len(self.joints):
                raise IRError(f"{self.name}: the joints form a cycle through {body!r}")
        return tuple(reversed(chain))

    def coupling_matrix(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(C, c0) with q_moving = C q_independent + c0 (rows: `moving_joints`, columns:
        `independent_joints`), followers resolved through chains of couplings."""
        moving = [j.name for j in self.moving_joints]
        indep = [j.name for j in self.independent_joints]
        C = np.zeros((len(moving), len(indep)))
        c0 = np.zeros(len(moving))
        for r, name in enumerate(moving):
            k, off, cur = 1.0, 0.0, name
            while (cp := self.coupling_of(cur)) is not None:
                off += k * cp.offset
                k *= cp.multiplier
                cur = cp.leader
            C[r, indep.index(cur)] = k
            c0[r] = off
        return C, c0

    # ---- invariants ---------------------------------------------------------------------
    def verify(self) -> None:
        self._verify_names()
        for b in self.bodies:
            self._verify_body(b)
        self._verify_tree()
        moving = {j.name for j in self.moving_joints}
        followers: set[str] = set()
        for c in self.couplings:
            if c.follower not in moving or c.leader not in moving:
                raise IRError(f"coupling {c.follower} <- {c.leader}: both must be 1-dof joints")
            if c.follower == c.leader or c.follower in followers:
                raise IRError(f"coupling of {c.follower}: a joint follows one other joint")
            if not (math.isfinite(c.multiplier) and math.isfinite(c.offset)):
                raise IRError(f"coupling of {c.follower}: multiplier and offset must be finite")
            followers.add(c.follower)
        for c in self.couplings:  # no cycle: every chain of leaders ends
            seen, cur = {c.follower}, c.leader
            while (nxt := self.coupling_of(cur)) is not None:
                if cur in seen:
                    raise IRError(f"couplings form a cycle through {cur}")
                seen.add(cur)
                cur = nxt.leader
        for lc in self.loop_closures:
            for bn in (lc.body_a, lc.body_b):
                if bn != WORLD:
                    self.body(bn)
            if not all(math.isfinite(v) for v in (*lc.point_a, *lc.point_b)):
                raise IRError(f"loop closure {lc.name}: points must be finite")
        if not all(math.isfinite(g) for g in self.gravity):
            raise IRError("gravity must be finite")

    def _verify_names(self) -> None:
        names = [b.name for b in self.bodies] + [j.name for j in self.joints]
        seen: set[str] = set()
        for n in names:
            if not n or generated.is_reserved(n):
                raise IRError(f"name {n!r} is reserved in SDFormat")
            if n in seen:  # SDFormat: links, joints and frames of a model share names
                raise IRError(f"two links or joints would be named {n!r}")
            seen.add(n)
        closures = [lc.name for lc in self.loop_closures]
        if len(set(closures)) != len(closures):
            raise IRError("duplicate loop closures")

    def _verify_body(self, b: RigidBody) -> None:
        if b.role not in ROLES:
            raise IRError(f"body {b.name}: unknown role {b.role!r}")
        if b.role == "ground":
            if not (b.mass >= 0 and math.isfinite(b.mass)):
                raise IRError(f"body {b.name}: mass must be finite and >= 0")
        elif not (b.mass > 0 and math.isfinite(b.mass)):
            raise IRError(f"body {b.name}: mass must be positive and finite, not {b.mass!r}")
        if not all(math.isfinite(v) for v in (*b.com, *b.pose.position, *b.pose.rpy)):
            raise IRError(f"body {b.name}: pose and centre of mass must be finite")
        problem = b.inertia.problem()
        if problem is not None:
            raise IRError(f"body {b.name}: {problem}")

    def _verify_tree(self) -> None:
        bodies = {b.name for b in self.bodies}
        children: set[str] = set()
        for j in self.joints:
            if j.kind not in ("revolute", "prismatic", "weld"):
                raise IRError(f"joint {j.name}: unknown kind {j.kind!r}")
            if j.child not in bodies or (j.parent not in bodies and j.parent != WORLD):
                raise IRError(f"joint {j.name}: parent and child must be bodies (or world)")
            if j.child == j.parent:
                raise IRError(f"joint {j.name} connects a body to itself")
            if j.child in children:
                raise IRError(f"body {j.child} has two parent joints: loops must be cut")
            children.add(j.child)
            if not all(math.isfinite(v) for v in (*j.origin, *j.axis)):
                raise IRError(f"joint {j.name}: origin and axis must be finite")
            if j.dof and abs(math.sqrt(sum(a * a for a in j.axis)) - 1.0) > _TOL:
                raise IRError(f"joint {j.name}: axis must be a unit vector")
            if not (j.effort_limit >= 0 and math.isfinite(j.effort_limit)):
                raise IRError(f"joint {j.name}: effort limit must be finite and >= 0")
            if j.actuated and not j.dof:
                raise IRError(f"joint {j.name}: a weld cannot be actuated")
        if children != bodies:
            missing = ", ".join(sorted(bodies - children))
            raise IRError(f"bodies without a parent joint: {missing}")
        for b in self.bodies:
            self.ancestors(b.name)  # raises on a cycle: every body hangs from the world
