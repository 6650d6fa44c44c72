"""Sparse polynomials in cos(q_i), sin(q_i) and other symbols, kept in canonical form.

Every kinematic and dynamic quantity of a tree of revolute and prismatic joints is a
polynomial in the cosines and sines of the revolute coordinates, the prismatic coordinates,
the velocities and the inertial design parameters. Arithmetic on that polynomial, with
float coefficients in a dict, is what makes the spatial back end fast: products stay
expanded, and sin(q)^2 is replaced by 1 - cos(q)^2 as soon as it appears, which is a
canonical form (a polynomial in sines and cosines has exactly one representative of degree
at most one in each sine), so identities like sin^2 + cos^2 = 1 cancel by construction
instead of by a simplifier.

Generators are numbered; `Ring` says which are (cos, sin) pairs and maps them to sympy.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

Monomial = tuple[int, ...]


@dataclass(frozen=True)
class Ring:
    """`gens[k]` is the sympy expression of generator k; `pairs` are (cos, sin) index
    pairs of the same angle (sin^2 -> 1 - cos^2)."""

    gens: tuple[sp.Expr, ...]
    pairs: tuple[tuple[int, int], ...]

    @property
    def size(self) -> int:
        return len(self.gens)

    def const(self, value: float) -> TrigPoly:
        return TrigPoly(self, {(0,) * self.size: float(value)} if value else {})

    def gen(self, k: int) -> TrigPoly:
        mono = [0] * self.size
        mono[k] = 1
        return TrigPoly(self, {tuple(mono): 1.0})


class TrigPoly:
    __slots__ = ("ring", "terms")

    def __init__(self, ring: Ring, terms: dict[Monomial, float]):
        self.ring = ring
        self.terms = terms

    def _lift(self, other: TrigPoly | float) -> TrigPoly:
        return other if isinstance(other, TrigPoly) else self.ring.const(other)

    def __add__(self, other: TrigPoly | float) -> TrigPoly:
        out = dict(self.terms)
        for m, c in self._lift(other).terms.items():
            s = out.get(m, 0.0) + c
            if s:
                out[m] = s
            else:
                out.pop(m, None)
        return TrigPoly(self.ring, out)

    __radd__ = __add__

    def __neg__(self) -> TrigPoly:
        return TrigPoly(self.ring, {m: -c for m, c in self.terms.items()})

    def __sub__(self, other: TrigPoly | float) -> TrigPoly:
        return self + (-self._lift(other))

    def __rsub__(self, other: float) -> TrigPoly:
        return self.ring.const(other) - self

    def __mul__(self, other: TrigPoly | float) -> TrigPoly:
        if not isinstance(other, TrigPoly):
            if other == 0:
                return TrigPoly(self.ring, {})
            return TrigPoly(self.ring, {m: c * other for m, c in self.terms.items()})
        out: dict[Monomial, float] = {}
        pairs = self.ring.pairs
        for m1, c1 in self.terms.items():
            for m2, c2 in other.terms.items():
                mono = [a + b for a, b in zip(m1, m2, strict=True)]
                todo = [(mono, c1 * c2)]
                for ci, si in pairs:  # sin^2 -> 1 - cos^2 (exponents are at most 2 here)
                    nxt = []
                    for mo, co in todo:
                        if mo[si] >= 2:
                            a = list(mo)
                            a[si] -= 2
                            b = list(a)
                            b[ci] += 2
                            nxt += [(a, co), (b, -co)]
                        else:
                            nxt.append((mo, co))
                    todo = nxt
                for mo, co in todo:
                    key = tuple(mo)
                    s = out.get(key, 0.0) + co
                    if s:
                        out[key] = s
                    else:
                        out.pop(key, None)
        return TrigPoly(self.ring, out)

    __rmul__ = __mul__

    def partial(self, k: int) -> TrigPoly:
        """Partial derivative with respect to generator k (the others held fixed)."""
        out: dict[Monomial, float] = {}
        for m, c in self.terms.items():
            if m[k]:
                mono = list(m)
                mono[k] -= 1
                out[tuple(mono)] = c * m[k]
        return TrigPoly(self.ring, out)

    def to_expr(self, chop: float = 0.0) -> sp.Expr:
        """The sympy expression; terms below `chop` times the largest coefficient are
        dropped (round-off of float geometry), integral coefficients made exact."""
        if not self.terms:
            return sp.Integer(0)
        top = max(abs(c) for c in self.terms.values())
        out = []
        for m, c in sorted(self.terms.items()):
            if abs(c) < chop * top:
                continue
            coeff = sp.Integer(int(c)) if c == int(c) else sp.Float(c)
            out.append(coeff * sp.Mul(*(g**e for g, e in zip(self.ring.gens, m, strict=True) if e)))
        return sp.Add(*out)


Vector = list[TrigPoly]
Matrix = list[list[TrigPoly]]


def matmul(a: Matrix, b: Matrix) -> Matrix:
    return [
        [_sum([a[i][k] * b[k][j] for k in range(len(b))], a[i][0]) for j in range(len(b[0]))]
        for i in range(len(a))
    ]


def matvec(a: Matrix, v: Vector) -> Vector:
    return [_sum([a[i][k] * v[k] for k in range(len(v))], a[i][0]) for i in range(len(a))]


def transpose(a: Matrix) -> Matrix:
    return [list(col) for col in zip(*a, strict=True)]


def cross(u: Vector, v: Vector) -> Vector:
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def dot(u: Sequence[TrigPoly], v: Sequence[TrigPoly]) -> TrigPoly:
    return _sum([a * b for a, b in zip(u, v, strict=True)], u[0])


def add(u: Vector, v: Vector) -> Vector:
    return [a + b for a, b in zip(u, v, strict=True)]


def sub(u: Vector, v: Vector) -> Vector:
    return [a - b for a, b in zip(u, v, strict=True)]


def scale(u: Vector, k: TrigPoly | float) -> Vector:
    return [a * k for a in u]


def _sum(items: list[TrigPoly], like: TrigPoly) -> TrigPoly:
    out = like.ring.const(0.0)
    for x in items:
        out = out + x
    return out
