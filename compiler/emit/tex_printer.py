"""sympy's LaTeX printer with the derivation's notation (symbols by their table entry,
any other name escaped), and the breaking of long displayed equations at whole terms."""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from typing import Any, NamedTuple

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.latex import LatexPrinter

from compiler.emit.arm_numbers import tidy
from compiler.emit.escape import latex_escape
from compiler.emit.tex import Tex, math_number, math_unit
from compiler.emit.tex_prose import IDENTIFIER, identifier
from compiler.ir.derivation import Equation, SymbolInfo

_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


class DerivationPrinter(LatexPrinter):
    """sympy's LaTeX printer with the derivation's own notation: a symbol (or an undefined
    function of time) whose name is in the symbol table prints as its `SymbolInfo.latex`;
    any other name is escaped, so no symbol name can inject LaTeX."""

    def __init__(self, symbols: Iterable[SymbolInfo], settings: Mapping[str, Any] | None = None):
        super().__init__(dict(settings or {}))
        self._names = {s.symbol.name: s.latex for s in symbols}

    def _print_Symbol(self, expr: sp.Symbol, style: str = "plain") -> str:
        tex = self._names.get(expr.name)
        if tex is not None:
            return tex
        if IDENTIFIER.fullmatch(expr.name) and ("'" in expr.name or expr.name[:4] == "ksq_"):
            return identifier(expr.name)  # C'_rocker, ksq_coupler: the prose notation
        if _IDENTIFIER.fullmatch(expr.name):
            return str(super()._print_Symbol(expr, style=style))
        return rf"\text{{{latex_escape(expr.name)}}}"

    def _print_Function(self, expr: sp.Function, exp: Any = None) -> str:
        if not isinstance(expr, AppliedUndef):
            return str(super()._print_Function(expr, exp))
        name = expr.func.__name__
        head = self._names.get(name) or rf"\operatorname{{{latex_escape(name)}}}"
        args = ", ".join(str(self._print(a)) for a in expr.args)
        tex = rf"{head}\left({args}\right)"
        return rf"{tex}^{{{exp}}}" if exp is not None else tex

    def equation(self, eq: Equation, suffix: str = "") -> Tex:
        """`lhs = rhs` followed by `suffix` (LaTeX), for an equation environment.

        An equation too wide for the line becomes a `split` (amsmath) aligned at the equals
        sign, broken after whole terms of the right-hand side: of a sum, or of the numerator
        of a fraction (printed as 1/den times the bracketed sum). A long left-hand side gets
        a line of its own. The paper's label, when there is one, ends the last line."""
        if eq.label:
            suffix += rf"\qquad\text{{(paper {latex_escape(eq.label)})}}"
        lhs = str(self.doprint(eq.lhs))
        one_line = f"{lhs} = {self.doprint(eq.rhs)}"
        if _width(one_line + suffix) <= LINE_WIDTH:
            return Tex(one_line + suffix)
        pieces = self._rhs_pieces(eq.rhs)
        own_line = _width(lhs) > LINE_WIDTH * 2 // 5
        if len(pieces) == 1 and not own_line:
            return Tex(one_line + suffix)  # nothing to break at
        lines: list[list[str]] = [[]]
        used = 2 if own_line else _width(lhs) + 2
        for piece in pieces:
            w = _width(piece)
            if lines[-1] and used + w > LINE_WIDTH:
                lines.append([])
                used = CONTINUATION_INDENT
            lines[-1].append(piece)
            used += w
        rows = (
            [f"&{lhs}", "&= " + " ".join(lines[0])]
            if own_line
            else [f"{lhs} &= " + " ".join(lines[0])]
        )
        rows += [r"&\quad{} " + " ".join(line) for line in lines[1:]]
        body = " \\\\\n".join(rows) + suffix
        return Tex("\\begin{split}\n" + body + "\n\\end{split}")

    def evaluated(self, eq: Equation, value: float, unit: str, table: float | None = None) -> Tex:
        """`lhs = rhs = value unit`; `table`, a symbol table's value that disagrees, beside."""
        u = math_unit(unit) if unit else None
        quantity = math_number(value) + (rf"\ {u}" if u else "")
        if table is not None:
            quantity += rf"\quad\text{{(symbol table: }}{math_number(table)}\text{{)}}"
        return self.equation(eq, f" = {quantity}")

    def _rhs_pieces(self, expr: sp.Basic) -> list[str]:
        if isinstance(expr, sp.Add):
            return self._sum_pieces(expr)
        if isinstance(expr, sp.Expr):
            num, den = sp.fraction(expr)
            sign = ""
            if num.could_extract_minus_sign():
                sign, num = "-", -num
            if den != 1 and isinstance(num, sp.Add):
                pieces = self._sum_pieces(num)
                pieces[0] = rf"{sign}\frac{{1}}{{{self._print(den)}}}\Bigl(" + pieces[0]
                pieces[-1] += r"\Bigr)"
                return pieces
        return [str(self._print(expr))]

    def _sum_pieces(self, expr: sp.Add) -> list[str]:
        """The terms of a sum as `_print_Add` prints them, each with its sign."""
        pieces = []
        for i, term in enumerate(self._as_ordered_terms(expr, order=None)):
            sign = ""
            if i > 0:
                sign = "+ "
                if term.could_extract_minus_sign():
                    sign, term = "- ", -term
            tex = str(self._print(term))
            if self._needs_add_brackets(term):
                tex = rf"\left({tex}\right)"
            pieces.append(sign + tex)
        return pieces


