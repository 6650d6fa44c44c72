"""Target escaping: every value reaches XML, LaTeX and Python through one of these.

Spec names are already ASCII identifiers (the loader rejects anything else), but the
emitters do not rely on it: each target escapes what it is given.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import escape as _xml_escape

# LaTeX text and symbol names are made where the IR names its symbols (passes may not
# import the emitters); re-exported here for the emitters
from compiler.ir.texnames import latex_escape as latex_escape
from compiler.ir.texnames import latex_symbol as latex_symbol


def xml_escape(text: str) -> str:
    """Text or attribute value -> XML, quotes included; control characters rejected."""
    for ch in text:
        if ord(ch) < 32 and ch not in "\t\n\r":
            raise ValueError(f"control character {ord(ch):#x} cannot appear in XML")
    return _xml_escape(text, {'"': "&quot;", "'": "&apos;"})


def py_literal(value: object) -> str:
    """A Python literal for a str, int, float, bool, None or tuple/list of those."""
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"non-finite number {value!r} cannot be emitted")
        return repr(value)
    if isinstance(value, str | int | bool) or value is None:
        return repr(value)
    if isinstance(value, tuple | list):
        inner = ", ".join(py_literal(v) for v in value)
        if isinstance(value, tuple):
            return f"({inner},)" if len(value) == 1 else f"({inner})"
        return f"[{inner}]"
    raise TypeError(f"cannot emit {type(value).__name__} as a Python literal")


def fmt_position(value: float) -> str:
    """A coordinate in metres: 12 significant digits, and at least down to 1e-12 m (a
    mechanism far from the origin keeps the precision of one near it; 17 digits at most)."""
    if not math.isfinite(value) or abs(value) < 1.0:
        return fmt(value)
    return fmt(value, min(17, 13 + int(math.floor(math.log10(abs(value))))))


def fmt(value: float, digits: int = 12) -> str:
    """Deterministic, round-trippable-enough decimal for XML/LaTeX numbers: `digits`
    significant digits, no '-0', plain notation where it is short."""
    if not math.isfinite(value):
        raise ValueError(f"non-finite number {value!r} cannot be emitted")
    if value == 0:
        return "0"
    s = f"{value:.{digits}g}"
    if "e" in s:
        mant, exp = s.split("e")
        if "." in mant:
            mant = mant.rstrip("0").rstrip(".")
        return f"{mant}e{int(exp)}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s
