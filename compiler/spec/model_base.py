"""Building blocks of the spec models (compiler.spec.model): the format's constants,
`Quantity` (a physical quantity parsed by `compiler.spec.units` into SI), the annotated
field types, `SpecModel` (frozen, strict, no unknown keys) and the custom "spec" error."""

from __future__ import annotations

import typing
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    GetCoreSchemaHandler,
    GetJsonSchemaHandler,
    StringConstraints,
)
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import PydanticCustomError, core_schema

from compiler.spec.units import (
    EXAMPLES,
    SI_UNITS,
    UNITS,
    BareNumber,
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


# The pydantic error type of a bare number in a dimensional field: spec/validation.py turns
# these into located warnings and validates again with bare numbers read in SI.
BARE_NUMBER = "bare_number"


def bare_number_error(e: BareNumber) -> PydanticCustomError:
    return PydanticCustomError(BARE_NUMBER, "{message}", {"message": str(e)})


def _fmt(bound: float) -> str:
    return f"{bound:g}"


@dataclass(frozen=True)
class Quantity:
    """`Annotated[float, Quantity("length", gt=0)]`: a number in SI or "<number> <unit>"
    (a bare nonzero number: SI, with a located warning).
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
        except BareNumber as e:
            raise bare_number_error(e) from None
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
        return {
            "anyOf": [number, {"type": "string", "pattern": quantity_pattern(dim, signed)}],
            "description": (
                f"{dim.replace('_', ' ')}: a string such as '{EXAMPLES[dim]}' (units: "
                f"{', '.join(UNITS[dim])}); a bare number is read in {SI_UNITS[dim]}, with a "
                "warning unless it is 0"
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


SOLVE = "solve"  # a value the compiler solves (strategy momentum)


@dataclass(frozen=True)
class SolveOr(Quantity):
    """`solve` (kept as the string SOLVE: the compiler solves the value) or a quantity."""

    def validate(self, value: object) -> float | str:  # type: ignore[override]
        if value == SOLVE:
            return SOLVE
        if isinstance(value, str) and value.strip().lower() == SOLVE:
            raise spec_error(f"write {SOLVE} in lower case, without spaces, got {value!r}")
        return super().validate(value)

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        return core_schema.no_info_plain_validator_function(self.validate)

    def __get_pydantic_json_schema__(
        self, schema: core_schema.CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        quantity = super().__get_pydantic_json_schema__(schema, handler)
        return {"anyOf": [{"const": SOLVE}, quantity]}
