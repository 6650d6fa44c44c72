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

import types
import typing
from dataclasses import dataclass
from typing import Annotated, Any, Literal, get_args, get_origin

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    GetCoreSchemaHandler,
    GetJsonSchemaHandler,
    StringConstraints,
    model_validator,
)
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import PydanticCustomError, core_schema

from compiler.spec.units import (
    EXAMPLES,
    SI_UNITS,
    UNITS,
    Dimension,
    QuantityError,
    parse_number,
    parse_quantity,
    quantity_pattern,
    show,
)

SPEC_VERSION = 1
IDENTIFIER_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*$"
REFERENCE_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*$"
NAME_MAX_LENGTH = 64
DESCRIPTION_MAX_LENGTH = 200_000  # characters of free text
# Every number of a spec, in SI units, is at most this in magnitude: products of a few
# spec values (m k^2, m w^2 l, PD gains) then stay far inside the range of a float.
MAX_MAGNITUDE = 1e9
# ... and a nonzero one at least this (subnormal floats are not even read back by
# SDFormat; 1e-30 still admits the inertias of micromechanisms, ~1e-20 kg m^2)
MIN_MAGNITUDE = 1e-30


def spec_error(message: str, field: str | None = None) -> PydanticCustomError:
    ctx: dict[str, Any] = {"message": message}
    if field is not None:
        ctx["field"] = field
    return PydanticCustomError("spec", "{message}", ctx)


def _fmt(bound: float) -> str:
    return f"{bound:g}"


