"""What the serial-arm passes derive, step by step (the paper's sequence): after the
symbolic model (compiler.symbolic.arm: it holds the spatial model, a model-layer object),
the static balancing, the coupled model with the discs, the decoupling conditions and the
decoupled constants k_i, and the realised design. Emitters read these records;
expressions are sympy objects built from IR values (never from spec text).

Coefficient maps are {kinematic monomial: coefficient} (compiler.symbolic.coefficients):
an entry of M' or g is configuration-independent when only the constant key remains.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import sympy as sp

from compiler.ir.multibody import Inertia, MultibodySystem, Vec3

Key = tuple[int, ...]  # exponents of the kinematic generators (compiler.symbolic.coefficients)
CoefficientMap = dict[Key, sp.Expr]
Practicality = Literal["met", "practical", "impractical"]


@dataclass(frozen=True)
class PlacedCounterweightRecord:
    link: str
    mass: float
    position: Vec3  # link frame
    # False: the balancing leaves the link's centre of mass where it is, so the
    # counterweight sits at it and only adds mass and inertia (`note` says so)
    needed: bool = True
    note: str = ""


@dataclass(frozen=True)
class StaticBalance:
    equations: tuple[sp.Expr, ...]  # coefficients of g that must vanish
    solution: dict[sp.Symbol, sp.Expr]  # centre-of-mass coordinates of the lumped links
    free: tuple[sp.Symbol, ...]  # coordinates g does not fix (kept as specified)
    loads: dict[str, sp.Expr]  # constant gravity load on a joint (prismatic along g)
    values: dict[sp.Symbol, float]  # numbers the spec fixes: lumped masses, disc data


@dataclass(frozen=True)
class CoupledModel:
    coupling: sp.Matrix  # C: moving x independent (ratio symbols where unsolved)
    ratios: dict[str, sp.Symbol]  # disc -> its ratio symbol (ratios to solve)
    mass: tuple[tuple[CoefficientMap, ...], ...]  # M' = C^T M C, statics substituted
    gravity: tuple[CoefficientMap, ...]  # g' = C^T g, statics substituted


@dataclass(frozen=True)
class Requirement:
    """A condition left for v' = 0 (M' constant), solved for one principal inertia."""

    condition: sp.Expr  # = 0
    symbol: sp.Symbol  # the inertia it is solved for
    value: sp.Expr  # symbol = value
    given: float  # the value the design had
    required: float
    practicality: Practicality
    judgement: str  # plain prose


@dataclass(frozen=True)
class Decoupling:
    ratio_equations: tuple[sp.Expr, ...]  # off-diagonal constants of M' (linear in ratios)
    ratios: dict[str, sp.Expr]  # disc -> solved ratio (symbolic)
    ratio_values: dict[str, float]
    requirements: tuple[Requirement, ...]
    com_requirements: dict[sp.Symbol, sp.Expr]  # centres of mass the inertia coupling fixes
    com: dict[str, Vec3]  # lumped centre of mass per link, numeric
    counterweights: tuple[PlacedCounterweightRecord, ...]
    lumped_inertia: dict[str, Inertia]  # link + counterweights about the lumped com
    k: tuple[sp.Expr, ...]  # decoupled constants, symbolic
    k_values: tuple[float, ...]
    loads: tuple[float, ...]  # constant generalized gravity force per joint (0 mostly)
    values: dict[sp.Symbol, float]  # every symbol after the requirements are applied


@dataclass(frozen=True)
class DecouplingCheck:
    """The realised balanced arm checked numerically in the spatial back end."""

    off_diagonal: float  # largest |coefficient| of an off-diagonal entry / min diagonal
    variation: float  # largest non-constant coefficient of a diagonal entry / diagonal
    gravity_variation: float  # largest non-constant coefficient of g' / (m g l scale)
    diagonal: tuple[float, ...]


@dataclass(frozen=True)
class ArmDesign:
    original: MultibodySystem
    balanced: MultibodySystem
    check: DecouplingCheck
    seconds: dict[str, float]  # per pass
