"""Prose with mathematics for derivation.tex: the passes write their texts (step texts,
meanings, notes) as plain text with formulas between backticks, in ASCII notation
(`k4^2 = (-I3 - r4^2 + r4 l4)/m4`); here the text is escaped and each formula typeset as
inline mathematics by a small fixed grammar: identifiers with indices (k4 -> k_4, r_cw3 ->
r_{cw3}, l3' -> l_3'), Greek names, powers (^, **), products (*), sqrt(...), |...|, the
common functions. Nothing in a formula reaches LaTeX unescaped: a character outside the
grammar is escaped as text inside the formula."""

from __future__ import annotations

import re

from compiler.emit.escape import latex_escape, latex_paragraph

GREEK = frozenset(
    "alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi pi rho sigma "
    "tau upsilon phi chi psi omega Gamma Delta Theta Lambda Xi Pi Sigma Phi Psi Omega "
    "varphi vartheta".split()
)
FUNCTIONS = {
    "sin": r"\sin",
    "cos": r"\cos",
    "tan": r"\tan",
    "atan2": r"\operatorname{atan2}",
    "exp": r"\exp",
    "log": r"\log",
    "max": r"\max",
    "min": r"\min",
    "sum": r"\sum",
    "Im": r"\operatorname{Im}",
    "Re": r"\operatorname{Re}",
    "conj": r"\operatorname{conj}",
    "Rz": r"\mathrm{R}_z",
    "Rx": r"\mathrm{R}_x",
    "Tz": r"\mathrm{T}_z",
    "Tx": r"\mathrm{T}_x",
}
UNITS = frozenset({"kg", "m", "N", "s", "rad", "deg", "Nm"})

IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9]*'*(?:_[A-Za-z0-9]+)*'*")
_TOKEN = re.compile(
    r"(?P<num>\d+(?:\.\d+)?(?:e-?\d+)?)"
    r"|(?P<id>[A-Za-z][A-Za-z0-9]*'*(?:_[A-Za-z0-9]+)*'*)"
    r"|(?P<op>\*\*|<=|>=|!=|->|[-+*/=<>(),;:^|.'\[\]])"
    r"|(?P<space>\s+)"
    r"|(?P<other>.)"
)


def _index(part: str) -> str:
    return part if len(part) == 1 or part.isdigit() else rf"\mathrm{{{part}}}"


def identifier(name: str) -> str:
    """k4 -> k_{4}, r_cw3 -> r_{\\mathrm{cw3}}, omega_k -> \\omega_{k}, l3' -> l'_{3},
    ksq_b -> k_b^2 (a squared radius of gyration)."""
    primes = name.count("'")
    name = name.replace("'", "")
    base, *subs = name.split("_")
    squared = base == "ksq"  # the passes' name of a squared radius of gyration
    if squared:
        base = "k"
    m = re.fullmatch(r"([A-Za-z]+?)(\d+)", base)
    if m and m.group(1) not in GREEK and (len(m.group(1)) == 1 or m.group(1) in GREEK):
        base, subs = m.group(1), [m.group(2), *subs]
    elif m and m.group(1) in GREEK:
        base, subs = m.group(1), [m.group(2), *subs]
    if base in GREEK:
        head = "\\" + base
    elif len(base) == 1:
        head = base
    else:
        head = rf"\mathit{{{base}}}"
    head += "'" * primes
    tex = head + (("_{" + ",".join(_index(s) for s in subs) + "}") if subs else "")
    if squared:
        tex += "^{2}"
    return "{" + tex + "}" if primes or squared else tex  # braced: a power may follow


def formula(text: str) -> str:
    """An ASCII formula as math-mode LaTeX (without the dollars)."""
    tokens = [(m.lastgroup or "other", m.group()) for m in _TOKEN.finditer(text)]
    out, _ = _sequence(tokens, 0, stop=None)
    return out.strip()


