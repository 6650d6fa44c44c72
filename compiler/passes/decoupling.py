"""Pass: the decoupling conditions (eqs. 26, 37, 48) and the constants k_i (28, 39, 50).

M' must be diagonal and constant: every coefficient of an off-diagonal entry, and every
non-constant coefficient of a diagonal one, must vanish (then v' = C^T v, the Christoffel
form of M', vanishes too). The constant off-diagonal coefficients are linear in the gear
ratios the spec leaves open: they are solved for them (the ratios that make M' diagonal).
What remains is a set of conditions on the inertias (e.g. J_x = J_y of a link), linear in
them; each is solved for one principal inertia, J_x before J_y before J_z (the paper's
choice: the longitudinal DH x axis is the one a designer can thicken), and reported as a
design requirement with a practicality judgement. The required values are applied to the
design (the link's or disc's tensor), after checking that a mass distribution has them
(the triangle inequality of principal moments). Then tau_i = k_i q_i'' with k_i the
constant diagonal of M'.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from compiler.errors import DesignError, diagnostic
from compiler.ir.arm import link_length
from compiler.ir.arm_design import (
    CoupledModel,
    Decoupling,
    Practicality,
    Requirement,
)
from compiler.passes.arm_physical import check_physical
from compiler.passes.arm_roundoff import (
    Settle,
    arm_reach,
    arm_sizes,
    settle_lengths,
    show,
    solve_settled,
)
from compiler.passes.arm_state import ArmState
from compiler.passes.static_balancing import place_counterweights
from compiler.symbolic.arm import SymbolicArm
from compiler.symbolic.coefficients import clean, exact, is_constant_key

_MET = 1e-9  # relative: a requirement the design already meets
_PRACTICAL = 2.0  # a required inertia within this factor of the design's is practical
# a link is slender when the radius of a solid cylinder with its J_x is at most this
# fraction of its length (a bar 4x longer than wide)
_SLENDER = 0.125
_ORDER = ("inertia.ixx", "inertia.iyy", "inertia.izz")


def _numer(e: sp.Expr) -> sp.Expr:
    return sp.expand(sp.numer(clean(e)))


def _error(state: ArmState, field: str, message: str) -> DesignError:
    return DesignError([diagnostic(state.spec.path, state.spec.source_map, field, message)])


def _pick_unknowns(
    eqs: list[sp.Expr], candidates: list[sp.Symbol], values: dict[sp.Symbol, float]
) -> list[sp.Symbol]:
    """Candidates (in preference order) whose columns of the conditions' Jacobian are
    independent at the design's numbers: as many as the conditions' rank."""
    present = [c for c in candidates if any(e.has(c) for e in eqs)]
    if not present:
        return []
    jac = sp.Matrix(eqs).jacobian(present)
    num = np.array(jac.xreplace(values).evalf(), dtype=float)
    # conditions and unknowns have different units: rank of the matrix with every column,
    # then every row, scaled to unit length (so the test does not depend on the scale)
    cols = np.linalg.norm(num, axis=0)
    num = num / np.where(cols > 0, cols, 1.0)
    rows = np.linalg.norm(num, axis=1)
    num = num / np.where(rows > 0, rows, 1.0)[:, None]
    top = 1.0
    full = np.linalg.matrix_rank(num, tol=1e-9 * top)
    chosen: list[int] = []
    for i in range(len(present)):
        trial = chosen + [i]
        sub = num[:, trial]
        if np.linalg.matrix_rank(sub, tol=1e-9 * top) == len(trial):
            chosen = trial
        if len(chosen) == full:
            break
    return [present[i] for i in chosen]


def _judge(
    model: SymbolicArm,
    sym: sp.Symbol,
    given: float,
    required: float,
    sizes: dict[str, tuple[float, float]],
) -> tuple[Practicality, str]:
    info = model.info(sym)
    axis = info.field[-1]
    if abs(required - given) <= _MET * max(abs(given), abs(required), 1e-300):
        return "met", f"{info.body}: `J_{axis}` as designed already meets it"
    factor = required / given if given > 0 else float("inf")
    is_disc = info.body in {d for d in _disc_names(model)}
    if is_disc and axis in "xy":
        return (
            "practical",
            f"{info.body}: a disc symmetric about its axle has equal transverse inertias "
            f"(J_{axis} {given:.6g} -> {required:.6g} kg m^2)",
        )
    link = sizes.get(info.body)
    if axis == "x" and link is not None and link[1] > 0:
        mass, length = link
        radius = (2 * required / mass) ** 0.5
        if radius > _SLENDER * length:
            return (
                "impractical",
                f"{info.body}: `J_x` about its longitudinal DH x axis must be "
                f"`{required:.6g} kg m^2` (designed `{given:.6g} kg m^2`): a solid cylinder of "
                f"the lumped link's mass would need a radius of `{radius:.3g} m` on a link "
                f"`{length:.3g} m` long, an "
                "extremely large cross-section, not practical for an industrial arm",
            )
        return (
            "practical",
            f"{info.body}: `J_x` `{given:.6g} -> {required:.6g} kg m^2` (a cross-section of "
            f"radius `{radius:.3g} m` on a `{length:.3g} m` link)",
        )
    if 1 / _PRACTICAL <= factor <= _PRACTICAL:
        return (
            "practical",
            f"{info.body}: J_{axis} {given:.6g} -> {required:.6g} kg m^2 ({factor:.3g}x)",
        )
    longitudinal = " about its longitudinal DH x axis (a bar is thin about it)" * (axis == "x")
    return (
        "impractical",
        f"{info.body}: J_{axis}{longitudinal} must become {factor:.3g}x its value "
        f"({given:.6g} -> {required:.6g} kg m^2): a cross-section comparable to the link's "
        "length, not practical for an industrial arm",
    )


def _own_values(state: ArmState, model: SymbolicArm) -> dict[sp.Symbol, float]:
    """The spec's own centres of mass and principal inertias of the links."""
    out: dict[sp.Symbol, float] = {}
    for lk in state.spec.arm.links:
        for c, v in zip("xyz", lk.com, strict=True):
            out[model.symbol(lk.name, f"com.{c}")] = v
        for f, v in zip(_ORDER, lk.moments, strict=True):
            out[model.symbol(lk.name, f)] = v
    return out


