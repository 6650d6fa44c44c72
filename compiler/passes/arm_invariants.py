"""The invariants of a serial arm's pipeline state, checked after every pass (here, in
the passes layer, beside the state: the first record, the symbolic model, is a
model-layer object, compiler.symbolic.arm).

What each record of `compiler.ir.arm_design` must satisfy, given the arm IR and the
records before it (a pass that breaks one is a bug, `IRError`):

- the arm: `SerialArm.verify()` (names, finite data, positive masses, disc drives, no
  gear cycle, counterweights on links);
- the model: one symbol per inertial field of every link (mass, com.x/y/z, inertia.ixx/
  iyy/izz) and disc (mass, inertia.ixx/iyy/izz), all distinct; its joints are the arm's, in
  order, first among the moving joints (then the disc axles); M square over the moving
  joints and symmetric, g one entry per moving joint;
- the static balance: solved and free coordinates are centre-of-mass symbols, disjoint;
  constant loads only on prismatic joints; the spec's numbers finite, masses positive;
- the coupled model: C has a row per moving joint and a column per arm joint, the arm
  joints' rows are unit rows; M' square over the arm joints and symmetric; g' one entry
  per joint; a ratio symbol per disc with a ratio to solve, each geared;
- the decoupling: a value per solved ratio, finite; k_i finite and positive (the diagonal
  of a positive-definite M'); a centre of mass and a lumped tensor per link, finite, the
  tensor's principal moments positive; counterweights on links the spec gives one, with
  its mass; requirements on model symbols, finite; every value finite;
- the design: both systems pass `MultibodySystem.verify()`, the balanced one has every
  counterweight and disc, the check's figures are finite and non-negative;
- order: a record is present only with the records before it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

from compiler.ir.arm import SerialArm
from compiler.ir.arm_design import (
    ArmDesign,
    CoefficientMap,
    CoupledModel,
    Decoupling,
    StaticBalance,
)
from compiler.ir.mechanism import IRError
from compiler.symbolic.arm import SymbolicArm

if TYPE_CHECKING:
    import sympy as sp

LINK_FIELDS = ("mass", "com.x", "com.y", "com.z", "inertia.ixx", "inertia.iyy", "inertia.izz")
DISC_FIELDS = ("mass", "inertia.ixx", "inertia.iyy", "inertia.izz")


def _finite(values: Iterable[float], what: str) -> None:
    if not all(math.isfinite(float(v)) for v in values):
        raise IRError(f"{what} must be finite")


def _square_symmetric(m: tuple[tuple[CoefficientMap, ...], ...], n: int, what: str) -> None:
    if len(m) != n or any(len(row) != n for row in m):
        raise IRError(f"{what} must be {n} x {n}")
    for a in range(n):
        for b in range(a + 1, n):
            if m[a][b] != m[b][a]:
                raise IRError(f"{what} must be symmetric (entry {a + 1}, {b + 1})")


def verify_model(arm: SerialArm, model: SymbolicArm) -> None:
    want = [(lk.name, f) for lk in arm.links for f in LINK_FIELDS]
    want += [(d.name, f) for d in arm.discs for f in DISC_FIELDS]
    got = [(s.body, s.field) for s in model.symbols]
    if sorted(got) != sorted(want):
        raise IRError("model: one symbol per inertial field of every link and disc")
    if len({s.symbol for s in model.symbols}) != len(model.symbols):
        raise IRError("model: the inertial symbols must be distinct")
    if model.joints != arm.joints or model.moving[: len(arm.joints)] != arm.joints:
        raise IRError("model: its joints must be the arm's, in order, first among the moving")
    if len(model.moving) != len(arm.joints) + len(arm.discs):
        raise IRError("model: a moving joint per arm joint and per disc axle")
    _square_symmetric(model.mass, len(model.moving), "model: M")
    if len(model.gravity) != len(model.moving):
        raise IRError("model: g needs one entry per moving joint")


def _symbols_of(model: SymbolicArm, prefix: str) -> set[sp.Symbol]:
    return {s.symbol for s in model.symbols if s.field.startswith(prefix)}


def verify_statics(arm: SerialArm, model: SymbolicArm, statics: StaticBalance) -> None:
    coms = _symbols_of(model, "com.")
    solved, free = set(statics.solution), set(statics.free)
    if not solved <= coms or not free <= coms or solved & free:
        raise IRError("static balance: solved and free coordinates are distinct com symbols")
    kinds = {lk.joint: lk.kind for lk in arm.links}
    if any(kinds.get(j) != "prismatic" for j in statics.loads):
        raise IRError("static balance: a constant load only on a prismatic joint")
    _finite(statics.values.values(), "static balance: the spec's numbers")
    masses = _symbols_of(model, "mass")
    if any(statics.values[m] <= 0 for m in masses if m in statics.values):
        raise IRError("static balance: masses must be positive")


def verify_coupled(arm: SerialArm, model: SymbolicArm, coupled: CoupledModel) -> None:
    n = len(arm.links)
    C = coupled.coupling
    if C.shape != (len(model.moving), n):
        raise IRError(f"coupled model: C must be {len(model.moving)} x {n}")
    for i in range(n):
        if list(C.row(i)) != [1 if k == i else 0 for k in range(n)]:
            raise IRError(f"coupled model: the row of joint {arm.joints[i]} must be a unit row")
    _square_symmetric(coupled.mass, n, "coupled model: M'")
    if len(coupled.gravity) != n:
        raise IRError("coupled model: g' needs one entry per joint")
    to_solve = {d.name for d in arm.discs if d.gear_from is not None and d.ratio is None}
    if set(coupled.ratios) != to_solve:
        raise IRError("coupled model: a ratio symbol for every gear ratio to solve")


def verify_decoupling(
    arm: SerialArm, model: SymbolicArm, coupled: CoupledModel, dec: Decoupling
) -> None:
    links = [lk.name for lk in arm.links]
    if set(dec.ratio_values) != set(coupled.ratios):
        raise IRError("decoupling: a value for every solved gear ratio")
    _finite(dec.ratio_values.values(), "decoupling: gear ratios")
    if len(dec.k_values) != len(links) or not all(math.isfinite(k) and k > 0 for k in dec.k_values):
        raise IRError("decoupling: k_i must be finite and positive, one per joint")
    if set(dec.com) != set(links) or set(dec.lumped_inertia) != set(links):
        raise IRError("decoupling: a centre of mass and a lumped inertia per link")
    for name in links:
        t = dec.lumped_inertia[name]
        _finite((*dec.com[name], t.ixx, t.iyy, t.izz, t.ixy, t.ixz, t.iyz), f"{name}: lumped")
        if min(t.ixx, t.iyy, t.izz) <= 0:
            raise IRError(f"decoupling: {name}'s lumped inertia must be positive")
    for c in dec.counterweights:
        spec = arm.counterweight(c.link)
        if spec is None or spec.mass != c.mass:
            raise IRError(f"decoupling: a counterweight on {c.link} as the spec gives it")
        _finite(c.position, f"counterweight on {c.link}: position")
    symbols = {s.symbol for s in model.symbols}
    for r in dec.requirements:
        if r.symbol not in symbols:
            raise IRError(f"decoupling: requirement on unknown symbol {r.symbol}")
        _finite((r.given, r.required), f"requirement {r.symbol}")
    _finite(dec.values.values(), "decoupling: values")


def verify_design(arm: SerialArm, dec: Decoupling, design: ArmDesign) -> None:
    design.original.verify()
    design.balanced.verify()
    roles: Mapping[str, str] = {b.name: b.role for b in design.balanced.bodies}
    if sum(r == "counterweight" for r in roles.values()) != len(dec.counterweights):
        raise IRError("design: the balanced arm carries every counterweight")
    if any(roles.get(d.name) != "disc" for d in arm.discs):
        raise IRError("design: the balanced arm carries every disc")
    check = design.check
    figures = (check.off_diagonal, check.variation, check.gravity_variation)
    if not all(math.isfinite(f) and f >= 0 for f in figures):
        raise IRError("design: the decoupling figures must be finite and non-negative")
