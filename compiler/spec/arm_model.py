"""Pydantic models of the `serial-arm` mechanism and the `decoupled-dynamics` strategy
(docs/spec.md, "Serial arms"). Members of the unions of compiler.spec.model.

A link is a body and the joint that moves it. The body is given by its pose (`pose`: its
frame in the base frame at the reference configuration, every joint coordinate zero) and
the joint by a point on its axis and the axis direction (`joint.at`, `joint.axis`, base
frame, reference configuration) between its `parent` (the previous link, `world` for the
first) and the link. A standard Denavit-Hartenberg row (`dh:`; T_{i-1,i} = Rz(theta)
Tz(d) Tx(a) Rx(alpha), joint i about or along z_{i-1}) is sugar for exactly that body and
joint (compiler/spec/sugar/dh.py). Each link's centre of mass and principal inertias J_x,
J_y, J_z are in its own frame (the DH frame i for a DH row). Discs ride on a carrier link.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import ConfigDict, Field, model_validator

from compiler.spec.model_base import (
    Angle,
    Length,
    Name,
    NonNegativeInertia,
    NotNull,
    OptNonNegativeInertia,
    PositiveLength,
    PositiveMass,
    Quantity,
    SpecModel,
    _exactly_one,
    _one_of_schema,
    describe,
    spec_error,
)

Number = Annotated[float, Quantity(None)]
Vector3 = Annotated[list[Length], Field(min_length=3, max_length=3)]
Direction = Annotated[list[Number], Field(min_length=3, max_length=3)]
PositiveInertia = Annotated[float, Quantity("inertia", gt=0)]
PositiveEffort = Annotated[float, Quantity(None, gt=0)]


class ArmJointSpec(SpecModel):
    """Joint i: moves link i about (revolute) or along (prismatic) its axis: the z axis of
    DH frame i-1 for a DH row, else `axis` through `at`."""

    name: Name = Field(description="the joint's name (SDFormat joint)")
    type: Literal["revolute", "prismatic"] = Field(description="revolute or prismatic")
    effort_limit: PositiveEffort = Field(
        default=1000.0, description="actuator effort limit, N m or N (default 1000)"
    )
    parent: Annotated[Name | None, NotNull()] = Field(
        default=None,
        description="the body the joint connects the link to: the previous link, world for "
        "the first (default)",
    )
    at: Annotated[Vector3 | None, NotNull()] = Field(
        default=None,
        description="a point on the joint axis, base frame at the reference configuration, m "
        "(links given by pose; a DH row fixes it)",
    )
    axis: Annotated[Direction | None, NotNull()] = Field(
        default=None,
        description="the joint axis direction, base frame at the reference configuration "
        "(links given by pose; a DH row fixes it)",
    )


class DHSpec(SpecModel):
    """Standard DH parameters of link i; theta (revolute) or d (prismatic) is the joint's
    value at the reference configuration, where its coordinate q_i is zero."""

    a: Length = Field(default=0.0, description=describe("a_i: along x_i", "length"))
    alpha: Angle = Field(default=0.0, description=describe("alpha_i: about x_i", "angle"))
    d: Length = Field(default=0.0, description=describe("d_i: along z_{i-1}", "length"))
    theta: Angle = Field(default=0.0, description=describe("theta_i: about z_{i-1}", "angle"))


class PrincipalInertiaSpec(SpecModel):
    """Principal moments of inertia about the centre of mass, along the DH frame's axes."""

    Jx: NonNegativeInertia = Field(description=describe("J_x, about x_i", "inertia"))
    Jy: NonNegativeInertia = Field(description=describe("J_y, about y_i", "inertia"))
    Jz: NonNegativeInertia = Field(description=describe("J_z, about z_i", "inertia"))


class PoseSpec(SpecModel):
    """A body frame in the base frame at the reference configuration: position and
    SDFormat roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll))."""

    position: Vector3 = Field(description="the frame's origin, m")
    rpy: Annotated[list[Angle], Field(min_length=3, max_length=3)] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0],
        description="roll, pitch, yaw (default 0 0 0)",
    )


