"""Pydantic models of a planar linkage's drive (docs/spec.md): `input` / `inputs` (driven
joints, their motion laws) and `drive` (a prescribed trajectory of an output body, the
actuated joints following by inverse kinematics). Split from compiler.spec.model, which
re-exports them."""

from __future__ import annotations

from typing import Annotated

from pydantic import ConfigDict, Field, model_validator

from compiler.spec.model_base import (
    Angle,
    Length,
    Name,
    NonZeroSpeed,
    NotNull,
    PositiveTime,
    Quantity,
    SpecModel,
    _exactly_one,
    _one_of_schema,
    describe,
    spec_error,
)

Time = Annotated[float, Quantity("time", ge=0)]


class HarmonicSpec(SpecModel):
    """One harmonic of a servo law's speed ratio: amplitude cos(order x + phase), x the
    crank angle travelled from the input's angle at t = 0."""

    order: Annotated[int, Field(ge=1, le=64)] = Field(description="harmonic order, 1 to 64")
    amplitude: Annotated[float, Quantity(None)] = Field(
        description="amplitude, a fraction of the speed (0.2: +-20 %)"
    )
    phase: Angle = Field(default=0.0, description=describe("phase", "angle"))


class ServoLawSpec(SpecModel):
    """A periodic servo law: the crank speed is `speed` times a ratio that varies with the
    crank angle, given as harmonics (ratio 1 + sum) or as a table at evenly spaced angles
    (interpolated smoothly and periodically: its trigonometric interpolant)."""

    model_config = ConfigDict(json_schema_extra=_one_of_schema("harmonics", "table"))

    harmonics: Annotated[list[HarmonicSpec] | None, NotNull(), Field(min_length=1)] = Field(
        default=None, description="speed ratio 1 + sum of harmonics (or give table)"
    )
    table: Annotated[
        list[Annotated[float, Quantity(None, gt=0)]] | None,
        NotNull(),
        Field(min_length=3, max_length=360),
    ] = Field(
        default=None,
        description="speed ratios (> 0) at crank angles 2 pi j / N from the angle at t = 0 "
        "(or give harmonics)",
    )

    @model_validator(mode="after")
    def _one_form(self) -> ServoLawSpec:
        _exactly_one(self, "harmonics", "table")
        return self


class RampSpec(SpecModel):
    duration: PositiveTime = Field(description=describe("ramp duration, > 0", "time"))


class LawSpec(SpecModel):
    """The input's motion law (absent: constant speed)."""

    model_config = ConfigDict(
        json_schema_extra={"oneOf": [{"required": [k]} for k in ("servo", "start_up", "braking")]}
    )

    servo: Annotated[ServoLawSpec | None, NotNull()] = Field(
        default=None, description="periodic servo law: speed varying within a turn"
    )
    start_up: Annotated[RampSpec | None, NotNull()] = Field(
        default=None, description="start-up from rest to `speed` (half-cosine ramp)"
    )
    braking: Annotated[RampSpec | None, NotNull()] = Field(
        default=None, description="braking from `speed` to rest (half-cosine ramp)"
    )

    @model_validator(mode="after")
    def _one_law(self) -> LawSpec:
        given = [k for k in ("servo", "start_up", "braking") if getattr(self, k) is not None]
        if len(given) != 1:
            raise spec_error(
                "give exactly one of servo, start_up or braking"
                + (f", not {' and '.join(given)}" if given else ""),
                given[-1] if given else None,
            )
        return self


class InputSpec(SpecModel):
    """A driven joint: revolute, to ground, at constant speed or under a motion law."""

    joint: Name = Field(description="the driven joint: revolute, between ground and the crank")
    angle: Angle = Field(
        default=0.0, description=describe("crank angle relative to ground at t = 0", "angle")
    )
    speed: NonZeroSpeed = Field(
        description=describe(
            "crank speed, nonzero (> 0 is CCW): constant, or the law's reference speed",
            "angular_speed",
        )
    )
    law: Annotated[LawSpec | None, NotNull()] = Field(
        default=None,
        description="the motion law the design's users run (absent: constant speed)",
    )


class WaypointSpec(SpecModel):
    """A pose of the output body reached at time `t`."""

    t: Time = Field(description=describe("time the pose is reached, >= 0", "time"))
    x: Length = Field(description=describe("x of the output body's point", "length"))
    y: Length = Field(description=describe("y of the output body's point", "length"))
    phi: Angle = Field(description=describe("angle of the output body's frame", "angle"))


class DriveSpec(SpecModel):
    """A prescribed trajectory of an output body: its pose (x, y of `point`, the frame's
    angle phi) through waypoints (fifth-order law between them, at rest at each), reached
    by the `actuated` joints, whose travel follows by inverse kinematics."""

    actuated: Annotated[list[Name], Field(min_length=1)] = Field(
        description="the actuated joints, one per degree of freedom of the output's pose (3)"
    )
    output: Name = Field(description="the moving body whose pose is prescribed")
    point: Annotated[Name | None, NotNull()] = Field(
        default=None,
        description="the output body's point whose x, y the waypoints give (default: its "
        "frame origin)",
    )
    waypoints: Annotated[list[WaypointSpec], Field(min_length=2)] = Field(
        description="poses at increasing times (at least two)"
    )
    samples: Annotated[int, Field(ge=3, le=100000)] = Field(
        default=101,
        description="evenly spaced times (both ends) at which the trajectory is checked, "
        "3 to 100000",
    )


class RangeMixin(SpecModel):
    @model_validator(mode="after")
    def _ordered(self) -> RangeMixin:
        r = getattr(self, "range", None)
        if r is not None and not r[0] < r[1]:
            raise spec_error(f"expected [lowest, highest], got {r[0]:g} >= {r[1]:g}", "range")
        return self
