"""The shape and bounds of what `balance verify DIR` and `balance view DIR` read from a
compiled directory's design.json: one pydantic model per record kind, bounded as the
spec's own fields are (compiler.spec.model: samples 16 to 36000, cycles 1 to 100, seeds
0 to 2^31 - 1, tolerances positive, names ASCII identifiers of at most 64 characters).
A directory is not trusted: a hand-edited or crafted design.json whose fields are out of
these bounds (samples 0.5 or 1e12, a seed of -5, draws 1e9, a name that is a path or holds
a newline) is refused with one located line (`VerifyInputError`, exit 2) before anything
is computed, printed or written under a name it gives.

`validated(Model, doc, path)` is the one entry: it returns the model or raises the first
error, located at its dotted field path in design.json."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StringConstraints,
    ValidationError,
    model_validator,
)

from compiler.errors import CompilerError, Diagnostic
from compiler.spec.model_base import (
    IDENTIFIER_PATTERN,
    MAX_MAGNITUDE,
    NAME_MAX_LENGTH,
)

M = TypeVar("M", bound=BaseModel)

MAX_SAMPLES = 36_000  # the spec's verify.samples bound (linkages and serial arms)
MAX_TABLE = 100_000  # a robot's tabulated drive: the robot spec's samples bound
MAX_DRAWS = 100_000  # random states: the robot spec's random_states bound
MAX_INPUTS = 16
MAX_STAGES = 8
SEED_MAX = 2**63 - 1

Name = Annotated[str, StringConstraints(pattern=IDENTIFIER_PATTERN, max_length=NAME_MAX_LENGTH)]
# a file of the directory, by its bare name (no separator, not "." or "..", no control)
FileName = Annotated[
    str, StringConstraints(pattern=r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$", max_length=128)
]
Strategy = Annotated[str, StringConstraints(pattern=r"^[a-z][a-z0-9_-]*$", max_length=64)]
Finite = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(allow_inf_nan=False, gt=0)]
Speed = Annotated[float, Field(allow_inf_nan=False, ge=-MAX_MAGNITUDE, le=MAX_MAGNITUDE)]
Seed = Annotated[int, Field(ge=0, le=SEED_MAX)]
Samples = Annotated[int, Field(ge=16, le=MAX_SAMPLES)]


class _Record(BaseModel):
    """Strict (no 0.5 for an integer, no "1" for a number, no true for 1), frozen; keys
    this reader does not use are ignored (the record carries more than verify needs)."""

    model_config = ConfigDict(strict=True, frozen=True, extra="ignore")


class SpecRecord(_Record):
    name: Name


class Header(_Record):
    """What every compiled directory's design.json has: the design's name."""

    spec: SpecRecord


class VerifyInputError(CompilerError):
    """A directory `balance verify` cannot read as a compiled design (exit code 2)."""

    def __init__(self, path: Path | str, field: str, message: str):
        super().__init__([Diagnostic(str(path), 1, 1, field, message)])


# ---- linkages (compiler.verify.plan) -----------------------------------------------------
class Tolerances(_Record):
    force_ratio: Positive
    moment_ratio: Positive
    dynamic_force_ratio: Positive
    extrapolated_force_ratio: Positive
    dynamic_time_step: Positive


class InputRecord(_Record):
    joint: Name
    kind: Literal["revolute", "prismatic"]
    law: Literal["constant_speed", "servo", "start_up", "braking", "tabulated"]
    # the joint coordinate at t = 0, from the emitted configuration (the compiler writes
    # 0): within one turn, as the closure follows the drive from there (1e6: minutes)
    position0: Annotated[float, Field(allow_inf_nan=False, ge=-2 * math.pi, le=2 * math.pi)]
    rate: Speed
    angle0: Finite
    speed: Speed
    motion_law: dict[str, Any] | None = None  # compiler.verify.plan._motion reads it


class PoseTable(_Record):
    """A pose drive's actuated joints, tabulated (compiler.verify.plan._table checks the
    shapes and that the times increase)."""

    t: Annotated[list[Finite], Field(min_length=2, max_length=MAX_TABLE)]
    position: Annotated[list[list[Finite]], Field(min_length=2, max_length=MAX_TABLE)]
    rate: Annotated[list[list[Finite]], Field(min_length=2, max_length=MAX_TABLE)]
    acceleration: Annotated[list[list[Finite]], Field(min_length=2, max_length=MAX_TABLE)]


class DriveRecord(_Record):
    duration: Positive
    inputs: list[InputRecord] = Field(min_length=1, max_length=MAX_INPUTS)
    tabulated: PoseTable | None = None


class RandomStatesRecord(_Record):
    seed: Seed
    draws: Annotated[int, Field(ge=1, le=MAX_DRAWS)]
    min_accepted: Annotated[int, Field(ge=1, le=MAX_DRAWS)]
    spread: Annotated[float, Field(allow_inf_nan=False, gt=0, le=1)]


class LinkageVerification(_Record):
    cycles: Annotated[int, Field(ge=1, le=100)]
    samples: Samples
    tolerances: Tolerances
    models: dict[Name, FileName] = Field(min_length=2, max_length=MAX_STAGES)
    drive: DriveRecord
    random_states: RandomStatesRecord


class LinkageDesign(_Record):
    strategy: Strategy
    claims: list[Name] = Field(max_length=16)


class LinkageRecord(Header):
    design: LinkageDesign
    verification: LinkageVerification


# ---- serial arms (compiler.verify.arm_check) --------------------------------------------
class ArmVerification(_Record):
    models: dict[Name, FileName] = Field(min_length=2, max_length=MAX_STAGES)
    samples: Samples
    seed: Seed
    tolerance: Positive
    joints: list[Name] = Field(min_length=1, max_length=MAX_INPUTS)
    gravity: list[Finite] = Field(min_length=3, max_length=3)
    constant_loads: dict[Name, Finite] = Field(max_length=MAX_INPUTS)


class Decoupled(_Record):
    k: Positive


class ArmDesign(_Record):
    strategy: Strategy
    claims: list[Name] = Field(max_length=16)
    decoupled: dict[Name, Decoupled] = Field(max_length=MAX_INPUTS)


class ArmRecord(Header):
    design: ArmDesign
    verification: ArmVerification


# ---- blocks (compiler.verify.block) -----------------------------------------------------
Row = Annotated[list[Finite], Field(min_length=1, max_length=MAX_INPUTS)]
Table = Annotated[list[Row], Field(min_length=3, max_length=MAX_TABLE)]


class TabulatedRecord(_Record):
    t: Annotated[list[Finite], Field(min_length=3, max_length=MAX_TABLE)]
    position: Table
    rate: Table
    acceleration: Table

    @model_validator(mode="after")
    def _one_row_per_time(self) -> TabulatedRecord:
        n, width = len(self.t), len(self.position[0])
        for name in ("position", "rate", "acceleration"):
            rows = getattr(self, name)
            if len(rows) != n or any(len(r) != width for r in rows):
                raise ValueError(f"{name}: expected {n} rows of {width} numbers, one per time")
        if any(b <= a for a, b in zip(self.t, self.t[1:], strict=False)):
            raise ValueError("t: the times must increase")
        return self


class RobotRandomStates(_Record):
    seed: Seed
    draws: Annotated[int, Field(ge=8, le=MAX_DRAWS)]
    spread: Positive


class RobotVerification(_Record):
    models: dict[Name, FileName] = Field(min_length=2, max_length=MAX_STAGES)
    inputs: list[Name] = Field(min_length=1, max_length=MAX_INPUTS)
    drive: TabulatedRecord
    random_states: RobotRandomStates
    tolerance: Positive


class RobotDesign(_Record):
    strategy: Strategy
    claims: list[Name] = Field(max_length=16)


class RobotRecord(Header):
    kind: Literal["planar-parallel-robot", "scott-russell-block"]
    verification: RobotVerification
    design: RobotDesign


# ---- errors ------------------------------------------------------------------------------
def _dotted(loc: tuple[int | str, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _shown(value: Any) -> str:
    if isinstance(value, dict | list):
        return f"a {type(value).__name__} of {len(value)}"
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def validated(model: type[M], doc: Any, path: Path) -> M:
    """`doc` (design.json's data) as `model`; the first error raised as VerifyInputError,
    at its field path, with the value found (shown short and escaped)."""
    try:
        return model.model_validate(doc)
    except ValidationError as e:
        err = e.errors(include_url=False)[0]
        loc = tuple(err["loc"])
        message = str(err["msg"])
        if err["type"] == "missing":
            raise VerifyInputError(
                path, _dotted(loc), "missing (not a design.json of this compiler?)"
            ) from None
        if err["type"] == "string_pattern_mismatch":
            message = "must be a plain name (letters, digits, _; a file name: also . and -)"
        raise VerifyInputError(
            path, _dotted(loc), f"{message[0].lower()}{message[1:]}, got {_shown(err['input'])}"
        ) from None
