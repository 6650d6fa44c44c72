"""Physical quantities in specs: a string "<number> <unit>", or a bare 0.

    250 mm    164 deg    10 rev/s    600 rpm    0.0004 kg m^2    5 g    2 ms

A bare nonzero number in a dimensional field is an error with a hint naming two units
(`C: [300, 0]` used to be read as 300 m without a word): the unit is what a reader of the
spec cannot guess. Zero is zero in every unit and may stay bare. Dimensionless fields
(ratios, counts) take plain numbers.

The parser is a hand-written table lookup behind one strict regular expression: no
`eval`, no `sympify`, no unit-registry library (pint and friends). `balance compile`
must start in well under a second and importing a unit registry alone costs a large
part of that budget; the handful of units a linkage spec needs fits in the table below.

Every value is returned in SI: m, kg, kg m^2, rad, rad/s, s. Booleans, NaN and
infinities are rejected (also when YAML spells them `true`, `.nan`, `.inf`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Final, Literal

Dimension = Literal["length", "mass", "inertia", "angle", "angular_speed", "time"]

_TURN: Final = 2.0 * math.pi
_DEG: Final = math.pi / 180.0

# dimension -> unit spelling -> (multiplier, divisor) to SI: value_si = x * mul / div.
# Decimal sub-units divide by an exact integer so that "350 mm" is 0.35, not
# 0.35000000000000003. Spellings are matched after collapsing runs of blanks to one
# space, so "kg  m^2" is "kg m^2"; "*" also joins unit factors ("kg*m^2").
_SCALES: Final[dict[Dimension, dict[str, tuple[float, float]]]] = {
    "length": {
        "m": (1.0, 1.0),
        "dm": (1.0, 10.0),
        "cm": (1.0, 100.0),
        "mm": (1.0, 1e3),
        "um": (1.0, 1e6),
        "km": (1e3, 1.0),
    },
    "mass": {"kg": (1.0, 1.0), "g": (1.0, 1e3), "mg": (1.0, 1e6), "t": (1e3, 1.0)},
    "inertia": {
        "kg m^2": (1.0, 1.0),
        "kg m2": (1.0, 1.0),
        "kg cm^2": (1.0, 1e4),
        "kg cm2": (1.0, 1e4),
        "kg mm^2": (1.0, 1e6),
        "kg mm2": (1.0, 1e6),
        "g cm^2": (1.0, 1e7),
        "g cm2": (1.0, 1e7),
        "g mm^2": (1.0, 1e9),
        "g mm2": (1.0, 1e9),
    },
    "angle": {
        "rad": (1.0, 1.0),
        "mrad": (1.0, 1e3),
        "deg": (_DEG, 1.0),
        "rev": (_TURN, 1.0),
        "turn": (_TURN, 1.0),
    },
    "angular_speed": {
        "rad/s": (1.0, 1.0),
        "deg/s": (_DEG, 1.0),
        "rev/s": (_TURN, 1.0),
        "rps": (_TURN, 1.0),
        "rev/min": (_TURN, 60.0),
        "rpm": (_TURN, 60.0),
    },
    "time": {"s": (1.0, 1.0), "ms": (1.0, 1e3), "us": (1.0, 1e6), "min": (60.0, 1.0)},
}
# dimension -> unit spelling -> factor to SI
UNITS: Final[dict[Dimension, dict[str, float]]] = {
    dim: {u: mul / div for u, (mul, div) in table.items()} for dim, table in _SCALES.items()
}

# The second unit a bare-number hint suggests, besides the SI one.
_OTHER_UNIT: Final[dict[Dimension, str]] = {
    "length": "mm",
    "mass": "g",
    "inertia": "kg mm^2",
    "angle": "deg",
    "angular_speed": "rev/s",
    "time": "ms",
}

# Used in messages ("expected a length (e.g. 250 mm), got '3 kg'").
NOUNS: Final[dict[Dimension, str]] = {
    "length": "a length",
    "mass": "a mass",
    "inertia": "a moment of inertia",
    "angle": "an angle",
    "angular_speed": "an angular speed",
    "time": "a time",
}
EXAMPLES: Final[dict[Dimension, str]] = {
    "length": "250 mm",
    "mass": "0.5 kg",
    "inertia": "0.0004 kg m^2",
    "angle": "30 deg",
    "angular_speed": "10 rev/s",
    "time": "2 ms",
}
SI_UNITS: Final[dict[Dimension, str]] = {
    "length": "m",
    "mass": "kg",
    "inertia": "kg m^2",
    "angle": "rad",
    "angular_speed": "rad/s",
    "time": "s",
}

# A decimal number (optionally signed, optional exponent) then the unit. The unit is
# anything from the first letter on; it is looked up in the table, never interpreted.
NUMBER_PATTERN: Final = r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
_QUANTITY_RE: Final = re.compile(
    rf"[ \t]*(?P<number>{NUMBER_PATTERN})[ \t]*(?P<unit>[A-Za-z][A-Za-z0-9^/* \t]*?)[ \t]*"
)
_NUMBER_RE: Final = re.compile(rf"[ \t]*{NUMBER_PATTERN}[ \t]*")
_BLANKS_RE: Final = re.compile(r"[ \t]+")
_MAX_SHOWN: Final = 60


# True while reading numbers the compiler itself wrote in SI (design.json's spec.inputs,
# recompiled by `verify DIR`): there a bare number is SI by construction.
_SI_RECORD: ContextVar[bool] = ContextVar("si_record", default=False)


@contextmanager
def si_record() -> Iterator[None]:
    """Read bare numbers as SI: only for the compiler's own records (design.json)."""
    token = _SI_RECORD.set(True)
    try:
        yield
    finally:
        _SI_RECORD.reset(token)