def _closest(
    sols: list[dict[sp.Symbol, sp.Expr]], at: dict[sp.Symbol, float]
) -> dict[sp.Symbol, sp.Expr]:
    """Of several solutions, the real one nearest the design's numbers."""
    best, dist = sols[0], float("inf")
    for sol in sols:
        try:
            d = sum((complex(v.xreplace(at)) - at.get(k, 0.0)) ** 2 for k, v in sol.items())
        except TypeError:
            continue
        if abs(d.imag) < 1e-12 and d.real < dist:
            best, dist = sol, d.real
    return best


def _disc_names(model: SymbolicArm) -> list[str]:
    return [
        s.body for s in model.symbols if s.field == "inertia.izz" and s.meaning.startswith("axial")
    ]


def _conditions(coupled: CoupledModel, n: int) -> list[sp.Expr]:
    """Numerators of the coefficients of M' that must vanish: every off-diagonal one and
    every configuration-dependent diagonal one."""
    eqs: list[sp.Expr] = []
    for a in range(n):
        for b in range(a, n):
            for key, e in coupled.mass[a][b].items():
                if a != b or not is_constant_key(key):
                    eqs.append(_numer(e))
    return [e for e in eqs if e != 0]


def _solve_ratios(
    state: ArmState,
    coupled: CoupledModel,
    eqs: list[sp.Expr],
    provisional: dict[sp.Symbol, float],
    settle: Settle,
) -> tuple[list[sp.Expr], dict[sp.Symbol, sp.Expr]]:
    """The conditions with a gear ratio to solve, and the ratios that meet them."""
    rsyms = set(coupled.ratios.values())
    ratio_eqs = [e for e in eqs if e.free_symbols & rsyms]
    if not rsyms:
        return ratio_eqs, {}
    sols, unmet = solve_settled(ratio_eqs, sorted(rsyms, key=str), provisional, settle)
    if not sols or unmet:
        disc = next(iter(coupled.ratios))
        raise _error(
            state,
            f"mechanism.discs.{disc}.drive.ratio",
            "no gear ratio makes the coupled mass matrix M' = C^T M C diagonal "
            "(the discs cannot cancel the inertia coupling); give the ratio or "
            "change the discs' inertias",
        )
    ratio_sol = {k: clean(v) for k, v in sols[0].items()}
    for disc, s in coupled.ratios.items():
        if s not in ratio_sol:
            raise _error(
                state,
                f"mechanism.discs.{disc}.drive.ratio",
                "the decoupling conditions do not fix this ratio: give it",
            )
    return ratio_eqs, ratio_sol


def _solve_rest(
    state: ArmState,
    rest: list[sp.Expr],
    chosen: list[sp.Symbol],
    provisional: dict[sp.Symbol, float],
    settle: Settle,
) -> dict[sp.Symbol, sp.Expr]:
    """The chosen centres of mass and inertias that meet the remaining conditions."""
    if not rest:
        return {}
    sols, unmet = solve_settled(rest, chosen, provisional, settle)
    if not sols:
        raise _error(
            state,
            "mechanism.discs",
            "the conditions for v' = 0 cannot be met by the links' centres of mass "
            "and the links' and discs' inertias: "
            + "; ".join(f"{show(e)} = 0" for e in (unmet or rest)[:3]),
        )
    return {k: clean(v) for k, v in _closest(sols, provisional).items()}


def _centres(
    state: ArmState,
    model: SymbolicArm,
    com_expr: dict[sp.Symbol, sp.Expr],
    subs: tuple[dict[sp.Symbol, sp.Expr], ...],
    values: dict[sp.Symbol, float],
) -> dict[str, tuple[float, float, float]]:
    """Each lumped link's centre of mass, numeric (entered into `values`)."""
    com: dict[str, tuple[float, float, float]] = {}
    for lk in state.spec.arm.links:
        xyz = []
        for c in "xyz":
            u = model.symbol(lk.name, f"com.{c}")
            e = com_expr[u]
            for sub in subs:
                e = e.xreplace(sub)
            v = float(e.xreplace(values))
            values[u] = v
            xyz.append(v)
        com[lk.name] = (xyz[0], xyz[1], xyz[2])
    return com


