"""Typeset values for derivation.tex: the `Tex` marker for LaTeX this project produced
itself (printed verbatim), numbers and SI units in math mode."""

from __future__ import annotations

import math
import re

from compiler.emit.escape import fmt, latex_escape

DIGITS = 6  # significant digits of the numbers a reader reads (design.json keeps 12)


class Tex(str):
    """LaTeX source produced by this module: printed verbatim by the template."""


def math_number(value: float, digits: int = DIGITS) -> str:
    """`fmt` digits as math-mode source, scientific notation as a \\times 10^{e}."""
    s = fmt(value, digits)
    if "e" not in s:
        return s
    mant, exp = s.split("e")
    if mant in ("1", "-1"):
        return f"{mant[:-1]}10^{{{exp}}}"
    return f"{mant}\\times 10^{{{exp}}}"


def number(value: float, digits: int = DIGITS) -> Tex:
    """A number for text mode (in $...$)."""
    return Tex(f"${math_number(value, digits)}$")


def vector(p: tuple[float, float], digits: int = DIGITS) -> Tex:
    """A planar vector; a component below 1e-12 of the vector's length is round-off (the
    sine of a direction of 180 degrees, say) and printed as 0."""
    floor = 1e-12 * math.hypot(p[0], p[1])
    x, y = (0.0 if abs(c) <= floor else c for c in p)
    return Tex(f"$({math_number(x, digits)},\\ {math_number(y, digits)})$")


def degrees(deg: float) -> Tex:
    """An angle in degrees for text mode, normalised to one turn."""
    return Tex(f"${math_number(turn_degrees(deg))}^\\circ$")


def metres(value: float) -> Tex:
    """A length for text mode, with its unit."""
    return Tex(f"${math_number(value)}$~$\\mathrm{{m}}$")


def below(bound: float, relative: bool = False) -> Tex:
    """An upper bound for a value at round-off (`relative`: of the original's peak)."""
    return Tex(f"$<{math_number(bound)}$" + ("\\,rel." if relative else ""))


def turn_degrees(deg: float) -> float:
    """An angle in degrees normalised to one turn, [0, 360) (round-off next to a whole
    turn printed as 0)."""
    x = deg % 360.0
    return 0.0 if math.isclose(x, 360.0, abs_tol=1e-9) or abs(x) < 1e-9 else x


def turn_value(value: float, unit_text: str) -> float:
    """`value` in `unit_text` normalised to one turn when it is an angle (deg: [0, 360),
    rad: [0, 2 pi)); any other value unchanged."""
    if unit_text == "deg":
        return turn_degrees(value)
    if unit_text == "rad":
        return math.radians(turn_degrees(math.degrees(value)))
    return value


_UNIT_TOKEN = re.compile(r"([A-Za-z]+)(?:\^(-?[0-9]+))?")


def math_unit(text: str) -> str | None:
    """SI unit in the derivation's plain notation ("kg m^2", "rad/s", "N m") as upright
    math source; None for an empty unit or one outside that grammar."""
    out = []
    for i, group in enumerate(text.split("/")):
        tokens = group.split()
        if not tokens:
            return None
        parts = []
        for tok in tokens:
            m = _UNIT_TOKEN.fullmatch(tok)
            if m is None:
                return None
            parts.append(m.group(1) + (f"^{{{m.group(2)}}}" if m.group(2) else ""))
        out.append(("/" if i else "") + r"\,".join(parts))
    return "\\mathrm{" + "".join(out) + "}"


def unit(text: str) -> Tex:
    """A unit for text mode; one outside the grammar of `math_unit` is escaped text."""
    if not text:
        return Tex("")
    m = math_unit(text)
    return Tex(f"${m}$") if m is not None else Tex(latex_escape(text))


# ---- expressions ----------------------------------------------------------------------
