"""Pydantic models of the spec format, version 1 (docs/spec.md is the reference).

The models describe the file exactly: frozen, strict types, no unknown keys, every name
an ASCII identifier, every physical quantity parsed by `compiler.spec.units` into SI.
They check one field (or one mapping) at a time; references between sections (a joint
naming a body's point, the input joint, ...) are checked by the loader afterwards.

Extension points that stay inside version 1:
- `mechanism` is a union discriminated by `kind` (`planar-linkage`, `serial-arm` in
  compiler.spec.arm_model); a `planar-parallel` model would be one more member.
- `balance` is a union discriminated by `strategy` (`counterweights`, `assur-rrr`,
  `assur-rrp`, `given`, `decoupled-dynamics` for serial arms); a new strategy is one more
  member of `BalanceSpec`.
- joints are a union discriminated by `type` (`revolute`, `prismatic`).

Custom errors raised here have type `"spec"` and carry the final message (in the spec's
wording) in `ctx["message"]`, and optionally a sub-field in `ctx["field"]`; the loader
turns them, and pydantic's own errors, into located diagnostics.
"""

from __future__ import annotations

import typing
from typing import Annotated, Literal

from pydantic import (
    ConfigDict,
    Field,
    model_validator,
)

from compiler.spec.arm_model import DecoupledBalance, SerialArmSpec
from compiler.spec.balance_model import (
    AssurRRPBalance,
    AssurRRRBalance,
    BalanceSpec,
    CounterRotationBalance,
    GivenCounterweightSpec,
    RRRGroupSpec,
)
from compiler.spec.input_model import (
    DriveSpec,
    HarmonicSpec,
    InputSpec,
    LawSpec,
    RampSpec,
    RangeMixin,
    ServoLawSpec,
    WaypointSpec,
)
from compiler.spec.model_base import (
    _POINTS,
    DESCRIPTION_MAX_LENGTH,
    IDENTIFIER_PATTERN,
    NAME_MAX_LENGTH,
    REFERENCE_PATTERN,
    SPEC_VERSION,
    Angle,
    Length,
    Name,
    NotNull,
    OptNonNegativeInertia,
    OptNonNegativeLength,
    OptPositiveNumber,
    OptPositiveTime,
    Point,
    PositiveMass,
    PositiveTime,
    Quantity,
    Reference,
    SpecModel,
    SpecVersion,
    _exactly_one,
    _one_of_schema,
    describe,
    spec_error,
)

__all__ = [  # re-exported from the split modules (the loader and others import them here)
    "IDENTIFIER_PATTERN",
    "REFERENCE_PATTERN",
    "SPEC_VERSION",
    "AssurRRPBalance",
    "DriveSpec",
    "HarmonicSpec",
    "InputSpec",
    "LawSpec",
    "RampSpec",
    "ServoLawSpec",
    "WaypointSpec",
    "AssurRRRBalance",
    "CounterRotationBalance",
    "DecoupledBalance",
    "GivenCounterweightSpec",
    "RRRGroupSpec",
    "SerialArmSpec",
]


# ---- mechanism ---------------------------------------------------------------------------
class GroundSpec(SpecModel):
    """The fixed body: its frame is the world frame; it has only points."""

    points: Annotated[dict[Name, Point], Field(min_length=1, description=_POINTS)]


class BodySpec(SpecModel):
    """A moving rigid body; `com` and `points` in its own frame."""

    model_config = ConfigDict(json_schema_extra=_one_of_schema("radius_of_gyration", "inertia"))

    mass: PositiveMass = Field(description=describe("mass of the body, > 0", "mass"))
    com: Point = Field(description="centre of mass [x, y] in the body's frame")
    radius_of_gyration: OptNonNegativeLength = Field(
        default=None,
        description=describe(
            "radius of gyration about the centre of mass, >= 0 (or give inertia)", "length"
        ),
    )
    inertia: OptNonNegativeInertia = Field(
        default=None,
        description=describe(
            "moment of inertia about the centre of mass, >= 0 (or give radius_of_gyration)",
            "inertia",
        ),
    )
    points: Annotated[dict[Name, Point], Field(min_length=1, description=_POINTS)]

    @model_validator(mode="after")
    def _inertia_given_once(self) -> BodySpec:
        _exactly_one(self, "radius_of_gyration", "inertia")
        return self


class BodiesSpec(SpecModel):
    """`ground` plus any number of named moving bodies, in file order."""

    model_config = ConfigDict(
        extra="allow",
        json_schema_extra={
            "propertyNames": {"pattern": IDENTIFIER_PATTERN, "maxLength": NAME_MAX_LENGTH}
        },
    )
    __pydantic_extra__: dict[Name, BodySpec] = Field(init=False)  # type: ignore[assignment]

    ground: GroundSpec

    def moving(self) -> dict[str, BodySpec]:
        return dict(self.__pydantic_extra__ or {})