def _sequence(tokens: list[tuple[str, str]], i: int, stop: str | None) -> tuple[str, int]:
    out: list[str] = []
    bars = 0
    prev = ""
    while i < len(tokens):
        kind, tok = tokens[i]
        if stop is not None and kind == "op" and tok == stop:
            return "".join(out), i + 1
        if kind == "op" and tok in ("^", "**"):
            atom, i = _atom(tokens, i + 1)
            out.append("^{" + atom + "}")
            prev = "unit" if prev == "unit" else "atom"
            continue
        if kind == "id" and tok == "sqrt" and _peek(tokens, i + 1) == "(":
            inner, i = _sequence(tokens, i + 2, ")")
            out.append(r"\sqrt{" + inner + "}")
            prev = "atom"
            continue
        if kind == "op" and tok == "(":
            inner, i = _sequence(tokens, i + 1, ")")
            out.append("(" + inner + ")")
            prev = "atom"
            continue
        if kind == "op" and tok == "|":
            out.append(r"\lvert " if bars % 2 == 0 else r"\rvert ")
            bars += 1
        elif kind == "op" and tok == "*":
            out.append(r"\,")
        elif kind == "op" and tok in ("<=", ">=", "!=", "->"):
            out.append({"<=": r"\le ", ">=": r"\ge ", "!=": r"\ne ", "->": r"\to "}[tok])
        elif kind == "op" and tok in "<>":
            out.append(tok)
        elif kind == "op":
            out.append({"[": r"\lbrack ", "]": r"\rbrack "}.get(tok, tok))
        elif kind == "num":
            out.append(_number(tok))
        elif kind == "id":
            base, _, sub = tok.partition("_")
            if tok == "deg" and prev == "num":
                out.append(r"^{\circ}")
                prev = "unit"
                i += 1
                continue
            if tok in UNITS and prev in ("num", "unit"):
                out.append(r"\," + rf"\mathrm{{{tok}}}")
                prev = "unit"
                i += 1
                continue
            if base in FUNCTIONS:
                out.append(FUNCTIONS[base] + (f"_{{{_index(sub)}}}" if sub else "") + " ")
            else:
                out.append(identifier(tok) + " ")
        elif kind == "space":
            out.append(" ")
            i += 1
            continue  # a space keeps the previous token's kind (a unit after a number)
        else:
            out.append(rf"\text{{{latex_escape(tok)}}}")
        prev = kind
        i += 1
    return "".join(out), i


def _number(tok: str) -> str:
    if "e" in tok:
        mant, exp = tok.split("e")
        return rf"{mant}\times 10^{{{exp}}}"
    return tok


def _peek(tokens: list[tuple[str, str]], i: int) -> str:
    while i < len(tokens) and tokens[i][0] == "space":
        i += 1
    return tokens[i][1] if i < len(tokens) else ""


def _atom(tokens: list[tuple[str, str]], i: int) -> tuple[str, int]:
    """The exponent after ^: a number, an identifier, a signed one or a bracketed group."""
    sign = ""
    if i < len(tokens) and tokens[i] == ("op", "-"):
        sign, i = "-", i + 1
    if i >= len(tokens):
        return sign, i
    kind, tok = tokens[i]
    if kind == "op" and tok == "(":
        inner, j = _sequence(tokens, i + 1, ")")
        return sign + inner, j
    if kind == "num":
        return sign + tok, i + 1
    if kind == "id":
        return sign + (tok if len(tok) == 1 else identifier(tok)), i + 1
    return sign, i


_FORMULA = re.compile(r"`([^`]*)`")


def prose(text: str, wrap: bool = True) -> str:
    """Plain text with `formulas` as LaTeX text: the text escaped (wrapped in lines for
    TeX's buffer unless `wrap` is False), each formula inline mathematics."""
    parts = _FORMULA.split(text)
    out = []
    for k, part in enumerate(parts):
        if k % 2:
            out.append("$" + formula(part) + "$")
        else:
            out.append(latex_paragraph(part) if wrap else latex_escape(part))
            if part[:1].isspace() and out[-1][:1] != " ":
                out[-1] = " " + out[-1]
            if part[-1:].isspace() and out[-1][-1:] != " ":
                out[-1] = out[-1] + " "
    return "".join(out)


def plain(text: str) -> str:
    """The text with the formulas' backticks removed: for design.json and the terminal."""
    return text.replace("`", "")