class QuantityError(ValueError):
    """A value is not a valid quantity; the message is in the spec's wording."""


class BareNumber(QuantityError):
    """A nonzero number without a unit in a dimensional field: the loader reports it as a
    located warning and reads the number in SI."""


def show(value: object) -> str:
    """A value as the user wrote it, for messages: YAML spellings, strings quoted and
    escaped onto one line, long strings cut."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, int):
        text = str(value) if value.bit_length() < 200 else "a huge integer"
        return text
    if isinstance(value, str):
        cut = len(value) > _MAX_SHOWN
        return f"'{_escape(value[:_MAX_SHOWN] if cut else value)}'" + ("..." if cut else "")
    if isinstance(value, list | tuple):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


_ESCAPES: Final = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escape(text: str) -> str:
    """One printable line: control and other non-printable characters as escapes;
    backslashes stay as written (a user's `\\input{x}` reads as `\\input{x}`)."""
    out = []
    for ch in text:
        if ch.isprintable():
            out.append(ch)
        elif ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        else:
            out.append(f"\\x{ord(ch):02x}" if ord(ch) < 0x100 else f"\\u{ord(ch):04x}")
    return "".join(out)


def normalise_unit(unit: str) -> str:
    return _BLANKS_RE.sub(" ", unit.replace("*", " ")).strip()


def dimension_of(unit: str) -> Dimension | None:
    u = normalise_unit(unit)
    for dim, table in UNITS.items():
        if u in table:
            return dim
    return None


def expected(dimension: Dimension) -> str:
    return f"expected {NOUNS[dimension]} (e.g. {EXAMPLES[dimension]})"


def parse_quantity(value: object, dimension: Dimension) -> float:
    """`value` ("<number> <unit>", or a bare 0) -> float in SI, or QuantityError."""
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise QuantityError(f"{expected(dimension)}, got {show(value)}")
    if isinstance(value, str):
        m = _QUANTITY_RE.fullmatch(value)
        if m is None:
            hint = " (a number in a string needs a unit)" if _NUMBER_RE.fullmatch(value) else ""
            raise QuantityError(f"{expected(dimension)}, got {show(value)}{hint}")
        unit = normalise_unit(m["unit"])
        table = UNITS[dimension]
        if unit not in table:
            if dimension_of(unit) is not None:  # a unit, of another dimension
                raise QuantityError(f"{expected(dimension)}, got {show(value)}")
            raise QuantityError(
                f"unknown unit {unit!r} in {show(value)} "
                f"({dimension.replace('_', ' ')} units: {', '.join(table)})"
            )
        mul, div = _SCALES[dimension][unit]
        result = float(m["number"]) * mul / div
    else:
        try:
            result = float(value)
        except OverflowError:
            result = math.inf
        if result != 0 and math.isfinite(result) and not _SI_RECORD.get():
            text = show(value)
            raise BareNumber(
                f"{text} has no unit, read as {text} {SI_UNITS[dimension]} (SI): write "
                f"'{text} {SI_UNITS[dimension]}', or e.g. '{text} {_OTHER_UNIT[dimension]}' "
                "if that was meant"
            )
    if not math.isfinite(result):
        raise QuantityError(f"must be a finite number, got {show(value)}")
    return result


def parse_number(value: object) -> float:
    """A plain dimensionless number (no unit), finite, not a boolean."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise QuantityError(f"expected a number, got {show(value)}")
    try:
        result = float(value)
    except OverflowError:
        result = math.inf
    if not math.isfinite(result):
        raise QuantityError(f"must be a finite number, got {show(value)}")
    return result


def quantity_pattern(dimension: Dimension, signed: bool = True) -> str:
    """An ECMA-262 regular expression for the string form (for the JSON schema)."""
    units = sorted(UNITS[dimension], key=lambda u: (-len(u), u))
    alternatives = "|".join(re.escape(u).replace("\\ ", r"[ \t*]+") for u in units)
    number = NUMBER_PATTERN if signed else NUMBER_PATTERN.replace("[+-]?", r"\+?", 1)
    return rf"^[ \t]*{number}[ \t]*(?:{alternatives})[ \t]*$"