class ArmLinkSpec(SpecModel):
    """A link: the body (`pose`, or the DH row that implies it) and the joint moving it."""

    model_config = ConfigDict(json_schema_extra=_one_of_schema("dh", "pose"))

    joint: ArmJointSpec = Field(description="joint i, which moves this link")
    dh: Annotated[DHSpec | None, NotNull()] = Field(
        default=None, description="the link's standard DH parameters (or give pose)"
    )
    pose: Annotated[PoseSpec | None, NotNull()] = Field(
        default=None,
        description="the link frame at the reference configuration, base frame (or give dh)",
    )
    mass: PositiveMass = Field(description=describe("mass of the link, > 0", "mass"))
    com: Vector3 = Field(description="centre of mass [x, y, z] in the link's DH frame, m")
    inertia: PrincipalInertiaSpec = Field(description="principal inertias about the centre")

    @model_validator(mode="after")
    def _geometry(self) -> ArmLinkSpec:
        _exactly_one(self, "dh", "pose")
        if self.dh is not None:
            for f in ("at", "axis", "parent"):
                if getattr(self.joint, f) is not None:
                    raise spec_error(f"a DH row fixes the joint's {f}: give dh or pose", f)
        elif self.joint.axis is None or self.joint.at is None:
            missing = "axis" if self.joint.axis is None else "at"
            raise spec_error(f"a link given by pose needs joint.{missing}", "joint")
        return self


class ArmBeltDrive(SpecModel):
    belt: Name = Field(description="joint k: the disc turns by q_k relative to its carrier")


class ArmGearDrive(SpecModel):
    gear: Name = Field(description="another disc: this disc turns by ratio times its angle")
    ratio: Annotated[float | Literal["solve"], NotNull()] = Field(
        default="solve",
        description="the gear ratio (a number), or solve (the decoupling pass solves it)",
    )

    @model_validator(mode="after")
    def _ratio(self) -> ArmGearDrive:
        if isinstance(self.ratio, float | int) and not isinstance(self.ratio, bool):
            if self.ratio == 0 or abs(self.ratio) > 1e6:
                raise spec_error("a gear ratio must be nonzero, |ratio| <= 1e6", "ratio")
        return self


class ArmDiscInertiaSpec(SpecModel):
    """Axial J_z; transverse J_x, J_y default to J_z / 2 (a thin disc)."""

    Jz: PositiveInertia = Field(description=describe("axial inertia J_z, > 0", "inertia"))
    Jx: OptNonNegativeInertia = Field(default=None, description="transverse, default Jz/2")
    Jy: OptNonNegativeInertia = Field(default=None, description="transverse, default Jz/2")


class ArmDiscSpec(SpecModel):
    carrier: Name = Field(description="the link the disc's axle is fixed to")
    position: Vector3 = Field(
        default_factory=lambda: [0.0, 0.0, 0.0],
        description="axle point in the carrier's DH frame, m (default: its origin)",
    )
    axis: Direction = Field(
        default_factory=lambda: [0.0, 0.0, 1.0],
        description="axle direction in the carrier's DH frame (default z: coaxial with the "
        "next joint)",
    )
    mass: PositiveMass = Field(description=describe("mass of the disc, > 0", "mass"))
    inertia: ArmDiscInertiaSpec = Field(description="the disc's inertias about its centre")
    drive: ArmBeltDrive | ArmGearDrive = Field(
        description="{belt: joint} (relative angle q_k) or {gear: disc, ratio: x|solve}"
    )


class SerialArmSpec(SpecModel):
    kind: Literal["serial-arm"] = Field(
        description="a serial arm: links given as bodies and joints, or by DH parameters"
    )
    gravity: Direction = Field(description="gravity in the base frame, m/s^2")
    links: Annotated[dict[Name, ArmLinkSpec], Field(min_length=1, max_length=12)] = Field(
        description="links 1..n in order from the base: joint, DH parameters, inertia"
    )
    discs: dict[Name, ArmDiscSpec] = Field(
        default_factory=dict, description="counter-rotating discs, by name"
    )


class ArmCounterweightSpec(SpecModel):
    mass: PositiveMass = Field(description=describe("counterweight mass, > 0", "mass"))
    radius: PositiveLength = Field(
        default=0.03, description=describe("radius of the (spherical) counterweight", "length")
    )


class DecoupledBalance(SpecModel):
    strategy: Literal["decoupled-dynamics"] = Field(
        description="adaptive balancing of a serial arm: counterweights (g = 0) and "
        "counter-rotating discs (M' diagonal, v' = 0): tau_i = k_i q_i''"
    )
    counterweights: dict[Name, ArmCounterweightSpec] = Field(
        default_factory=dict, description="a counterweight per link whose centre must move"
    )
