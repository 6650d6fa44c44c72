"""LaTeX for names: escaped text and math-mode symbols with a subscript. The IR's symbol
table (compiler/ir/derivation.py) carries them, so the passes that name symbols make them
here; the emitters use the same functions (compiler/emit/escape.py)."""

from __future__ import annotations

_LATEX_SPECIAL = {
    "\\": r"\textbackslash{}",
    "{": r"\{",
    "}": r"\}",
    "$": r"\$",
    "&": r"\&",
    "#": r"\#",
    "^": r"\textasciicircum{}",
    "_": r"\_",
    "~": r"\textasciitilde{}",
    "%": r"\%",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
    "|": r"\textbar{}",
}


def latex_escape(text: str) -> str:
    """Plain text -> LaTeX text. Control characters and non-ASCII become '?'; newlines
    become spaces, so no value can end a command or start a new paragraph."""
    out = []
    for ch in text:
        if ch in _LATEX_SPECIAL:
            out.append(_LATEX_SPECIAL[ch])
        elif ch in "\r\n\t":
            out.append(" ")
        elif not (32 <= ord(ch) < 127):
            out.append("?")
        else:
            out.append(ch)
    return "".join(out)


def latex_symbol(base: str, subscript: str = "") -> str:
    r"""Math-mode symbol `base_{\mathrm{subscript}}` with the subscript escaped."""
    if not subscript:
        return base
    return f"{base}_{{\\mathrm{{{latex_escape(subscript)}}}}}"
