"""Serial arms built directly in the multibody IR (tests of the spatial back end).

The reference poses are deliberately generic: body frames rotated about every axis, joint
points and axes given in the world and converted into the child frames, centres of mass off
every axis, full inertia tensors with products of inertia. A transform or sign slip in the
back end or the emitter then shows against Drake.
"""

from __future__ import annotations

import math

import numpy as np

from compiler.ir.multibody import (
    WORLD,
    Coupling,
    Inertia,
    MbJoint,
    MultibodySystem,
    Pose,
    RigidBody,
    Vec3,
    rotation_rpy,
)


def _tensor(moments: Vec3, rpy: Vec3) -> Inertia:
    R = rotation_rpy(rpy)
    full = R @ np.diag(moments) @ R.T
    return Inertia(full[0, 0], full[1, 1], full[2, 2], full[0, 1], full[0, 2], full[1, 2])


def _v(a: np.ndarray) -> Vec3:
    return (float(a[0]), float(a[1]), float(a[2]))


def _joint(
    name: str,
    kind: str,
    parent: str,
    child: RigidBody,
    point_w: Vec3,
    axis_w: Vec3,
    effort: float = 0.0,
) -> MbJoint:
    """A joint given by its point and axis in the world at the reference configuration."""
    R = child.pose.rotation()
    origin = R.T @ (np.array(point_w) - np.array(child.pose.position))
    a = np.array(axis_w) / np.linalg.norm(axis_w)
    return MbJoint(name, kind, parent, child.name, _v(origin), _v(R.T @ a), effort)  # type: ignore[arg-type]


def _link(name: str, at: Vec3, rpy: Vec3, mass: float, com: Vec3, moments: Vec3) -> RigidBody:
    return RigidBody(name, "link", Pose(at, rpy), mass, com, _tensor(moments, (0.3, -0.2, 0.5)))


def planar_rr(l1: float = 0.5, gravity: Vec3 = (0.0, -9.81, 0.0)) -> MultibodySystem:
    """Two links in the x-y plane on revolutes about z; gravity in the plane."""
    b1 = RigidBody(
        "link1",
        "link",
        Pose.planar(0.0, 0.0, 0.0),
        1.3,
        (0.21, 0.02, 0.0),
        Inertia(0.004, 0.031, 0.033),
    )
    b2 = RigidBody(
        "link2",
        "link",
        Pose.planar(l1, 0.0, 0.4),
        0.8,
        (0.17, -0.01, 0.0),
        Inertia(0.002, 0.018, 0.019),
    )
    joints = (
        _joint("shoulder", "revolute", WORLD, b1, (0.0, 0.0, 0.0), (0, 0, 1), 50.0),
        _joint("elbow", "revolute", "link1", b2, (l1, 0.0, 0.0), (0, 0, 1), 20.0),
    )
    return MultibodySystem("planar_rr", (b1, b2), joints, gravity=gravity)


def spatial_rrr(gravity: Vec3 = (0.4, -0.3, -9.81)) -> MultibodySystem:
    """Base yaw about a tilted vertical, shoulder and elbow about skew horizontal axes."""
    b1 = _link(
        "link1",
        (0.01, -0.02, 0.1),
        (0.1, 0.05, 0.3),
        2.1,
        (0.01, 0.02, 0.15),
        (0.021, 0.019, 0.006),
    )
    b2 = _link(
        "link2",
        (0.02, 0.01, 0.42),
        (-0.2, 0.4, 0.1),
        1.4,
        (0.18, 0.03, -0.02),
        (0.004, 0.025, 0.027),
    )
    b3 = _link(
        "link3",
        (0.35, 0.12, 0.55),
        (0.3, -0.1, -0.6),
        0.9,
        (0.14, -0.02, 0.01),
        (0.002, 0.011, 0.012),
    )
    joints = (
        _joint("base", "revolute", WORLD, b1, (0.0, 0.0, 0.05), (0.05, -0.02, 1.0), 80.0),
        _joint("shoulder", "revolute", "link1", b2, (0.02, 0.0, 0.4), (0.1, 1.0, 0.05), 60.0),
        _joint("elbow", "revolute", "link2", b3, (0.33, 0.1, 0.5), (-0.05, 1.0, 0.2), 30.0),
    )
    return MultibodySystem("spatial_rrr", (b1, b2, b3), joints, gravity=gravity)