def _requirements(
    state: ArmState,
    model: SymbolicArm,
    chosen: list[sp.Symbol],
    req_sol: dict[sp.Symbol, sp.Expr],
    skip: dict[sp.Symbol, sp.Expr],
    fixed_com: dict[sp.Symbol, sp.Expr],
    values: dict[sp.Symbol, float],
) -> list[Requirement]:
    """The inertia requirements (the chosen unknowns that are not centres of mass), judged."""
    arm = state.spec.arm
    sizes = {lk.name: (values[model.symbol(lk.name, "mass")], link_length(lk)) for lk in arm.links}
    out = []
    for sym in chosen:
        if sym in skip:
            continue
        value = clean(req_sol[sym].xreplace(fixed_com))
        given = values[sym]
        required = float(value.xreplace(values))
        practicality, judgement = _judge(model, sym, given, required, sizes)
        out.append(Requirement(sym - value, sym, value, given, required, practicality, judgement))
    return out


def _constants(
    model: SymbolicArm,
    coupled: CoupledModel,
    n: int,
    subs: tuple[dict[sp.Symbol, sp.Expr], ...],
    values: dict[sp.Symbol, float],
) -> tuple[tuple[sp.Expr, ...], tuple[float, ...], tuple[float, ...]]:
    """k_i (the constant diagonal of M'), symbolic and numeric, and the constant loads."""
    zero = (0,) * len(model.kin)
    ks = []
    for i in range(n):
        e = coupled.mass[i][i].get(zero, sp.Integer(0))
        for sub in subs:
            e = e.xreplace(sub)
        ks.append(clean(e))
    k = tuple(ks)
    k_values = tuple(float(e.xreplace(values)) for e in k)
    loads = tuple(
        float(coupled.gravity[i].get(zero, sp.Integer(0)).xreplace(values)) for i in range(n)
    )
    return k, k_values, loads


@dataclass(frozen=True)
class DecouplingPass:
    name: str = "decoupling"

    def apply(self, state: ArmState) -> ArmState:
        t0 = time.perf_counter()
        model = state.need_model()
        statics = state.need_statics()
        coupled = state.need_coupled()
        arm = state.spec.arm
        n = len(arm.links)
        eqs = _conditions(coupled, n)
        settle = Settle(arm_sizes(arm, model))
        values = dict(statics.values)
        own = _own_values(state, model)
        provisional = {**values, **own}
        ratio_eqs, ratio_sol = _solve_ratios(state, coupled, eqs, provisional, settle)
        rest = [_numer(settle.substituted(e, ratio_sol)) for e in eqs]
        rest = [e for e in rest if e != 0]
        candidates = list(statics.free)
        candidates += [s.symbol for f in _ORDER for s in model.symbols if s.field == f]
        chosen = _pick_unknowns(rest, candidates, provisional)
        req_sol = _solve_rest(state, rest, chosen, provisional, settle)
        com_req = settle_lengths(
            {k: v for k, v in req_sol.items() if k in statics.free},
            arm_reach(arm),
            settle.sizes,
        )
        fixed_com = {u: exact(own[u]) for u in statics.free if u not in com_req}
        com_expr = {**statics.solution, **com_req, **fixed_com}
        com = _centres(state, model, com_expr, (com_req, fixed_com), values)
        placed, lumped = place_counterweights(state, com)
        for lk in arm.links:
            t = lumped[lk.name]
            for fld, v in zip(_ORDER, (t.ixx, t.iyy, t.izz), strict=True):
                values[model.symbol(lk.name, fld)] = v
        requirements = _requirements(state, model, chosen, req_sol, com_req, fixed_com, values)
        for r in requirements:
            values[r.symbol] = r.required
        check_physical(state, model, values, lumped, requirements)
        ratios = {
            d: clean(ratio_sol[s].xreplace(req_sol).xreplace(fixed_com))
            for d, s in coupled.ratios.items()
        }
        ratio_values = {d: float(e.xreplace(values)) for d, e in ratios.items()}
        for d, s in coupled.ratios.items():
            values[s] = ratio_values[d]
        subs = (ratio_sol, req_sol, fixed_com)
        k, k_values, loads = _constants(model, coupled, n, subs, values)
        dec = Decoupling(
            ratio_equations=tuple(ratio_eqs),
            ratios=ratios,
            ratio_values=ratio_values,
            requirements=tuple(requirements),
            com_requirements=com_req,
            com=com,
            counterweights=placed,
            lumped_inertia=lumped,
            k=k,
            k_values=k_values,
            loads=loads,
            values=values,
        )
        seconds = {**state.seconds, self.name: time.perf_counter() - t0}
        return replace(state, decoupling=dec, seconds=seconds)
