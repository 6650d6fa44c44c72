"""The text of a LaTeX document outside mathematics, drawings and commands' own names: what
the reader reads as prose, where ASCII mathematics (k4^2, kg m^2, sqrt(, a*b) must not be."""

from __future__ import annotations

import re

_MATH_ENVS = "equation|align|split|gather|multline|tikzpicture|axis"
_ENV = re.compile(rf"\\begin\{{({_MATH_ENVS})\*?\}}.*?\\end\{{\1\*?\}}", re.S)
_DISPLAY = re.compile(r"\\\[.*?\\\]|\\\(.*?\\\)", re.S)
_INLINE = re.compile(r"(?<!\\)\$(?:\\\$|[^$])*?(?<!\\)\$", re.S)
_COMMENT = re.compile(r"(?<!\\)%.*")
_STARRED = re.compile(r"\\[A-Za-z]+\*|\\\\\*|\\begin\{[A-Za-z]+\*\}|\\end\{[A-Za-z]+\*\}")
_OPTIONS = re.compile(r"\{@\{\}[^\n]*?@\{\}\}")  # column specs such as {@{}l *{2}{X}@{}}

PATTERNS = {
    "caret outside math": re.compile(r"\^|\\textasciicircum"),
    "kg m^2 as text": re.compile(r"kg\s*m\s*(\^|\\textasciicircum|2)"),
    "sqrt( as text": re.compile(r"sqrt\("),
    "* as text": re.compile(r"\*|\\textasteriskcentered"),
}


def prose(tex: str) -> str:
    body = tex.split(r"\begin{document}", 1)[-1]
    body = _COMMENT.sub("", body)
    body = _ENV.sub(" ", body)
    body = _DISPLAY.sub(" ", body)
    body = _INLINE.sub(" ", body)
    body = _STARRED.sub(" ", body)
    return _OPTIONS.sub(" ", body)


def ascii_math(tex: str) -> list[tuple[str, str]]:
    """(pattern name, the line around it) for every ASCII-mathematics pattern in prose."""
    out = []
    for line in prose(tex).splitlines():
        for name, pat in PATTERNS.items():
            if pat.search(line):
                out.append((name, line.strip()[:160]))
    return out
