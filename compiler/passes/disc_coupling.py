"""Pass: the statically balanced arm coupled with its counter-rotating discs (section 2.3,
Orsino's subsystem coupling, eqs. 2-13).

The discs' relative angles follow the joints: q_disc = q_k (a belt from joint k) or
ratio * q_other (a gear from another disc), so q_moving = C q_arm with a constant C (the
paper writes C for body-frame quasi-velocities, where it depends on q and brings the
C' term of eq. 12; in joint coordinates that term is zero). Then M' = C^T M C,
v' = C^T v and g' = C^T g. Ratios the spec leaves to solve are symbols (beta_j for disc j).
Each coefficient of M' and g' gets the static balancing's centres of mass substituted and
is brought to one fraction, term by term.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import sympy as sp

from compiler.ir import names
from compiler.ir.arm_design import CoefficientMap, CoupledModel
from compiler.passes.arm_roundoff import Settle, arm_sizes
from compiler.passes.arm_state import ArmState
from compiler.symbolic.coefficients import exact


def ratio_symbol(index: int) -> sp.Symbol:
    return sp.Symbol(f"beta_{index}", real=True)


@dataclass(frozen=True)
class DiscCouplingPass:
    name: str = "disc-coupling"

    def apply(self, state: ArmState) -> ArmState:
        t0 = time.perf_counter()
        model = state.need_model()
        statics = state.need_statics()
        arm = state.spec.arm
        n = len(arm.links)
        ratios: dict[str, sp.Symbol] = {}
        factor: dict[str, sp.Expr] = {}
        for j, d in enumerate(arm.discs, start=n + 1):
            if d.gear_from is not None:
                if d.ratio is None:
                    ratios[d.name] = ratio_symbol(j)
                    factor[d.name] = ratios[d.name]
                else:
                    factor[d.name] = exact(d.ratio)
        axle_of = {names.disc_axle(d.name): d for d in arm.discs}
        C = sp.zeros(len(model.moving), n)
        for r, joint in enumerate(model.moving):
            if joint in model.joints:
                C[r, model.joints.index(joint)] = 1
                continue
            k: sp.Expr = sp.Integer(1)
            d = axle_of[joint]
            while d.gear_from is not None:
                k = k * factor[d.name]
                d = arm.disc(d.gear_from)
            assert d.belt_from is not None
            C[r, model.joints.index(d.belt_from)] = k
        rows = range(len(model.moving))
        sol = statics.solution
        settle = Settle(arm_sizes(arm, model))

        def reduce(pairs: list[tuple[sp.Expr, CoefficientMap]]) -> CoefficientMap:
            out = {}
            keys = sorted({k for f, m in pairs if f != 0 for k in m})
            for key in keys:
                parts = [
                    f * t.xreplace(sol)
                    for f, m in pairs
                    if f != 0 and key in m
                    for t in sp.Add.make_args(m[key])
                ]
                v = settle(parts)
                if v != 0:
                    out[key] = v
            return out

        mass = tuple(
            tuple(
                reduce(
                    [
                        (C[k, a] * C[m, b], model.mass[k][m])
                        for k in rows
                        for m in rows
                        if C[k, a] != 0 and C[m, b] != 0
                    ]
                )
                for b in range(n)
            )
            for a in range(n)
        )
        gravity = tuple(
            reduce([(C[k, a], model.gravity[k]) for k in rows if C[k, a] != 0]) for a in range(n)
        )
        coupled = CoupledModel(coupling=C, ratios=ratios, mass=mass, gravity=gravity)
        seconds = {**state.seconds, self.name: time.perf_counter() - t0}
        return replace(state, coupled=coupled, seconds=seconds)
