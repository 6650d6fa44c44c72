"""Exact and approximate numbers in an arm's printed expressions.

An arm with exact geometry (lengths in mm, angles of 0 and 90 deg) has conditions and
results with short rationals, printed as they are. Irrational geometry (a DH theta of 30
deg) is carried by rationals that approximate cos and sin; their common fractions have
integers of 50 digits or more. Those expressions are printed expanded, term by term, with
floats of a few significant digits.
"""

from __future__ import annotations

import sympy as sp

LONG = 10**9  # an integer this long in an expression or its common fraction: approximate
SHORT = 10**6  # in an approximate expression, rationals this long become floats


def _long(e: sp.Expr) -> bool:
    return any(max(abs(r.p), r.q) >= LONG for r in e.atoms(sp.Rational))


def tidy(e: sp.Expr, digits: int = 6) -> sp.Expr:
    """`e` as printed: unchanged when exact and short; else expanded with its long
    rationals as floats of `digits` significant digits."""
    e = sp.sympify(e)
    num, den = sp.fraction(sp.together(e))
    if not (_long(e) or _long(num) or _long(den)):
        return e
    e = sp.expand(e)
    return e.xreplace(
        {r: sp.Float(r, digits) for r in e.atoms(sp.Rational) if max(abs(r.p), r.q) >= SHORT}
    )
