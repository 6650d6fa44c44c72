"""The serial arm's symbolic model, the first record of the arm passes: the spatial model
(compiler.model.spatial) with every inertial parameter of the lumped links and discs a
symbol, and M(q) and g(q) as coefficient maps by kinematic monomial
(compiler.symbolic.coefficients). The later records are in compiler.ir.arm_design."""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from compiler.ir.arm_design import CoefficientMap
from compiler.model.spatial import SpatialModel


@dataclass(frozen=True)
class ArmSymbol:
    symbol: sp.Symbol
    latex: str
    meaning: str
    unit: str
    body: str  # the link or disc it belongs to
    field: str  # mass, com.x, ..., inertia.ixx


@dataclass(frozen=True)
class SymbolicArm:
    """The arm with every inertial parameter of its lumped links (link plus its
    counterweights) and discs a symbol; geometry numeric (the spec's DH parameters)."""

    model: SpatialModel
    symbols: tuple[ArmSymbol, ...]
    joints: tuple[str, ...]  # the arm's joints (independent coordinates), in order
    moving: tuple[str, ...]  # every moving joint of the system (disc axles too)
    kin: tuple[int, ...]  # kinematic generators of the ring
    mass: tuple[tuple[CoefficientMap, ...], ...]  # M(q), moving x moving
    gravity: tuple[CoefficientMap, ...]  # g(q), moving

    def symbol(self, body: str, field: str) -> sp.Symbol:
        for s in self.symbols:
            if s.body == body and s.field == field:
                return s.symbol
        raise KeyError(f"{body}.{field}")

    def info(self, sym: sp.Symbol) -> ArmSymbol:
        for s in self.symbols:
            if s.symbol == sym:
                return s
        raise KeyError(str(sym))