Connects = Annotated[
    list[Reference],
    Field(min_length=2, max_length=2, description="[body.point, body.point]"),
]


class RevoluteJoint(RangeMixin):
    """Pins the two points together."""

    key_hints: typing.ClassVar[dict[str, str]] = {"axis": "only prismatic joints have an axis"}

    type: Literal["revolute"]
    connects: Connects = Field(description="[body.point, body.point]: the points pinned together")
    range: Annotated[list[Angle] | None, NotNull(), Field(min_length=2, max_length=2)] = Field(
        default=None,
        description="[lowest, highest] relative angle (second body's frame minus the "
        "first's), checked along the motion (default: unlimited)",
    )


class PrismaticJoint(RangeMixin):
    """The second point slides along the line through the first point with direction
    `axis` (in the first body's frame); the second body is the slider."""

    type: Literal["prismatic"]
    connects: Connects = Field(
        description="[guide_body.point, slider.point]: the slider's point stays on the guide line"
    )
    axis: Angle = Field(
        description=describe("direction of the guide line in the guide body's frame", "angle")
    )
    range: Annotated[list[Length] | None, NotNull(), Field(min_length=2, max_length=2)] = Field(
        default=None,
        description="[shortest, longest] travel: the slider's point along the guide from the "
        "guide's point (a leg's stroke), checked along the motion (default: unlimited)",
    )


JointSpec = Annotated[RevoluteJoint | PrismaticJoint, Field(discriminator="type")]


class AssemblySpec(SpecModel):
    """Which of the two closures of a loop: `left_of: [J1, J2]` puts the middle joint on
    the left of the directed line J1 -> J2 (RRR); `along_guide: ahead|behind` puts it
    ahead of or behind the foot of the perpendicular along the guide (RRP)."""

    model_config = ConfigDict(json_schema_extra=_one_of_schema("left_of", "along_guide"))

    left_of: Annotated[
        list[Name] | None,
        NotNull(),
        Field(
            min_length=2,
            max_length=2,
            description="[J1, J2]: the middle joint lies left of the directed line J1 -> J2",
        ),
    ] = None
    along_guide: Annotated[
        Literal["ahead", "behind"] | None,
        NotNull(),
        Field(description="the slider's joint lies ahead of / behind the crank pin's foot"),
    ] = None

    @model_validator(mode="after")
    def _one_mode(self) -> AssemblySpec:
        _exactly_one(self, "left_of", "along_guide")
        return self


class PlanarLinkage(SpecModel):
    kind: Literal["planar-linkage"] = Field(description="a planar linkage of lower pairs")
    bodies: BodiesSpec = Field(description="`ground` and the moving bodies, by name")
    joints: Annotated[dict[Name, JointSpec], Field(min_length=1)] = Field(
        description="revolute and prismatic joints, by name"
    )
    assembly: dict[Name, AssemblySpec] = Field(
        default_factory=dict,
        description="for each loop, by the name of its middle joint: which closure",
    )
    input: Annotated[InputSpec | None, NotNull()] = Field(
        default=None, description="the driven joint and its motion (or give inputs or drive)"
    )
    inputs: Annotated[list[InputSpec] | None, NotNull(), Field(min_length=1)] = Field(
        default=None,
        description="several driven joints, one per degree of freedom (or give input or drive)",
    )
    drive: Annotated[DriveSpec | None, NotNull()] = Field(
        default=None,
        description="a prescribed trajectory of an output body and the actuated joints that "
        "follow it (or give input or inputs)",
    )

    model_config = ConfigDict(json_schema_extra=_one_of_schema("input", "inputs", "drive"))

    @model_validator(mode="after")
    def _one_input_form(self) -> PlanarLinkage:
        given = [k for k in ("input", "inputs", "drive") if getattr(self, k) is not None]
        if len(given) > 1:
            raise spec_error(
                f"give exactly one of input, inputs or drive, not {given[0]} and {given[1]}",
                given[1],
            )
        if not given:
            raise spec_error("give exactly one of input, inputs or drive")
        return self

    @property
    def drives(self) -> list[tuple[str, InputSpec]]:
        """(field, input) of every driven joint, in order (none with a pose `drive`)."""
        if self.inputs is not None:
            return [(f"mechanism.inputs.{k}", i) for k, i in enumerate(self.inputs)]
        if self.input is None:
            return []
        return [("mechanism.input", self.input)]


MechanismSpec = Annotated[PlanarLinkage | SerialArmSpec, Field(discriminator="kind")]


