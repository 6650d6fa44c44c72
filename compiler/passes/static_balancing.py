"""Pass: static balancing of a serial arm (section 2.2): the centres of mass that make the
gravity term g(q) vanish, realised by counterweights on the links.

Every coefficient of g_i by kinematic monomial must vanish (a prismatic joint's constant
coefficient is a constant load, allowed: it does not couple the joints, finding 6
in docs/papers.md). The coefficients are linear in the lumped centres of mass (x_i, y_i,
z_i), so the conditions are one linear solve with the masses symbolic (eqs. 20, 30, 42);
coordinates that g does not fix keep the link's own value. A prismatic joint neither
orthogonal nor parallel to gravity leaves no solution: the design is infeasible.

Realisation: link i of mass m_0 with centre c_0 and a counterweight of mass m_c (given)
has its lumped centre at the solved c* when the counterweight sits at
p = ((m_0 + m_c) c* - m_0 c_0) / m_c. A link whose centre must move and that has no
counterweight is an infeasible design naming `balance.counterweights.<link>`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from compiler.errors import DesignError, diagnostic, warn
from compiler.ir.arm import link_length
from compiler.ir.arm_design import PlacedCounterweightRecord, StaticBalance
from compiler.ir.multibody import Inertia
from compiler.passes.arm_roundoff import arm_reach, arm_sizes, settle_lengths
from compiler.passes.arm_state import ArmState
from compiler.symbolic.arm import SymbolicArm
from compiler.symbolic.coefficients import clean, exact, is_constant_key

# a centre of mass closer than this (relative to the link's size) to the solved one is in
# place
_SHIFT_TOL = 1e-12


def _shift(inertia: np.ndarray, mass: float, d: np.ndarray) -> np.ndarray:
    """Parallel axis: the tensor about a point at -d from the centre of mass."""
    return inertia + mass * (float(d @ d) * np.eye(3) - np.outer(d, d))


def _tensor(t: np.ndarray) -> Inertia:
    return Inertia(t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2])


def spec_values(state: ArmState, model: SymbolicArm) -> dict[sp.Symbol, float]:
    """Numbers of the symbols that the spec fixes: lumped masses, disc data."""
    arm = state.spec.arm
    values: dict[sp.Symbol, float] = {}
    for lk in arm.links:
        cw = sum(c.mass for c in arm.counterweights if c.link == lk.name)
        values[model.symbol(lk.name, "mass")] = lk.mass + cw
    for d in arm.discs:
        values[model.symbol(d.name, "mass")] = d.mass
        for fld, v in zip(("inertia.ixx", "inertia.iyy", "inertia.izz"), d.moments, strict=True):
            values[model.symbol(d.name, fld)] = v
    return values


@dataclass(frozen=True)
class StaticBalancingPass:
    name: str = "static-balancing"

    def apply(self, state: ArmState) -> ArmState:
        t0 = time.perf_counter()
        model = state.need_model()
        arm = state.spec.arm
        kinds = {lk.joint: lk.kind for lk in arm.links}
        equations: list[sp.Expr] = []
        load_terms: dict[str, sp.Expr] = {}
        for r, joint in enumerate(model.moving):
            if joint not in kinds:
                continue
            for key, coeff in model.gravity[r].items():
                if is_constant_key(key) and kinds[joint] == "prismatic":
                    load_terms[joint] = coeff
                else:
                    equations.append(coeff)
        unknowns = [model.symbol(lk.name, f"com.{c}") for lk in arm.links for c in "xyz"]
        solved = sp.linsolve(equations, unknowns) if equations else sp.FiniteSet(tuple(unknowns))
        if not solved:
            raise _infeasible(state, equations)
        (tup,) = tuple(solved)  # type: ignore[misc]
        own = {}
        for lk in arm.links:
            for c, v in zip("xyz", lk.com, strict=True):
                own[model.symbol(lk.name, f"com.{c}")] = exact(v)
        free = tuple(u for u, e in zip(unknowns, tup, strict=True) if e == u)
        solution = settle_lengths(
            {u: sp.sympify(e) for u, e in zip(unknowns, tup, strict=True) if u not in free},
            arm_reach(arm),
            arm_sizes(arm, model),
        )
        loads = {j: clean(e.xreplace(solution)) for j, e in load_terms.items()}
        statics = StaticBalance(
            equations=tuple(equations),
            solution=solution,
            free=free,
            loads=loads,
            values=spec_values(state, model),
        )
        seconds = {**state.seconds, self.name: time.perf_counter() - t0}
        return replace(state, statics=statics, seconds=seconds)


def place_counterweights(
    state: ArmState, com: dict[str, tuple[float, float, float]]
) -> tuple[tuple[PlacedCounterweightRecord, ...], dict[str, Inertia]]:
    """The counterweights that put each lumped link's centre of mass at `com`, and the
    lumped links' inertia tensors about those centres (link frame)."""
    arm = state.spec.arm
    placed = []
    lumped = {}
    for lk in arm.links:
        c0, cs = np.array(lk.com), np.array(com[lk.name])
        cw = arm.counterweight(lk.name)
        scale = max(
            float(np.max(np.abs(c0))),
            float(np.max(np.abs(cs))),
            link_length(lk),
            1e-300,
        )
        tensor = _shift(np.diag(lk.moments), lk.mass, c0 - cs)
        if cw is None:
            if float(np.max(np.abs(cs - c0))) > _SHIFT_TOL * scale:
                want = ", ".join(f"{v:.6g}" for v in cs)
                raise DesignError(
                    [
                        diagnostic(
                            state.spec.path,
                            state.spec.source_map,
                            f"mechanism.links.{lk.name}.com",
                            f"the balancing (g = 0, M' constant) needs the centre of mass of "
                            f"{lk.name} at [{want}] m in its DH frame; add a "
                            f"counterweight: balance.counterweights.{lk.name}.mass",
                        )
                    ]
                )
            lumped[lk.name] = _tensor(tensor)
            continue
        m0, mc = lk.mass, cw.mass
        p = ((m0 + mc) * cs - m0 * c0) / mc
        needed = float(np.max(np.abs(cs - c0))) > _SHIFT_TOL * scale
        note = "" if needed else _unneeded(state, lk.name, mc, c0)
        placed.append(
            PlacedCounterweightRecord(
                lk.name, mc, (float(p[0]), float(p[1]), float(p[2])), needed, note
            )
        )
        sphere = 0.4 * mc * cw.radius**2 * np.eye(3)
        tensor = tensor + _shift(sphere, mc, p - cs)
        lumped[lk.name] = _tensor(tensor)
    return tuple(placed), lumped