@dataclass(frozen=True)
class Quantity:
    """`Annotated[float, Quantity("length", gt=0)]`: "<number> <unit>" (a bare 0 too).
    `dimension=None` is a plain dimensionless number (no string form)."""

    dimension: Dimension | None
    gt: float | None = None
    ge: float | None = None
    nonzero: bool = False

    def validate(self, value: object) -> float:
        try:
            if self.dimension is None:
                x = parse_number(value)
            else:
                x = parse_quantity(value, self.dimension)
        except QuantityError as e:
            raise spec_error(str(e)) from None
        unit = f" {SI_UNITS[self.dimension]}" if self.dimension is not None else ""
        if abs(x) > MAX_MAGNITUDE:
            raise spec_error(
                f"out of range: the magnitude must be <= {_fmt(MAX_MAGNITUDE)}{unit}, "
                f"got {show(value)}"
            )
        if x != 0 and abs(x) < MIN_MAGNITUDE:
            raise spec_error(
                f"out of range: a nonzero magnitude must be >= {_fmt(MIN_MAGNITUDE)}{unit} "
                f"(or exactly 0 where 0 is allowed), got {show(value)}"
            )
        if self.gt is not None and not x > self.gt:
            raise spec_error(f"must be > {_fmt(self.gt)}, got {show(value)}")
        if self.ge is not None and not x >= self.ge:
            raise spec_error(f"must be >= {_fmt(self.ge)}, got {show(value)}")
        if self.nonzero and x == 0:
            raise spec_error(f"must be nonzero, got {show(value)}")
        return x

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        return core_schema.no_info_plain_validator_function(self.validate)

    def __get_pydantic_json_schema__(
        self, schema: core_schema.CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        number: dict[str, Any] = {"type": "number", "maximum": MAX_MAGNITUDE}
        if self.gt is None and self.ge is None:
            number["minimum"] = -MAX_MAGNITUDE
        if self.gt is not None:
            number["exclusiveMinimum"] = self.gt
        if self.ge is not None:
            number["minimum"] = self.ge
        if self.nonzero:
            number["not"] = {"const": 0}
        if self.dimension is None:
            return number
        dim = self.dimension
        signed = self.gt is None and self.ge is None
        zero: list[dict[str, Any]] = [] if self.nonzero or self.gt is not None else [{"const": 0}]
        return {
            "anyOf": [*zero, {"type": "string", "pattern": quantity_pattern(dim, signed)}],
            "description": (
                f"{dim.replace('_', ' ')}: a string such as '{EXAMPLES[dim]}' (units: "
                f"{', '.join(UNITS[dim])}); a bare number only for 0"
            ),
        }


@dataclass(frozen=True)
class SpecVersion:
    """The integer 1 (not `true`, not 1.0)."""

    def validate(self, value: object) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise spec_error(f"expected an integer, got {show(value)}")
        if value != SPEC_VERSION:
            raise spec_error(
                f"unsupported spec_version {show(value)} (this compiler reads "
                f"spec_version: {SPEC_VERSION})"
            )
        return value

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        return core_schema.no_info_plain_validator_function(self.validate)

    def __get_pydantic_json_schema__(
        self, schema: core_schema.CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        return {"const": SPEC_VERSION, "type": "integer"}


@dataclass(frozen=True)
class NotNull:
    """`Annotated[X | None, NotNull()] = None`: the field may be absent (None), but an
    explicit YAML `null` is an error, as for every other field."""

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        schema = handler(source)
        while schema.get("type") == "nullable":
            schema = schema["schema"]  # type: ignore[typeddict-item]
        return schema


def describe(text: str, dimension: Dimension) -> str:
    """A field description with the accepted forms of its quantity."""
    return (
        f"{text}: a number in {SI_UNITS[dimension]} or a string such as "
        f"'{EXAMPLES[dimension]}' (units: {', '.join(UNITS[dimension])})"
    )


Name = Annotated[str, StringConstraints(pattern=IDENTIFIER_PATTERN, max_length=NAME_MAX_LENGTH)]
Reference = Annotated[str, StringConstraints(pattern=REFERENCE_PATTERN)]

Length = Annotated[float, Quantity("length")]
Angle = Annotated[float, Quantity("angle")]
PositiveMass = Annotated[float, Quantity("mass", gt=0)]
PositiveLength = Annotated[float, Quantity("length", gt=0)]
NonNegativeLength = Annotated[float, Quantity("length", ge=0)]
NonNegativeInertia = Annotated[float, Quantity("inertia", ge=0)]
NonZeroSpeed = Annotated[float, Quantity("angular_speed", nonzero=True)]
PositiveNumber = Annotated[float, Quantity(None, gt=0)]
PositiveTime = Annotated[float, Quantity("time", gt=0)]
# Optional fields: absent means None; an explicit YAML `null` is rejected by Quantity.
OptPositiveMass = Annotated[float | None, Quantity("mass", gt=0)]
OptPositiveLength = Annotated[float | None, Quantity("length", gt=0)]
OptNonNegativeLength = Annotated[float | None, Quantity("length", ge=0)]
OptNonNegativeInertia = Annotated[float | None, Quantity("inertia", ge=0)]
OptPositiveNumber = Annotated[float | None, Quantity(None, gt=0)]
OptPositiveTime = Annotated[float | None, Quantity("time", gt=0)]

Point = Annotated[
    list[Length],
    Field(min_length=2, max_length=2, description="[x, y] in the body's frame"),
]


_POINTS = "named points [x, y] in the body's frame (at least one)"


class SpecModel(BaseModel):
    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)

    # Extra words for the "unknown key" message, by key (see RevoluteJoint).
    key_hints: typing.ClassVar[dict[str, str]] = {}


def _exactly_one(model: BaseModel, a: str, b: str) -> None:
    has_a, has_b = getattr(model, a) is not None, getattr(model, b) is not None
    if has_a and has_b:
        raise spec_error(f"give exactly one of {a} or {b}, not both", b)
    if not has_a and not has_b:
        raise spec_error(f"give exactly one of {a} or {b}")


def _one_of_schema(*keys: str) -> dict[str, Any]:
    return {"oneOf": [{"required": [k]} for k in keys]}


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


class RevoluteJoint(SpecModel):
    """Pins the two points together."""

    key_hints: typing.ClassVar[dict[str, str]] = {"axis": "only prismatic joints have an axis"}

    type: Literal["revolute"]
    connects: Connects = Field(description="[body.point, body.point]: the points pinned together")


class PrismaticJoint(SpecModel):
    """The second point slides along the line through the first point with direction
    `axis` (in the first body's frame); the second body is the slider."""

    type: Literal["prismatic"]
    connects: Connects = Field(
        description="[guide_body.point, slider.point]: the slider's point stays on the guide line"
    )
    axis: Angle = Field(
        description=describe("direction of the guide line in the guide body's frame", "angle")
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
        default=None, description="the driven joint and its motion (or give inputs)"
    )
    inputs: Annotated[list[InputSpec] | None, NotNull(), Field(min_length=1)] = Field(
        default=None,
        description="several driven joints, one per degree of freedom (or give input)",
    )

    model_config = ConfigDict(json_schema_extra=_one_of_schema("input", "inputs"))

    @model_validator(mode="after")
    def _one_input_form(self) -> PlanarLinkage:
        _exactly_one(self, "input", "inputs")
        return self

    @property
    def drives(self) -> list[tuple[str, InputSpec]]:
        """(field, input) of every driven joint, in order."""
        if self.inputs is not None:
            return [(f"mechanism.inputs.{k}", i) for k, i in enumerate(self.inputs)]
        assert self.input is not None
        return [("mechanism.input", self.input)]


# The serial-arm members live in their own module (it imports this one's building blocks,
# so it is imported here, after them; import it through this module).
from compiler.spec.arm_model import DecoupledBalance, SerialArmSpec  # noqa: E402

MechanismSpec = Annotated[PlanarLinkage | SerialArmSpec, Field(discriminator="kind")]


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
    sweep_points: Annotated[int, Field(ge=3, le=10001)] = Field(
        default=181, description="alpha values of the study that picks or checks alpha"
    )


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


BalanceSpec = Annotated[
    CounterweightBalance
    | AssurRRRBalance
    | AssurRRPBalance
    | GivenBalance
    | CounterRotationBalance
    | DecoupledBalance,
    Field(discriminator="strategy"),
]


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


# ---- type walking (for messages) -----------------------------------------------------------
def _strip(tp: Any) -> Any:
    """Drop Annotated and Optional wrappers."""
    while True:
        origin = get_origin(tp)
        if origin is Annotated:
            tp = get_args(tp)[0]
        elif origin in (typing.Union, types.UnionType):
            members = [a for a in get_args(tp) if a is not type(None)]
            if len(members) != 1:
                return tp
            tp = members[0]
        else:
            return tp


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _tags(model: type[BaseModel], discriminator: str) -> set[Any]:
    field = model.model_fields.get(discriminator)
    if field is None or get_origin(field.annotation) is not Literal:
        return set()
    return set(get_args(field.annotation))


def _discriminator(tp: Any) -> str | None:
    """The discriminator of an `Annotated[..., Field(discriminator=...)]`, if any."""
    if get_origin(tp) is Annotated:
        for meta in get_args(tp)[1:]:
            disc = getattr(meta, "discriminator", None)
            if isinstance(disc, str):
                return disc
    return None


def _extra_type(model: type[BaseModel]) -> Any:
    if model.model_config.get("extra") != "allow":
        return None
    ann = typing.get_type_hints(model, include_extras=True).get("__pydantic_extra__")
    return get_args(ann)[1] if ann is not None else None


def walk_loc(
    loc: tuple[int | str, ...], root: type[BaseModel] = SpecV1
) -> tuple[tuple[int | str, ...], Any]:
    """A pydantic error location -> (the path in the data, the declared type there).

    Pydantic puts the tag of a discriminated union into `loc` (`joints.O.revolute.axis`);
    the path drops it (`joints.O.axis`), as it drops the `[key]` marker of an invalid
    mapping key. The type is None when the location leaves the models."""
    path: list[int | str] = []
    tp: Any = root
    disc: str | None = None
    for elem in loc:
        if elem == "[key]":
            return tuple(path), str
        if disc is not None:  # elem is the tag that chose the member
            tp = _strip(tp)
            members = get_args(tp) if get_origin(tp) in (typing.Union, types.UnionType) else (tp,)
            chosen = [m for m in members if _is_model(m) and elem in _tags(m, disc)]
            tp, disc = (chosen[0] if len(chosen) == 1 else None), None
            continue
        path.append(elem)
        tp = _strip(tp)
        origin = get_origin(tp)
        if _is_model(tp):
            field = tp.model_fields.get(elem) if isinstance(elem, str) else None
            if field is not None:
                tp, disc = field.annotation, field.discriminator
                if not isinstance(disc, str):
                    disc = None
            elif (extra := _extra_type(tp)) is not None:
                tp, disc = extra, _discriminator(extra)
            else:
                tp = None
        elif origin is dict:
            tp = get_args(tp)[1]
            disc = _discriminator(tp)
        elif origin is list:
            tp = get_args(tp)[0]
            disc = _discriminator(tp)
        else:
            tp = None
    return tuple(path), (_strip(tp) if tp is not None else None)


def allowed_keys(loc: tuple[int | str, ...]) -> tuple[tuple[str, ...], dict[str, str]]:
    """The keys the mapping at `loc` may have, and hints for some forbidden ones."""
    tp = walk_loc(loc)[1]
    if _is_model(tp):
        return tuple(tp.model_fields), dict(getattr(tp, "key_hints", {}))
    return (), {}
