"""The record a synthesis pass keeps of its derivation, for the LaTeX and JSON emitters.

Expressions are sympy objects built from typed IR values (never parsed from spec text).
Symbols are named by `SymbolInfo.name` (an ASCII identifier); emitters map them to their
own notation (LaTeX: `SymbolInfo.latex`, already escaped by the pass through
`compiler.ir.texnames.latex_symbol`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy as sp

from compiler.ir.claims import Claim


@dataclass(frozen=True)
class SymbolInfo:
    symbol: sp.Symbol
    latex: str  # LaTeX math for the symbol, e.g. m_{\mathrm{crank}}
    meaning: str  # plain prose (emitters escape it)
    value: float | None  # numeric value in SI, None if symbolic only
    unit: str  # SI unit as plain text: "kg", "m", "kg m^2", "rad", "" for none


@dataclass(frozen=True)
class Equation:
    lhs: sp.Basic
    rhs: sp.Basic
    label: str = ""  # e.g. "eq. (23)" cross-reference to the paper, plain text


@dataclass(frozen=True)
class Step:
    """Texts here (and the meanings, notes and printed/derived forms below) are plain prose
    with formulas between backticks in ASCII notation, `k4^2 = (-I3 - r4^2 + r4 l4)/m4`:
    the LaTeX emitter typesets each formula (compiler/emit/tex_prose.py), design.json
    keeps the text without the backticks."""

    title: str  # plain prose
    text: str  # plain prose, formulas between backticks
    equations: tuple[Equation, ...] = ()


@dataclass(frozen=True)
class PaperComparison:
    """One place where the derived result is compared with a printed equation."""

    reference: str  # "eq. (24)"
    printed: str  # what the paper prints, plain text
    derived: str  # what the derivation gives, plain text
    agrees: bool
    note: str = ""


@dataclass(frozen=True)
class DesignValue:
    name: str  # identifier-like key, e.g. "counterweight.crank.mass"
    value: float
    unit: str
    meaning: str
    paper: float | None = None  # the paper's printed value, where there is one

    @property
    def relative_difference(self) -> float | None:
        """(value - paper) / |paper|; None without a paper value; inf where the paper's
        value is 0 (or so small that the quotient overflows) and the value is not."""
        if self.paper is None:
            return None
        if self.value == self.paper:
            return 0.0
        if self.paper == 0:
            return math.inf
        d = (self.value - self.paper) / abs(self.paper)
        return d if math.isfinite(d) else math.inf


@dataclass(frozen=True)
class SolutionFigures:
    """One complete solution of a mechanism, for a side-by-side comparison (the original,
    unbalanced, is a row too). Peaks are over one input turn at the spec's constant speed."""

    label: str  # plain text, e.g. "counter-rotations"
    strategy: str
    added_mass: float  # kg: counterweights, added links, discs
    added_inertia: float  # kg m^2: own inertias of the added parts (about their centres)
    gear_pairs: int
    peak_input_torque: float  # N m
    peak_joint_reaction: float  # N, the largest joint force
    peak_reaction_joint: str  # where it occurs
    note: str = ""  # plain text


@dataclass(frozen=True)
class Derivation:
    strategy: str
    summary: str
    symbols: tuple[SymbolInfo, ...]
    steps: tuple[Step, ...]
    results: tuple[DesignValue, ...]
    comparisons: tuple[PaperComparison, ...] = ()
    # what the design claims (set by the pipeline from the strategy registry)
    claims: tuple[Claim, ...] = ()
    # complete solutions of the same mechanism side by side (strategy counter-rotations)
    solutions: tuple[SolutionFigures, ...] = ()
