"""Structure pass: the spanning tree of a planar mechanism and its tree coordinates.

Drake's MultibodyPlant (and every tree model) needs a spanning tree: the joints of
`Mechanism.cut_joints` (one per loop; never a joint a gear is driven by) are left out and
become loop closures; every other joint is a tree joint, oriented from `ground` outwards
(breadth first, in `mech.joints` order). Counter-rotation discs hang from their carriers
on joints of their own whose coordinate follows the drive (a coupling).

The tree coordinates (`joint_states`) are zero at the reference configuration (the input at
`angle0`), so they are what the Drake checks and the plant script set from the kinematics
engine. The lowering pass (`compiler.passes.lowering`) builds the multibody model on this.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from compiler.ir import names as generated
from compiler.ir.mechanism import GROUND, CounterRotation, IRError, Joint, Mechanism
from compiler.kinematics import Motion, R
from compiler.kinematics.trajectory import initial_motion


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

    @property
    def sign(self) -> float:
        """+1 if the tree coordinate (child minus parent) is the planar joint's relative
        angle (body_b minus body_a), -1 if the tree runs the other way through it."""
        return 1.0 if self.child == self.joint.body_b else -1.0


def reference_motion(mech: Mechanism) -> Motion:
    """The reference (assembled) configuration: every tree coordinate is zero here (with a
    pose drive: the trajectory's start)."""
    return initial_motion(mech)


def spanning_tree(mech: Mechanism) -> tuple[TreeJoint, ...]:
    """Every joint except the cut ones, breadth first from ground in `mech.joints` order."""
    if not mech.dyads:
        raise IRError("the mechanism must be decomposed (dyads set) before building a tree")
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


def tree_joint(mech: Mechanism, name: str) -> TreeJoint:
    for tj in spanning_tree(mech):
        if tj.name == name:
            return tj
    raise IRError(f"joint {name!r} is not a tree joint (it is cut)")


def counterweight_link_names(mech: Mechanism) -> dict[str, str]:
    """Counterweight name -> link name: `<body>__cw`, then `<body>__cw2`, ... on one body."""
    names: dict[str, str] = {}
    for b in mech.bodies:
        for i, cw in enumerate(b.counterweights):
            names[cw.name] = generated.counterweight_link(b.name, i)
    return names


def disc_joint_name(disc: CounterRotation) -> str:
    """The revolute joint between a counter-rotation disc (a link named as the disc) and
    its carrier."""
    return generated.disc_axle(disc.name)


def disc_order(mech: Mechanism) -> tuple[CounterRotation, ...]:
    """The discs with every driving disc before the discs it drives (else spec order)."""
    done: list[CounterRotation] = []
    pending = list(mech.counter_rotations)
    while pending:
        known = {e.name for e in done}
        ready = [d for d in pending if d.drive_disc is None or d.drive_disc in known]
        if not ready:
            raise IRError("counter-rotation gear trains form a cycle")
        done += ready
        pending = [d for d in pending if d not in ready]
    return tuple(done)


def disc_leader(mech: Mechanism, disc: CounterRotation) -> tuple[str, float]:
    """(leader joint, multiplier) of the disc's coupling in the tree model: its joint
    coordinate is multiplier * the leader's coordinate."""
    if disc.drive_disc is not None:
        return disc_joint_name(mech.counter_rotation(disc.drive_disc)), disc.ratio
    assert disc.drive_joint is not None
    j = mech.joint(disc.drive_joint)
    if j.kind != "revolute":
        raise IRError(f"counter-rotation {disc.name}: its drive joint {j.name} must be revolute")
    return j.name, disc.ratio * tree_joint(mech, j.name).sign


def disc_angles(mech: Mechanism, motion: Motion) -> dict[str, R]:
    """Angle of every disc relative to its carrier: ratio * its drive (the drive joint's
    relative angle body_b - body_a, or the driving disc's angle to its own carrier)."""
    out: dict[str, R] = {}
    for d in disc_order(mech):
        if d.drive_disc is not None:
            out[d.name] = d.ratio * out[d.drive_disc]
        else:
            assert d.drive_joint is not None
            j = mech.joint(d.drive_joint)
            out[d.name] = d.ratio * (motion[j.body_b].angle - motion[j.body_a].angle)
    return out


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
    """Coordinates of every moving joint of the tree model along `motion` (zero at angle0).

    Revolute: relative angle child - parent minus its initial value, wrapped to (-pi, pi].
    Prismatic: travel of the child's joint point along the guide, measured in the parent's
    frame from where it sits at angle0. Disc joints: multiplier * their leader's
    coordinate (what the model's coupling imposes).
    """
    motion0 = reference_motion(mech)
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
    for disc in disc_order(mech):
        leader, k = disc_leader(mech, disc)
        s = out[leader]
        out[disc_joint_name(disc)] = JointState(k * s.q, k * s.v, k * s.vdot)
    return out