def _unneeded(state: ArmState, link: str, mass: float, com: np.ndarray) -> str:
    """The note (and warning) on a counterweight the balancing does not need."""
    at = ", ".join(f"{v:.6g}" for v in com)
    note = (
        f"the counterweight on {link} is not needed: the balancing (g = 0, M' constant) "
        f"leaves the link's centre of mass where it is ([{at}] m in its frame), so the "
        f"counterweight sits at it and only adds {mass:.6g} kg and its inertia; it is kept "
        f"as specified: remove balance.counterweights.{link} for a lighter arm"
    )
    field = f"balance.counterweights.{link}"
    warn(diagnostic(state.spec.path, state.spec.source_map, field, note))
    return note


def _infeasible(state: ArmState, equations: list[sp.Expr]) -> DesignError:
    arm = state.spec.arm
    prismatic = [lk for lk in arm.links if lk.kind == "prismatic"]
    where = f"mechanism.links.{prismatic[0].name}" if prismatic else "mechanism.gravity"
    return DesignError(
        [
            diagnostic(
                state.spec.path,
                state.spec.source_map,
                where,
                "no centres of mass make the gravity term g(q) vanish: a prismatic joint "
                "must be orthogonal to gravity (or parallel to it, a constant load); "
                "change the joint's axis (alpha of the link before it) or mechanism.gravity",
            )
        ]
    )
