"""Lowering pass: planar design IR (`Mechanism`) -> multibody IR (`MultibodySystem`).

Every body becomes a rigid body posed at the reference configuration (the input at
`angle0`, so all joint coordinates zero is the assembled mechanism; SDFormat's strict
parsing rejects initial positions), in the plane z = 0, with the planar scalar inertia as
its z moment. The world holds `ground` through the weld `ground_weld` (its reaction is the
shaking wrench). Counterweights are bodies welded to their body. The spanning tree and
cut joints come from the structure pass: tree joints keep their IR name and points (the
joint frame at the child's joint point, axis z for a revolute, the guide direction for a
prismatic), cut joints become ball-constraint loop closures.

A counter-rotation disc is a body (role `disc`) on a revolute joint `<disc>__axle` to its
carrier at its position, posed at carrier angle + ratio * drive at the reference, and a
coupling makes the axle's coordinate `multiplier * leader`: the leader is the drive
joint's tree coordinate, with multiplier = ratio when the tree runs through the joint from
body_a to body_b and -ratio when it runs from body_b to body_a (the planar drive is
body_b minus body_a, the tree coordinate child minus parent); a disc driven by a disc
follows that disc's axle with multiplier = ratio. Every input joint is actuated, with the
effort limit the simulation pass chose (`compiler.passes.simulation`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from compiler.ir import names as generated
from compiler.ir.mechanism import IRError, Mechanism
from compiler.ir.multibody import MbJoint, MultibodySystem, Role
from compiler.ir.multibody_builder import SystemBuilder
from compiler.passes.structure import (
    counterweight_link_names,
    disc_angles,
    disc_joint_name,
    disc_leader,
    prismatic_axis_in_parent,
    reference_motion,
    spanning_tree,
)
from compiler.passes.visuals import body_visuals, counter_rotation_visual, counterweight_visual

WELD_JOINT = generated.WELD_JOINT


def _c(p: tuple[float, float]) -> complex:
    return complex(p[0], p[1])


def lower(mech: Mechanism, efforts: Mapping[str, float] | None = None) -> MultibodySystem:
    """The multibody model of `mech` (verified); `efforts`: the input actuators' effort
    limits chosen by the simulation pass (default: its rule applied to `mech`)."""
    tree = spanning_tree(mech)
    motion0 = reference_motion(mech)
    visuals = body_visuals(mech)
    cw_names = counterweight_link_names(mech)
    model = SystemBuilder(mech.name, ground=False)
    pose_of: dict[str, tuple[complex, float]] = {}
    for b in mech.bodies:
        bm = motion0[b.name]
        z0, phi0 = complex(bm.origin[0]), float(bm.angle[0])
        pose_of[b.name] = (z0, phi0)
        role: Role = "ground" if b.is_ground else "link"
        model.link(b.name, z0, phi0, b.mass, b.com, b.inertia, visuals[b.name], role)
        for cw in b.counterweights:
            ln = cw_names[cw.name]
            zc = z0 + _c(cw.position) * complex(np.exp(1j * phi0))
            model.counterweight(
                ln, b.name, zc, phi0, cw.mass, cw.inertia, (counterweight_visual(ln, cw),)
            )
    if efforts is None:
        from compiler.passes.actuators import effort_limits

        efforts = effort_limits(mech)
    for tj in tree:
        p = _c(mech.body(tj.child).point(tj.joint.point_on(tj.child)))
        if tj.kind == "revolute":
            axis = (0.0, 0.0, 1.0)
        else:
            a_par = prismatic_axis_in_parent(mech, tj, motion0)
            rel = float(motion0[tj.parent].angle[0] - motion0[tj.child].angle[0])
            a = a_par * complex(np.exp(1j * rel))  # parent frame -> child frame
            axis = (a.real, a.imag, 0.0)
        model.joint(
            MbJoint(
                tj.name,
                "revolute" if tj.kind == "revolute" else "prismatic",
                tj.parent,
                tj.child,
                (p.real, p.imag, 0.0),
                axis,
                efforts.get(tj.name, 0.0),
            )
        )
    angles0 = disc_angles(mech, motion0)
    for disc in mech.counter_rotations:
        if not disc.mass > 0:
            raise IRError(
                f"counter-rotation {disc.name}: a disc body needs a positive mass "
                "(Drake rejects a massless body with an inertia)"
            )
        zc, phic = pose_of[disc.carrier]
        zd = zc + _c(disc.position) * complex(np.exp(1j * phic))
        yaw = phic + float(angles0[disc.name][0])
        leader, multiplier = disc_leader(mech, disc)
        model.disc(
            disc.name,
            disc.carrier,
            zd,
            yaw,
            disc.mass,
            disc.inertia,
            leader,
            multiplier,
            (counter_rotation_visual(disc),),
            disc_joint_name(disc),
        )
    for name in mech.cut_joints:
        j = mech.joint(name)
        if j.kind != "revolute":
            raise IRError(f"cut joint {name} must be revolute (a ball constraint closes it)")
        pa, pb = mech.body(j.body_a).point(j.point_a), mech.body(j.body_b).point(j.point_b)
        model.closure(name, j.body_a, _c(pa), j.body_b, _c(pb))
    return model.build()
