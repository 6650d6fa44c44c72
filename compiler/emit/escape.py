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

TEX_LINE = 78  # characters per line of wrapped text (TeX reads a line into a fixed buffer)


def latex_paragraph(text: str, width: int = TEX_LINE) -> str:
    """Plain text -> LaTeX text in lines of about `width` characters: `latex_escape`d, white
    space collapsed (no empty line, so no paragraph break), broken at spaces, and a word
    longer than a line broken between escaped characters with `%` (TeX joins the lines
    without a space). Any length of text stays far inside TeX's line buffer."""
    lines: list[str] = []
    line = ""
    for word in text.split():
        toks = [latex_escape(ch) for ch in word]
        if line and len(line) + 1 + sum(map(len, toks)) <= width:
            line += " " + "".join(toks)
            continue
        if line:
            lines.append(line)
            line = ""
        for tok in toks:  # the word starts a line; broken if longer than one
            if line and len(line) + len(tok) > width:
                lines.append(line + "%")
                line = ""
            line += tok
    if line:
        lines.append(line)
    return "\n".join(lines)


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


def fmt_exact(value: float) -> str:
    """A number of a model file: the shortest decimal that reads back to the same double
    (repr, at most 17 significant digits), no '-0', exponent without padding. The file's
    numbers are then the compiler's numbers: a check that reads only the file (closing the
    loops itself) reaches the compiler's ratios. Rounding to 12 digits moved the points of
    an Assur design near its singular band by ~1e-12 m, which the loop closure there
    amplified to a shaking moment ratio of 1.5e-9 (3e-12 from the compiler's states)."""
    if not math.isfinite(value):
        raise ValueError(f"non-finite number {value!r} cannot be emitted")
    if value == 0:
        return "0"
    s = repr(float(value))
    if "e" in s:
        mant, exp = s.split("e")
        if mant.endswith(".0"):
            mant = mant[:-2]
        return f"{mant}e{int(exp)}"
    return s[:-2] if s.endswith(".0") else s


def fmt_position(value: float) -> str:
    """A coordinate in metres in a model file: exact (`fmt_exact`), so its resolution is
    that of the double wherever the mechanism sits."""
    return fmt_exact(value)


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