# Width of a display line, in glyphs of `_width` (about 80 at 11 pt on A4 with these
# margins; `_width` overestimates fractions and indices, so this errs towards breaking).
LINE_WIDTH = 95
CONTINUATION_INDENT = 8
_STRUCTURE = re.compile(r"\\(?:left|right|mathrm|mathbf|mathit|operatorname|text|frac|dfrac)\b")
_COMMAND = re.compile(r"\\[A-Za-z]+")


def _width(tex: str) -> int:
    """Rough printed width of math source: commands that only structure count nothing,
    other commands (\\theta, \\sin) one glyph, braces and index markers nothing."""
    s = _COMMAND.sub("x", _STRUCTURE.sub("", tex))
    return sum(1 for ch in s if ch not in "{}^_ ")


class Display(NamedTuple):
    """One displayed equation of an arm's derivation: `body` goes in an aligned block
    (rows `lhs &= ...` and `&\\quad + ...`) or, when not `aligned`, a one-line display."""

    body: Tex
    aligned: bool = True


_ARM_LINE = 56  # printed characters (estimated) of one line of a long sum


class AlignedPrinter(LatexPrinter):
    """sympy's LaTeX printer for a serial arm's derivation: symbols by the LaTeX names
    the arm's model gives them, terms in lexicographic order, approximate numbers tidied
    (compiler/emit/arm_numbers.py); a long equation broken into the rows of an aligned
    block, a long quotient as lhs = N / D with N and D each written out."""

    def __init__(self, names: Mapping[sp.Symbol, str]):
        super().__init__({"symbol_names": dict(names), "order": "lex"})

    def tex(self, e: sp.Basic) -> Tex:
        return Tex(self.doprint(tidy(e)))

    @staticmethod
    def indexed(base: str, index: int | str) -> Tex:
        """`base` (LaTeX: k, g, D') with a subscript: digits, or a name set upright."""
        sub = str(index)
        if not sub.isdigit():
            sub = rf"\mathrm{{{latex_escape(sub)}}}"
        return Tex(f"{base}_{{{sub}}}")

    def displays(self, lhs: sp.Basic | Tex, e: sp.Expr) -> list[Display]:
        """`lhs = e` as one or more displays, no line longer than about _ARM_LINE glyphs;
        `lhs` a symbol (printed by its name) or LaTeX."""
        lhs = lhs if isinstance(lhs, Tex) else self.tex(lhs)
        e = tidy(e)
        if _glyphs(self.tex(e)) <= _ARM_LINE:
            return [Display(Tex(f"{lhs} &= {self.tex(e)}"))]
        if e.has(sp.Float):  # approximate: written out term by term, no common denominator
            return [self._sum(lhs, sp.expand(e), "")]
        num, den = sp.fraction(sp.together(e))
        if den != 1 and _glyphs(self.tex(den)) > _ARM_LINE // 3:
            return [
                Display(Tex(f"{lhs} = N / D"), aligned=False),
                self._sum(Tex("N"), sp.expand(num), ""),
                self._sum(Tex("D"), sp.expand(den), ""),
            ]
        return [self._sum(lhs, sp.expand(num), "" if den == 1 else self.tex(den))]

    def _sum(self, lhs: Tex, num: sp.Expr, den: str) -> Display:
        """lhs = (1/den) (t1 + t2 + ...), about _ARM_LINE printed characters per row."""
        pre = f"\\frac{{1}}{{{den}}}\\bigl(" if den else ""
        post = "\\bigr)" if den else ""
        lines: list[str] = []
        line = ""
        used = _glyphs(lhs) + _glyphs(pre)
        for t in sp.Add.make_args(num):
            tt = self.tex(t)
            if line and used + _glyphs(line) + _glyphs(tt) > _ARM_LINE:
                lines.append(line)
                line, used = "", 0
            line = tt if not line else (f"{line} {tt}" if tt.startswith("-") else f"{line} + {tt}")
        lines.append(line)
        body = lines[0] + "".join(
            f" \\\\\n&\\quad {ln}" if ln.startswith("-") else f" \\\\\n&\\quad + {ln}"
            for ln in lines[1:]
        )
        return Display(Tex(f"{lhs} &= {pre}{body}{post}"))


def _glyphs(tex: str) -> int:
    """Printed characters of a LaTeX math string, roughly (the arm's measure): commands
    that print nothing, braces, and sub-/superscript markers dropped."""
    return len(re.sub(r"\\left|\\right|\\quad|[{}\\_^ ]", "", tex))
