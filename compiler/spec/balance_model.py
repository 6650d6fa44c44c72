"""Pydantic models of the spec's `balance` section (a union discriminated by `strategy`;
compiler.spec.model assembles the file). See compiler.spec.model for the conventions."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import (
    ConfigDict,
    Field,
    GetCoreSchemaHandler,
    GetJsonSchemaHandler,
    model_validator,
)
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import core_schema

from compiler.spec.arm_model import DecoupledBalance
from compiler.spec.model_base import (
    Length,
    Name,
    NonNegativeLength,
    NotNull,
    OptPositiveLength,
    OptPositiveMass,
    Point,
    PositiveLength,
    PositiveMass,
    Quantity,
    SolveOr,
    SpecModel,
    _exactly_one,
    _one_of_schema,
    bare_number_error,
    describe,
    spec_error,
)
from compiler.spec.rules_model import RULES_DESCRIPTION, RulesField
from compiler.spec.units import (
    BareNumber,
    QuantityError,
    parse_quantity,
    show,
)


# ---- balance -----------------------------------------------------------------------------
class CounterweightSpec(SpecModel):
    """Give `radius` (the compiler solves mass and direction) or `mass` (it solves radius
    and direction)."""

    model_config = ConfigDict(json_schema_extra=_one_of_schema("radius", "mass"))

    radius: OptPositiveLength = Field(
        default=None,
        description=describe("distance from the body's frame origin, > 0 (or give mass)", "length"),
    )
    mass: OptPositiveMass = Field(
        default=None, description=describe("counterweight mass, > 0 (or give radius)", "mass")
    )
    radius_of_gyration: NonNegativeLength = Field(
        default=0.0,
        description=describe("of the counterweight about its own centre, >= 0", "length"),
    )

    @model_validator(mode="after")
    def _one_given(self) -> CounterweightSpec:
        _exactly_one(self, "radius", "mass")
        return self


# the most alpha values of a sweep (balance.sweep_points, `balance sweep --points`)
SWEEP_POINTS_MAX = 10_001


class ReferencesSpec(SpecModel):
    """Published values to compare the design with (e.g. a paper's printed results): the
    derivation lists each next to the derived value and their relative difference."""

    counterweights: dict[Name, PositiveMass] = Field(
        default_factory=dict, description="expected counterweight mass per body"
    )
    alpha_optimum: Annotated[float | None, Quantity("angle"), NotNull()] = Field(
        default=None,
        description="assur-* only: the published alpha of lowest peak input torque",
    )
    peak_torque_ratio: Annotated[float | None, Quantity(None, gt=0), NotNull()] = Field(
        default=None,
        description="assur-* only: the published ratio of the peak input torque at the worst "
        "admissible alpha to that at the optimum",
    )
    printed: Annotated[str | None, NotNull(), Field(max_length=80)] = Field(
        default=None,
        description="a table of printed values the compiler knows (docs/spec.md, "
        '"references"), compared row by row with the design values it names',
    )


class CounterweightBalance(SpecModel):
    strategy: Literal["counterweights"] = Field(
        description="complete shaking-force balancing by counterweights"
    )
    counterweights: Annotated[dict[Name, CounterweightSpec], Field(min_length=1)] = Field(
        description="one counterweight per named moving body"
    )
    references: ReferencesSpec = Field(
        default_factory=ReferencesSpec, description="published values to compare with"
    )
    rules: RulesField = Field(default=None, description=RULES_DESCRIPTION)


class GivenCounterweightSpec(SpecModel):
    """A counterweight as built: the compiler places it as given and checks the design."""

    position: Point = Field(description="[x, y] in the body's frame")
    mass: PositiveMass = Field(description=describe("counterweight mass, > 0", "mass"))
    radius_of_gyration: NonNegativeLength = Field(
        default=0.0,
        description=describe("of the counterweight about its own centre, >= 0", "length"),
    )


class GivenBalance(SpecModel):
    strategy: Literal["given"] = Field(
        description="no synthesis: place the counterweights as given and check whether the "
        "design is force-balanced (for existing or hand-tuned designs)"
    )
    counterweights: dict[Name, GivenCounterweightSpec] = Field(
        default_factory=dict, description="the counterweights as built, by body"
    )
    references: ReferencesSpec = Field(
        default_factory=ReferencesSpec, description="published values to compare with"
    )
    rules: RulesField = Field(default=None, description=RULES_DESCRIPTION)


class AddedLinkSpec(SpecModel):
    """An in-line link of the added Assur group: centre of mass on the line of its joints."""

    name: Name = Field(description="name of the new body")
    length: PositiveLength = Field(description=describe("distance between its joints", "length"))
    com: Length = Field(
        description=describe("centre of mass from its proximal joint, along the link", "length")
    )
    mass: PositiveMass = Field(description=describe("mass of the link, > 0", "mass"))


class SliderSpec(SpecModel):
    name: Name = Field(description="name of the new body (the slider)")
    mass: PositiveMass = Field(description=describe("mass of the slider, > 0", "mass"))


class OptimizeSpec(SpecModel):
    optimize: Literal["peak-input-torque"] = Field(
        description="choose alpha in its admissible range to minimise this criterion"
    )


OPTIMIZE_CRITERIA = ("peak-input-torque",)


@dataclass(frozen=True)
class AlphaValue:
    """An angle, or `{optimize: <criterion>}`: one validator, so that a wrong value gets
    one message in the spec's words (not one per member of a union)."""

    def validate(self, value: object) -> float | OptimizeSpec:
        expected = "expected an angle (e.g. 164 deg) or {optimize: peak-input-torque}"
        if isinstance(value, dict):
            if set(value) != {"optimize"}:
                keys = ", ".join(map(str, value)) or "none"
                raise spec_error(f"{expected}, got a mapping with keys: {keys}")
            crit = value["optimize"]
            if crit not in OPTIMIZE_CRITERIA:
                raise spec_error(
                    f"optimize: must be one of: {', '.join(OPTIMIZE_CRITERIA)}, got {show(crit)}",
                    "optimize",
                )
            return OptimizeSpec(optimize=crit)
        try:
            return parse_quantity(value, "angle")
        except BareNumber as e:
            raise bare_number_error(e) from None
        except QuantityError:
            raise spec_error(f"{expected}, got {show(value)}") from None

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        return core_schema.no_info_plain_validator_function(self.validate)

    def __get_pydantic_json_schema__(
        self, schema: core_schema.CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        angle = Quantity("angle").__get_pydantic_json_schema__(schema, handler)
        optimize = {
            "type": "object",
            "properties": {"optimize": {"enum": list(OPTIMIZE_CRITERIA)}},
            "required": ["optimize"],
            "additionalProperties": False,
        }
        return {"anyOf": [angle, optimize]}


class _GroupBase(SpecModel):
    attach_to: Name = Field(description="the rocker of the four-bar the group is attached to")
    alpha: Annotated[float | OptimizeSpec, AlphaValue()] = Field(
        description="free angle from C->B to the group's joint on the rocker, "
        "counter-clockwise (e.g. '164 deg'), or {optimize: peak-input-torque}"
    )
    singularity_margin: Annotated[float, Quantity("angle", ge=0)] = Field(
        default=0.17453292519943295,
        description="least transmission angle of the added group during the motion (default "
        "10 deg): the angle at its middle joint, equal to the angle between the group's arm "
        "on the rocker and its singular direction; it narrows the admissible alpha",
    )
    coupler_pendulum: Literal["set", "require"] = Field(
        default="set",
        description="eq. (28): set the coupler's radius of gyration to sqrt(r2 (l2 - r2)), "
        "or require it of the spec's coupler",
    )


class RRRGroupSpec(_GroupBase):
    """The RRR group C-P2-P2'-P3: `coupler` joins P2 (on the rocker, at l3' = its `rocker`
    length from C) to P2'; `rocker` joins P3 (on ground at e = coupler length from C along
    O->C) to P2'. Assembled crossed (anti-parallelogram)."""

    coupler: AddedLinkSpec = Field(description="link 4 of the paper: P2-P2'")
    rocker: AddedLinkSpec = Field(description="link 5 of the paper: P3-P2'")


class RRPGroupSpec(_GroupBase):
    """The RRP group: `link` joins D (on the rocker, at l3' = its length from C) to the
    slider at E, which runs on a straight guide through C (a Scott-Russell mechanism)."""

    link: AddedLinkSpec = Field(description="link 4 of the paper: D-E")
    slider: SliderSpec = Field(description="the slider 5 at E")
    guide_angle: Annotated[float, Quantity("angle")] = Field(
        default=0.0,
        description="direction of the slider guide through C, from the base direction O->C "
        "(default 0 deg: along it)",
    )


class AnyMotionDiscSpec(SpecModel):
    """One counter-rotating disc on the ground, geared to the input joint, that cancels the
    angular momentum c * crank speed the design keeps: give its `ratio` (the inertia is
    solved, I = -c / ratio) or its `inertia` (the ratio is solved); neither: ratio -1."""

    name: Name = Field(default="any_motion_disc", description="the disc's name")
    at: Name | None = Field(
        default=None,
        description="the ground point on its axle (default: the input joint's ground point)",
    )
    ratio: Annotated[float | None, Quantity(None, nonzero=True)] = Field(
        default=None, description="gear ratio to the input joint, nonzero (or give inertia)"
    )
    inertia: Annotated[float | None, Quantity("inertia", gt=0)] = Field(
        default=None,
        description=describe("axial inertia, > 0 (or give ratio)", "inertia"),
    )
    mass: PositiveMass = Field(
        default=1.0, description=describe("mass of the disc, > 0 (default 1 kg)", "mass")
    )

    @model_validator(mode="after")
    def _not_both(self) -> AnyMotionDiscSpec:
        if self.ratio is not None and self.inertia is not None:
            raise spec_error("give ratio or inertia, not both", "inertia")
        return self


class AnyMotionSpec(SpecModel):
    """Make a design balanced at constant speed (H = c * crank speed) reactionless for any
    motion (start-up, braking, servo laws): H = 0."""

    disc: AnyMotionDiscSpec = Field(description="the counter-rotating disc geared to the crank")


class _AssurBalance(SpecModel):
    any_motion: Annotated[AnyMotionSpec | None, NotNull()] = Field(
        default=None,
        description="also cancel the angular momentum c * crank speed (absent: the design is "
        "moment-balanced at constant speed only)",
    )
    counterweights: Annotated[dict[Name, CounterweightSpec], Field(min_length=1)] = Field(
        description="one counterweight per named moving body (added links included)"
    )
    references: ReferencesSpec = Field(
        default_factory=ReferencesSpec, description="published values to compare with"
    )
    sweep_points: Annotated[int, Field(ge=3, le=SWEEP_POINTS_MAX)] = Field(
        default=181, description="alpha values of the study that picks or checks alpha"
    )
    rules: RulesField = Field(default=None, description=RULES_DESCRIPTION)


class AssurRRRBalance(_AssurBalance):
    strategy: Literal["assur-rrr"] = Field(
        description="complete shaking force and moment balancing by an added RRR Assur group"
    )
    group: RRRGroupSpec = Field(description="the added RRR group")


class AssurRRPBalance(_AssurBalance):
    strategy: Literal["assur-rrp"] = Field(
        description="complete shaking force and moment balancing by an added RRP Assur group"
    )
    group: RRPGroupSpec = Field(description="the added RRP group")


class DiscDriveSpec(SpecModel):
    """What turns a disc relative to its carrier: `ratio` times the relative angle of a
    joint (its second body minus its first) or of another disc to its carrier."""

    model_config = ConfigDict(json_schema_extra=_one_of_schema("joint", "disc"))

    joint: Name | None = Field(default=None, description="the driving joint (or give disc)")
    disc: Name | None = Field(default=None, description="the driving disc (or give joint)")
    ratio: Annotated[float, Quantity(None, nonzero=True)] = Field(
        description="gear ratio, nonzero: -1 counter-rotates at the drive's rate"
    )

    @model_validator(mode="after")
    def _one_given(self) -> DiscDriveSpec:
        _exactly_one(self, "joint", "disc")
        return self


class DiscSpec(SpecModel):
    """A counter-rotating disc on `carrier` (ground or a moving body), its axle at the
    carrier's point `at`; the compiler solves its axial inertia."""

    carrier: Name = Field(description="the body that carries the disc's axle")
    at: Name = Field(description="the carrier's point on the disc's axle")
    drive: DiscDriveSpec = Field(description="the joint or disc that drives it, and the ratio")
    mass: OptPositiveMass = Field(
        default=None,
        description=describe(
            "mass of the disc, > 0 (default: balance.disc_mass); on a moving carrier it "
            "enters the force balance",
            "mass",
        ),
    )


class CounterRotationBalance(SpecModel):
    strategy: Literal["counter-rotations"] = Field(
        description="complete shaking force and moment balancing the conventional way: "
        "counterweights, then counter-rotating discs geared to the links"
    )
    counterweights: Annotated[dict[Name, CounterweightSpec], Field(min_length=1)] = Field(
        description="one counterweight per named moving body"
    )
    discs: dict[Name, DiscSpec] = Field(
        default_factory=dict,
        description="the discs, by name (none: the compiler's default arrangement)",
    )
    disc_mass: PositiveMass = Field(
        default=1.0,
        description=describe("mass of each disc that gives none, > 0 (default 1 kg)", "mass"),
    )
    compare: dict[
        Name, Annotated[AssurRRRBalance | AssurRRPBalance, Field(discriminator="strategy")]
    ] = Field(
        default_factory=dict,
        description="other complete solutions of the same mechanism to compile and compare "
        "with (assur-rrr, assur-rrp balance sections), by label",
    )
    references: ReferencesSpec = Field(
        default_factory=ReferencesSpec, description="published values to compare with"
    )
    rules: RulesField = Field(default=None, description=RULES_DESCRIPTION)


# ---- strategy momentum: a value written `solve` is solved ------------------------------
SolvedMass = Annotated[float | str, SolveOr("mass", gt=0)]  # a mass or SOLVE
SolvedInertia = Annotated[float | str, SolveOr("inertia", ge=0)]
ClaimName = Literal["shaking_force", "shaking_moment_constant_speed", "shaking_moment_any_motion"]


class MomentumCounterweightSpec(SpecModel):
    """A counterweight (a point mass) at a point of the body; its mass given or solved."""

    at: Point = Field(description="[x, y] in the body's frame")
    mass: SolvedMass = Field(
        description=describe("solve, or the counterweight's mass, > 0", "mass")
    )


class MomentumDiscSpec(SpecModel):
    """A counter-rotating disc on `carrier`, its axle at the carrier's point `at`, turned
    relative to the carrier by `drive`; its axial inertia and its mass given or solved."""

    carrier: Name = Field(description="the body that carries the disc's axle")
    at: Name = Field(description="the carrier's point on the disc's axle")
    drive: DiscDriveSpec = Field(description="the joint or disc that drives it, and the ratio")
    inertia: SolvedInertia = Field(
        description=describe("solve, or the disc's axial inertia, >= 0", "inertia")
    )
    mass: SolvedMass = Field(
        description=describe(
            "solve, or the disc's mass, > 0 (at its axle: on a moving carrier it enters the "
            "force balance)",
            "mass",
        )
    )


class MomentumBalance(SpecModel):
    strategy: Literal["momentum"] = Field(
        description="momentum balancing: the values written `solve` of the given elements "
        "are solved so that the momentum meets the claims at every state"
    )
    claims: Annotated[list[ClaimName], Field(min_length=1)] = Field(
        description="what the design must meet: shaking_force (L = 0 for every motion), "
        "shaking_moment_any_motion (H = 0 for every motion), shaking_moment_constant_speed "
        "(H = c * input speed: no moment at constant speed; one input only)"
    )
    counterweights: dict[Name, MomentumCounterweightSpec] = Field(
        default_factory=dict, description="one counterweight per named moving body"
    )
    discs: dict[Name, MomentumDiscSpec] = Field(
        default_factory=dict, description="counter-rotating discs, by name"
    )
    inertias: dict[Name, Literal["solve"]] = Field(
        default_factory=dict,
        description="moving bodies whose inertia about their centre of mass is solved "
        "(the inertia the body must have): body: solve",
    )
    references: ReferencesSpec = Field(
        default_factory=ReferencesSpec, description="published values to compare with"
    )
    rules: RulesField = Field(default=None, description=RULES_DESCRIPTION)


BalanceSpec = Annotated[
    CounterweightBalance
    | AssurRRRBalance
    | AssurRRPBalance
    | GivenBalance
    | CounterRotationBalance
    | DecoupledBalance
    | MomentumBalance,
    Field(discriminator="strategy"),
]