# ---- verify ------------------------------------------------------------------------------
class TolerancesSpec(SpecModel):
    """Absent fields take the compiler's defaults (compiler.ir.config.Tolerances)."""

    force_ratio: OptPositiveNumber = Field(
        default=None, description="exact check: balanced / original peak shaking force, > 0"
    )
    moment_ratio: OptPositiveNumber = Field(
        default=None, description="exact check: balanced / original peak shaking moment, > 0"
    )
    dynamic_force_ratio: OptPositiveNumber = Field(
        default=None, description="simulation check: balanced / original peak force, > 0"
    )
    extrapolated_force_ratio: OptPositiveNumber = Field(
        default=None,
        description="simulation check extrapolated to dt -> 0 (from dt and dt/2): "
        "balanced / original peak force, > 0",
    )
    dynamic_time_step: OptPositiveTime = Field(
        default=None, description=describe("simulation time step, > 0", "time")
    )


class StepSpec(SpecModel):
    """plant.py of a serial arm: a step of `size` in `joint`'s set point at t = 0."""

    joint: Name = Field(description="the stepped joint")
    size: Annotated[float, Quantity(None, nonzero=True)] = Field(
        description="step of the set point, rad (revolute) or m (prismatic), nonzero"
    )
    duration: PositiveTime = Field(default=2.0, description=describe("simulated time", "time"))


class RandomStatesSpec(SpecModel):
    """The random states of `balance verify` (absent fields: compiler.ir.config.RandomStates)."""

    draws: Annotated[int | None, NotNull(), Field(ge=8, le=100000)] = Field(
        default=None, description="random states drawn, 8 to 100000 (default 64)"
    )
    spread: Annotated[float | None, NotNull(), Field(gt=0, le=1)] = Field(
        default=None,
        description="input positions moved by up to this fraction of each input's range of "
        "motion, > 0 and <= 1 (default 0.25)",
    )
    seed: Annotated[int | None, NotNull(), Field(ge=0, le=2**31 - 1)] = Field(
        default=None, description="seed of the draws (default 20161)"
    )


class VerifySpec(SpecModel):
    cycles: Annotated[int, Field(ge=1, le=100)] = Field(
        default=1, description="crank turns simulated in the dynamic check, 1 to 100"
    )
    samples: Annotated[int, Field(ge=16, le=36000)] = Field(
        default=360,
        description="crank positions per turn in the exact check (and per alpha in the "
        "alpha study), 16 to 36000",
    )
    tolerances: TolerancesSpec = Field(
        default_factory=TolerancesSpec, description="pass/fail thresholds of the checks"
    )
    random_states: Annotated[RandomStatesSpec | None, NotNull()] = Field(
        default=None, description="linkages: the random states judged away from the drive"
    )
    # serial arms only (the linkage settings above do not apply to them)
    seed: Annotated[int | None, NotNull(), Field(ge=0, le=2**31 - 1)] = Field(
        default=None, description="serial arms: seed of the random states (default 0)"
    )
    step: Annotated[StepSpec | None, NotNull()] = Field(
        default=None, description="serial arms: the step plant.py applies to one joint"
    )


ARM_VERIFY_FIELDS = ("samples", "seed", "step")


# ---- the file ------------------------------------------------------------------------------
class SpecV1(SpecModel):
    """A balance-compiler design spec, format version 1."""

    model_config = ConfigDict(title="balance-compiler spec v1")

    spec_version: Annotated[int, SpecVersion()] = Field(description="the format version: 1")
    name: Name = Field(description="design name: an ASCII identifier, names the outputs")
    description: str = Field(
        default="",
        max_length=DESCRIPTION_MAX_LENGTH,
        description="free text, echoed in the report (the derivation wraps it into lines)",
    )
    mechanism: MechanismSpec = Field(description="the mechanism to balance")
    balance: BalanceSpec = Field(description="how to balance it")
    verify: VerifySpec = Field(
        default_factory=VerifySpec, description="settings of the checks of the result"
    )

    @model_validator(mode="after")
    def _kinds_agree(self) -> SpecV1:
        arm = isinstance(self.mechanism, SerialArmSpec)
        if arm != isinstance(self.balance, DecoupledBalance):
            if arm:
                raise spec_error(
                    "a serial-arm mechanism is balanced by strategy decoupled-dynamics",
                    "balance.strategy",
                )
            raise spec_error(
                "strategy decoupled-dynamics balances a serial-arm mechanism",
                "balance.strategy",
            )
        given = self.verify.model_fields_set
        wrong = sorted(given - set(ARM_VERIFY_FIELDS)) if arm else sorted(given & {"seed", "step"})
        if wrong:
            what = "a serial arm's" if arm else "a linkage's"
            raise spec_error(
                f"{wrong[0]} is not a setting of {what} checks (serial arms: "
                f"{', '.join(ARM_VERIFY_FIELDS)})",
                f"verify.{wrong[0]}",
            )
        return self
