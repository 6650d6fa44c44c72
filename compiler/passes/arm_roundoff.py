"""Round-off in the arm's conditions: terms that cancel to the last bits of a float.

The spatial back end computes in floats and `compiler.symbolic.coefficients.exact` makes
each coefficient rational; where the geometry is irrational (a DH angle of 30 deg, cos and
sin of it) those rationals approximate irrational numbers, and a sum that vanishes exactly
(cos^2 + sin^2 - 1, a statics substitution) leaves a residual of 1e-17 of its terms. A
condition built of such residuals is not a condition: solving it would refuse a feasible
design.

`Settle` brings an expression to one fraction (`clean`) and drops every term of its
numerator that is below `TOL` of the terms it came from, sized at typical magnitudes of
the symbols (masses and inertias as designed, centres of mass at the arm's reach, gear
ratios 1); sizes never use the design's values of unknowns, so a condition the design
happens to meet (J_x = J_y as specified) is kept. Exact geometry (every shipped arm)
cancels exactly and loses nothing.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import sympy as sp

from compiler.ir.arm import SerialArm, link_length
from compiler.symbolic.arm import SymbolicArm
from compiler.symbolic.coefficients import clean

TOL = 1e-12  # relative to the size of the terms before cancellation


def _size(e: sp.Expr, sizes: Mapping[sp.Symbol, float]) -> float:
    """Sum of |term| over the expanded terms of `e`, every symbol at its size."""
    total = 0.0
    for t in sp.Add.make_args(sp.expand(e)):
        coeff, rest = t.as_coeff_Mul()
        v = abs(float(coeff))
        for f in sp.Mul.make_args(rest):
            base, exp = f.as_base_exp()
            b = sp.sympify(base.xreplace(sizes))
            b = b.xreplace({x: sp.Integer(1) for x in b.free_symbols})
            v *= abs(float(b)) ** float(exp)
        total += v
    return total


@dataclass(frozen=True)
class Settle:
    sizes: Mapping[sp.Symbol, float]

    def __call__(self, parts: list[sp.Expr]) -> sp.Expr:
        """`clean` of the sum of `parts` without the terms that are round-off of the
        parts (each part's size is taken before any of them is added: sympy adds like
        terms as it builds a sum, which is where the cancellation happens)."""
        out = clean(sp.Add(*parts))
        if out == 0:
            return out
        num, den = sp.fraction(out)
        den_size = _size(den, self.sizes) or 1.0
        limit = TOL * sum(_size(p, self.sizes) for p in parts)
        terms = sp.Add.make_args(sp.expand(num))
        kept = [t for t in terms if _size(t, self.sizes) / den_size > limit]
        if len(kept) == len(terms):
            return out
        return clean(sp.Add(*kept) / den)

    def substituted(self, e: sp.Expr, sol: Mapping[sp.Symbol, sp.Expr]) -> sp.Expr:
        """`e` with `sol` substituted, term by term, settled."""
        return self([t.xreplace(sol) for t in sp.Add.make_args(e)])


def arm_reach(arm: SerialArm) -> float:
    """The largest link length or centre-of-mass coordinate (1 m for a point arm)."""
    return max(max(link_length(lk), *map(abs, lk.com)) for lk in arm.links) or 1.0


def arm_sizes(arm: SerialArm, model: SymbolicArm) -> dict[sp.Symbol, float]:
    """Typical magnitudes of the model's symbols: masses (with the counterweights) and
    inertias as designed, centres of mass at the arm's reach; a zero inertia is sized at
    1e-6 of m L^2 of its body. Symbols not listed (gear ratios) have size 1."""
    reach = arm_reach(arm)
    mass = {
        lk.name: lk.mass + sum(c.mass for c in arm.counterweights if c.link == lk.name)
        for lk in arm.links
    }
    moments = {lk.name: lk.moments for lk in arm.links}
    for d in arm.discs:
        mass[d.name] = d.mass
        moments[d.name] = d.moments
    out: dict[sp.Symbol, float] = {}
    for s in model.symbols:
        if s.field == "mass":
            out[s.symbol] = mass[s.body]
        elif s.field.startswith("com."):
            out[s.symbol] = reach
        else:
            j = moments[s.body][("inertia.ixx", "inertia.iyy", "inertia.izz").index(s.field)]
            out[s.symbol] = j or 1e-6 * mass[s.body] * reach**2
    return out


def settle_lengths(
    solution: Mapping[sp.Symbol, sp.Expr], reach: float, sizes: Mapping[sp.Symbol, float]
) -> dict[sp.Symbol, sp.Expr]:
    """A solved centre of mass per coordinate without the terms below `TOL` of the arm's
    reach (a linear solve over rationals that approximate cos 30 deg leaves 1e-17 m where
    the exact solution is 0)."""
    out = {}
    for u, e in solution.items():
        num, den = sp.fraction(clean(e))
        den_size = _size(den, sizes) or 1.0
        terms = sp.Add.make_args(sp.expand(num))
        kept = [t for t in terms if _size(t, sizes) / den_size > TOL * reach]
        out[u] = clean(sp.Add(*kept) / den)
    return out


def show(e: sp.Expr, digits: int = 6, scaled: bool = True) -> str:
    """An expression for a message, numbers with `digits` significant digits (never the
    exact rationals, which can be 58 digits long); a condition (= 0) `scaled` to a
    largest coefficient of 1. Integral numbers print as integers."""
    e = sp.expand(e)
    if scaled:
        coeffs = [abs(float(t.as_coeff_Mul()[0])) for t in sp.Add.make_args(e)]
        e = sp.expand(e / sp.Float(max(coeffs, default=1.0) or 1.0, 17))
    e = e.evalf(digits)
    ints = {f: sp.Integer(int(f)) for f in e.atoms(sp.Float) if f == int(f)}
    return sp.sstr(e.xreplace(ints))


def independent(
    eqs: list[sp.Expr], unknowns: list[sp.Symbol], values: Mapping[sp.Symbol, float]
) -> list[sp.Expr]:
    """Of the conditions, as many as their rank in `unknowns` (Jacobian at `values`, rows
    and columns scaled to unit length), in order: an overdetermined set whose members
    agree only to round-off has no exact solution, its independent part has."""
    if not eqs or not unknowns:
        return []
    jac = sp.Matrix(eqs).jacobian(unknowns).xreplace(dict(values))
    num = np.array(jac.xreplace({x: 1 for x in jac.free_symbols}).evalf(), dtype=float)
    cols = np.linalg.norm(num, axis=0)
    num = num / np.where(cols > 0, cols, 1.0)
    rows = np.linalg.norm(num, axis=1)
    num = num / np.where(rows > 0, rows, 1.0)[:, None]
    chosen: list[int] = []
    for i in range(len(eqs)):
        if np.linalg.matrix_rank(num[chosen + [i], :], tol=1e-9) == len(chosen) + 1:
            chosen.append(i)
        if len(chosen) == len(unknowns):
            break
    return [eqs[i] for i in chosen]


def solve_settled(
    eqs: list[sp.Expr],
    unknowns: list[sp.Symbol],
    values: Mapping[sp.Symbol, float],
    settle: Settle,
) -> tuple[list[dict[sp.Symbol, sp.Expr]], list[sp.Expr]]:
    """Solutions of the independent conditions for `unknowns`, and the conditions that
    a solution leaves unmet (beyond round-off); no solution: ([], the independent ones)."""
    core = independent(eqs, unknowns, values)
    sols = sp.solve(core, unknowns, dict=True) if core else []
    sols = [s for s in sols if len(s) == len(unknowns)]
    if not sols:
        return [], core
    good = []
    unmet: list[sp.Expr] = []
    for s in sols:
        left = [r for r in (settle.substituted(e, s) for e in eqs) if r != 0]
        if left:
            unmet = unmet or left
        else:
            good.append(s)
    return good, unmet
