"""Numeric substitution into sympy expressions."""

from __future__ import annotations

import sympy as sp


def floats(values: dict[sp.Symbol, float]) -> dict[sp.Symbol, sp.Expr]:
    """Numeric substitution map for `xreplace` (much faster than `subs` here)."""
    return {k: sp.Float(v) for k, v in values.items()}