def spatial_rrp_with_discs() -> MultibodySystem:
    """A spatial RR + prismatic arm with two geared discs: one on link1 geared to the
    shoulder (-2), one on link2 driven by the first disc (belt, 0.5; a chain of couplings)."""
    base = spatial_rrr()
    b1, b2, b3 = base.bodies
    slider = RigidBody(
        "slider",
        "link",
        Pose((0.3, 0.2, 0.6), (0.0, 0.2, 0.1)),
        0.6,
        (0.0, 0.01, 0.02),
        _tensor((0.001, 0.002, 0.0025), (0.1, 0.2, 0.3)),
    )
    d1 = RigidBody(
        "disc1",
        "disc",
        Pose((0.05, 0.0, 0.3), (0.2, 0.1, 0.0)),
        0.5,
        (0.0, 0.0, 0.0),
        Inertia.disc(0.003),
    )
    d2 = RigidBody(
        "disc2",
        "disc",
        Pose((0.2, 0.05, 0.45), (math.pi / 2, 0.0, 0.0)),
        0.3,
        (0.0, 0.0, 0.0),
        Inertia.disc(0.001),
    )
    joints = (
        *base.joints,
        _joint("slide", "prismatic", "link3", slider, (0.3, 0.2, 0.6), (1.0, 0.3, -0.2), 40.0),
        _joint("disc1__axle", "revolute", "link1", d1, (0.05, 0.0, 0.3), (0.1, 1.0, 0.05)),
        _joint("disc2__axle", "revolute", "link2", d2, (0.2, 0.05, 0.45), (0.0, 1.0, 0.0)),
    )
    couplings = (
        Coupling("disc1__axle", "shoulder", -2.0),
        Coupling("disc2__axle", "disc1__axle", 0.5, 0.1),
    )
    return MultibodySystem(
        "arm_with_discs", (b1, b2, b3, slider, d1, d2), joints, couplings, gravity=base.gravity
    )


def dh_rrr(h: float = 0.4, l2: float = 0.35) -> MultibodySystem:
    """The spatial RRR of serial-arm papers (standard DH: a base revolute about the vertical,
    shoulder and elbow about parallel horizontal axes; alpha_1 = pi/2), link frames on the
    joint axes, x along each link, centres of mass on the links, principal inertias."""
    b1 = RigidBody("link1", "link", Pose(), 3.0, (0.0, 0.0, 0.2), Inertia(0.05, 0.05, 0.01))
    b2 = RigidBody(
        "link2",
        "link",
        Pose((0.0, 0.0, h), (math.pi / 2, 0.0, 0.0)),
        2.0,
        (0.15, 0.0, 0.0),
        Inertia(0.002, 0.03, 0.03),
    )
    b3 = RigidBody(
        "link3",
        "link",
        Pose((l2, 0.0, h), (math.pi / 2, 0.0, 0.0)),
        1.0,
        (0.12, 0.0, 0.0),
        Inertia(0.001, 0.012, 0.012),
    )
    joints = (
        MbJoint("base", "revolute", WORLD, "link1", effort_limit=50.0),
        MbJoint("shoulder", "revolute", "link1", "link2", effort_limit=50.0),
        MbJoint("elbow", "revolute", "link2", "link3", effort_limit=50.0),
    )
    return MultibodySystem("dh_rrr", (b1, b2, b3), joints)


# The unknowns of the serial-arm formulation: masses, centres of mass along the links,
# principal inertias.
DH_RRR_UNKNOWNS = (
    "link1.mass", "link2.mass", "link3.mass",
    "link1.com.z", "link2.com.x", "link3.com.x",
    *(f"link{i}.inertia.{a}" for i in (1, 2, 3) for a in ("ixx", "iyy", "izz")),
)  # fmt: skip
