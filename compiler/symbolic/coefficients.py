"""Coefficients of the spatial back end's polynomials, by kinematic monomial.

A decoupling condition says that an entry of M' = C^T M C (or of g) does not depend on the
configuration: every coefficient of a monomial in cos q, sin q (revolute) and q
(prismatic) other than the constant one must vanish. The polynomials of
`compiler.symbolic.trigpoly` are canonical (sin^2 -> 1 - cos^2), so these coefficients are
unique and can be read off term by term, without simplifying whole expressions; each is a
small polynomial in the design symbols. Disc axle angles are kept as coordinates of their
own: a condition that holds for every disc angle holds along any gear ratio (and is
necessary for an irrational one).

Float coefficients (products of the spec's geometry) are made rational where a fraction
with a denominator up to 10^8 matches their mantissa to 1e-13 (times the power of ten),
so that the cancellations the conditions rely on (0.4 * 0.4 - 0.16) are exact at any
length scale.
"""

from __future__ import annotations

import math
from fractions import Fraction

import sympy as sp

from compiler.ir.arm_design import Key
from compiler.model.spatial import SpatialModel
from compiler.symbolic.trigpoly import TrigPoly

CHOP = 1e-12


def exact(c: float) -> sp.Expr:
    """A float coefficient as a rational where one matches it closely."""
    if c == int(c) and abs(c) < 2**53:
        return sp.Integer(int(c))
    e = math.floor(math.log10(abs(c)))  # the fraction is sought for the mantissa, so that
    f = Fraction(c / 10.0**e).limit_denominator(10**8)  # every scale rationalises alike
    if abs(float(f) * 10.0**e - c) <= 1e-13 * abs(c):
        return sp.Rational(f.numerator, f.denominator) * sp.Rational(10) ** e
    return sp.Float(c)


def kinematic_indices(model: SpatialModel) -> list[int]:
    """The ring generators that are cos q, sin q or a prismatic q."""
    return sorted(i for k, i in model._index.items() if k.startswith(("cos:", "sin:", "q:")))


def coefficient_map(p: TrigPoly, kin: list[int]) -> dict[Key, sp.Expr]:
    """`p` as {kinematic monomial: coefficient (sympy, in the other generators)}."""
    if not p.terms:
        return {}
    top = max(abs(c) for c in p.terms.values())
    gens = p.ring.gens
    other = [i for i in range(len(gens)) if i not in set(kin)]
    parts: dict[Key, list[sp.Expr]] = {}
    for mono, c in p.terms.items():
        if abs(c) < CHOP * top:
            continue
        key = tuple(mono[i] for i in kin)
        rest = sp.Mul(*(gens[i] ** mono[i] for i in other if mono[i]))
        parts.setdefault(key, []).append(exact(c) * rest)
    return {k: sp.Add(*v) for k, v in parts.items()}


def key_expr(model: SpatialModel, kin: list[int], key: Key) -> sp.Expr:
    """The kinematic monomial of `key` as a sympy expression."""
    gens = model.ring.gens
    return sp.Mul(*(gens[i] ** e for i, e in zip(kin, key, strict=True) if e))


def combine(
    maps: list[tuple[sp.Expr, dict[Key, sp.Expr]]],
) -> dict[Key, sp.Expr]:
    """sum_k factor_k * map_k, by monomial (the factors are constants: ratios, 1)."""
    out: dict[Key, sp.Expr] = {}
    for factor, m in maps:
        if factor == 0:
            continue
        for k, v in m.items():
            out[k] = out.get(k, sp.Integer(0)) + factor * v
    return out


def is_constant_key(key: Key) -> bool:
    return not any(key)


def clean(e: sp.Expr) -> sp.Expr:
    """A coefficient brought to one fraction (numerator expanded): zero if it vanishes."""
    return sp.cancel(sp.together(e))
