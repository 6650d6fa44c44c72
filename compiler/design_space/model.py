"""Study files (specs/studies/*.yaml): the parameters of a design-space study, how they are
sampled, the figures recorded, and the manufacturing tolerances of `balance tolerance`.

    study_version: 1
    name: fourbar_rrr_geometry
    parameters:
      coupler_length:                          # the column name
        path: mechanism.bodies.coupler.points.B  # any number (or point) of the spec
        range: [255 mm, 285 mm]
        steps: 20                              # grid only
      alpha: {path: balance.group.alpha, range: [150 deg, 200 deg], steps: 20}
    sampling: {method: grid}                   # or random | latin-hypercube | sobol,
                                               # with points: N and seed: S
    figures: [added_mass, peak_input_torque, force_ratio, moment_ratio]
    batch_size: 20
    tolerance: {lengths: 0.05 mm, masses: 1 %, counterweight_positions: 0.1 mm}

The YAML rules, schema errors and their locations are the spec's (compiler/spec/loader.py):
every problem is a `file:line:col: field: message` diagnostic. A parameter whose path names a
point (a list of two lengths) takes the point's distance from its body's frame origin along
its direction in the spec (for a link drawn along its x axis: the link's length).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from compiler.errors import Diagnostic, SpecError, diagnostic
from compiler.spec.units import QuantityError, dimension_of, parse_quantity, si_record

Method = Literal["grid", "random", "latin-hypercube", "sobol"]
FIGURES = (
    "added_mass",
    "added_inertia",
    "peak_input_torque",
    "peak_input_torque_original",
    "force_ratio",
    "moment_ratio",
    "peak_joint_reaction",
)
SI_UNIT = {
    "length": "m",
    "mass": "kg",
    "inertia": "kg m^2",
    "angle": "rad",
    "angular_speed": "rad/s",
    "time": "s",
    "number": "1",
}
_UNIT_RE = re.compile(r"^\s*[-+0-9.eE]+\s*(?P<unit>.+?)\s*$")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


# The most points a study runs (a grid's steps multiplied, or sampling.points): every point
# is a whole compile, the design matrix and the table are held in memory (docs/studies.md)
MAX_POINTS = 100_000


class ParameterSpec(_Strict):
    path: str = Field(min_length=1, max_length=300)
    range: list[float | int | str] = Field(min_length=2, max_length=2)
    steps: int | None = Field(default=None, ge=2, le=100_000)


class SamplingSpec(_Strict):
    method: Method = "grid"
    points: int | None = Field(default=None, ge=1, le=MAX_POINTS)
    seed: int = Field(default=0, ge=0, le=2**63 - 1)


class ToleranceSpec(_Strict):
    lengths: float | int | str = "0.05 mm"
    masses: float | int | str = "1 %"
    counterweight_positions: float | int | str = "0.1 mm"
    samples: int = Field(default=10_000, ge=10, le=10_000_000)
    seed: int = Field(default=0, ge=0, le=2**63 - 1)


class StudyV1(_Strict):
    study_version: Literal[1]
    name: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", max_length=100)
    description: str = ""
    parameters: dict[str, ParameterSpec] = Field(default_factory=dict)
    sampling: SamplingSpec = SamplingSpec()
    figures: list[Literal[FIGURES]] = Field(default_factory=lambda: list(FIGURES))  # type: ignore[valid-type]
    batch_size: int = Field(default=20, ge=1, le=100_000)
    tolerance: ToleranceSpec = ToleranceSpec()


@dataclass(frozen=True)
class Parameter:
    name: str
    path: str  # dotted spec path
    low: float  # SI
    high: float
    dimension: str
    steps: int | None

    @property
    def unit(self) -> str:
        return SI_UNIT[self.dimension]


@dataclass(frozen=True)
class Tolerance:
    lengths: float  # m, half-width of the uniform interval
    masses: float  # relative (0.01 = 1 %)
    counterweight_positions: float  # m
    samples: int
    seed: int


@dataclass(frozen=True)
class Study:
    name: str
    file: str
    parameters: tuple[Parameter, ...]
    method: str
    points: int
    seed: int
    figures: tuple[str, ...]
    batch_size: int
    tolerance: Tolerance
    text: str  # the study file's text (its hash identifies a resumable run)


DEFAULT = StudyV1(study_version=1, name="default")


def _message(err: Any) -> tuple[str, str]:
    loc = ".".join(str(p) for p in err["loc"] if not str(p).startswith(("function-", "literal")))
    loc = re.sub(r"\.(int|float|str)(?=\.|$)", "", loc)
    if err["type"] == "extra_forbidden":
        return loc, f"unknown key {str(err['loc'][-1])!r}"
    if err["type"] == "missing":
        return loc, "required field missing"
    return loc, str(err["msg"])


def _dimension(value: object) -> str | None:
    if isinstance(value, str):
        m = _UNIT_RE.match(value)
        if m and m["unit"] == "%":
            return "number"
        return dimension_of(m["unit"]) if m else None
    return None


def _quantity(value: object, dimension: str) -> float:
    if isinstance(value, str) and value.strip().endswith("%"):
        if dimension != "number":
            raise QuantityError(f"a percentage is not a {dimension}")
        return float(value.strip()[:-1].strip()) / 100.0
    if dimension == "number":
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise QuantityError(f"expected a number, got {value!r}")
        return float(value)
    with si_record():  # a bare number in a study file is SI (ranges name their units)
        return parse_quantity(value, dimension)  # type: ignore[arg-type]


def load_study(path: str, spec_data: Any) -> Study:
    """The study file at `path`, checked against the spec's plain data `spec_data` (every
    parameter path must name a number or point of the spec). Raises `SpecError`."""
    from compiler.limits import MAX_SPEC_BYTES, read_text
    from compiler.spec.loader import parse_document

    try:
        text = read_text(path, MAX_SPEC_BYTES)
    except (OSError, UnicodeDecodeError) as e:
        raise SpecError([Diagnostic(path, 1, 1, "", f"cannot read the study file: {e}")]) from None
    data, smap = parse_document(text, path)
    return study_from(data, smap, path, text, spec_data)


def study_from(
    data: Any, smap: dict[str, tuple[int, int]], path: str, text: str, spec_data: Any
) -> Study:
    try:
        model = StudyV1.model_validate(data)
    except ValidationError as e:
        found = [diagnostic(path, smap, *_message(err)) for err in e.errors()]
        raise SpecError(sorted(found, key=lambda d: (d.line, d.column))) from None
    diags: list[Diagnostic] = []
    params = _parameters(model, smap, path, spec_data, diags)
    s = model.sampling
    if s.method == "grid":
        if s.points is not None:
            diags.append(
                diagnostic(path, smap, "sampling.points", "a grid's size is its steps' product")
            )
        points = 1
        for q in params:
            points *= q.steps or 1
        if points > MAX_POINTS:
            steps = " x ".join(str(q.steps) for q in params)
            diags.append(
                diagnostic(
                    path,
                    smap,
                    "parameters",
                    f"a grid of {steps} = {points} points: at most {MAX_POINTS} points "
                    "(fewer steps, or a sampled study)",
                )
            )
    else:
        if s.points is None:
            diags.append(diagnostic(path, smap, "sampling", f"{s.method} needs points: N"))
        points = s.points or 0
    if not model.parameters and "parameters" in (data or {}):
        diags.append(diagnostic(path, smap, "parameters", "name at least one parameter"))
    tol = _tolerance(model.tolerance, smap, path, diags)
    if diags or tol is None:
        raise SpecError(sorted(diags, key=lambda d: (d.line, d.column)))
    return Study(
        model.name,
        path,
        tuple(params),
        s.method,
        points,
        s.seed,
        tuple(dict.fromkeys(model.figures)),
        model.batch_size,
        tol,
        text,
    )


def _parameters(
    model: StudyV1,
    smap: dict[str, tuple[int, int]],
    path: str,
    spec_data: Any,
    diags: list[Diagnostic],
) -> list[Parameter]:
    """The study's parameters, each resolved against the spec and given its dimension;
    what is wrong is added to `diags`."""
    from compiler.design_space.overrides import resolve

    params = []
    for name, p in model.parameters.items():
        where = f"parameters.{name}"
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            diags.append(diagnostic(path, smap, where, "a parameter name is an identifier"))
            continue
        target = resolve(spec_data, p.path)
        if isinstance(target, str):
            diags.append(diagnostic(path, smap, f"{where}.path", target))
            continue
        # the spec's own value says what the field is; a plain number there (SI) leaves it
        # to the range's units
        dim = "length"
        if target[0] != "point":
            seen = _dimension(target[1]) or _dimension(p.range[0]) or _dimension(p.range[1])
            dim = seen or "number"
        try:
            low, high = (_quantity(v, dim) for v in p.range)
        except (QuantityError, ValueError) as e:
            diags.append(diagnostic(path, smap, f"{where}.range", str(e)))
            continue
        if not low < high:
            diags.append(diagnostic(path, smap, f"{where}.range", "needs low < high"))
        if model.sampling.method == "grid" and p.steps is None:
            diags.append(diagnostic(path, smap, where, "a grid needs steps: N (>= 2)"))
        if model.sampling.method != "grid" and p.steps is not None:
            diags.append(
                diagnostic(path, smap, f"{where}.steps", "steps is for a grid; give points")
            )
        params.append(Parameter(name, p.path, low, high, dim, p.steps))
    return params


def _tolerance(
    t: ToleranceSpec, smap: dict[str, tuple[int, int]], path: str, diags: list[Diagnostic]
) -> Tolerance | None:
    """The manufacturing tolerances in SI (None, and a diagnostic, when they are wrong)."""
    tol = None
    try:
        tol = Tolerance(
            _quantity(t.lengths, "length"),
            _quantity(t.masses, "number"),
            _quantity(t.counterweight_positions, "length"),
            t.samples,
            t.seed,
        )
        if min(tol.lengths, tol.masses, tol.counterweight_positions) < 0:
            raise QuantityError("tolerances must be >= 0")
    except (QuantityError, ValueError) as e:
        diags.append(diagnostic(path, smap, "tolerance", str(e)))
    return tol


def default_tolerance() -> Tolerance:
    """The tolerances of `balance tolerance SPEC` without a study file (issue defaults)."""
    return study_from({"study_version": 1, "name": "default"}, {}, "<defaults>", "", {}).tolerance
