"""Pass: the balanced arm as built, checked numerically.

The design of the previous passes becomes a multibody system: each link with its own mass
and centre (as specified) and its principal inertias changed by what the requirements
ask of the lumped link, its counterweights welded at the solved positions, every disc on
its carrier with the solved gear ratios. The original is the arm as specified (no
counterweights, no discs). Then the balanced system goes through the spatial back end
with numbers only: M' = C^T M C must have off-diagonal and configuration-dependent
coefficients below `tolerance` of its diagonal, and g' no configuration-dependent
coefficient (relative to m g times the arm's reach). The symbolic derivation assumed the
lumped links' principal axes along the DH frames; a counterweight off those axes is what
this check would catch (an infeasible design, exit 2).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np

from compiler.errors import DesignError, diagnostic
from compiler.ir.arm_design import ArmDesign, DecouplingCheck
from compiler.ir.multibody import Inertia, MultibodySystem
from compiler.model.spatial import spatial_model
from compiler.passes.arm_state import ArmState
from compiler.passes.arm_structure import LinkMass, PlacedCounterweight, build_system
from compiler.symbolic.trigpoly import TrigPoly

_FIELDS = ("inertia.ixx", "inertia.iyy", "inertia.izz")


def decoupling_figures(system: MultibodySystem) -> DecouplingCheck:
    """Off-diagonal, variation and gravity variation of M' and g' of `system`, from the
    spatial back end with numbers only (disc angles as free coordinates)."""
    sm = spatial_model(system)
    kin = {i for k, i in sm._index.items() if k.startswith(("cos:", "sin:", "q:"))}
    C, _ = system.coupling_matrix()
    M = sm.mass_matrix_poly
    g = sm.gravity_poly
    n = C.shape[1]
    rows = range(C.shape[0])

    def reduce(pairs: list[tuple[float, TrigPoly]]) -> TrigPoly:
        out = sm.const(0.0)
        for f, p in pairs:
            if f:
                out = out + p * f
        return out

    Mp = [
        [reduce([(C[k, a] * C[m, b], M[k][m]) for k in rows for m in rows]) for b in range(n)]
        for a in range(n)
    ]
    gp = [reduce([(C[k, a], g[k]) for k in rows]) for a in range(n)]

    def split(p: TrigPoly) -> tuple[float, float]:
        const, var = 0.0, 0.0
        for mono, c in p.terms.items():
            if any(mono[i] for i in kin):
                var = max(var, abs(c))
            else:
                const += c
        return const, var

    diag = tuple(split(Mp[a][a])[0] for a in range(n))
    dmin = min(abs(d) for d in diag) or 1.0
    off = max(
        (
            max((abs(c) for c in Mp[a][b].terms.values()), default=0.0)
            for a in range(n)
            for b in range(n)
            if a != b
        ),
        default=0.0,
    )
    variation = max(split(Mp[a][a])[1] / abs(diag[a] or 1.0) for a in range(n))
    reach = max(
        1e-300,
        max(float(np.linalg.norm(b.pose.position)) for b in system.bodies),
    )
    weight = sum(b.mass for b in system.bodies) * max(float(np.linalg.norm(system.gravity)), 1e-300)
    gvar = max(split(p)[1] for p in gp) / (weight * reach)
    return DecouplingCheck(off / dmin, variation, gvar, diag)


@dataclass(frozen=True)
class ArmRealisationPass:
    name: str = "arm-realisation"

    def apply(self, state: ArmState) -> ArmState:
        t0 = time.perf_counter()
        model = state.need_model()
        dec = state.need_decoupling()
        arm = state.spec.arm
        masses = {}
        for lk in arm.links:
            lumped = dec.lumped_inertia[lk.name]
            before = (lumped.ixx, lumped.iyy, lumped.izz)
            after = [dec.values[model.symbol(lk.name, f)] for f in _FIELDS]
            moments = [m + (a - b) for m, a, b in zip(lk.moments, after, before, strict=True)]
            masses[lk.name] = LinkMass(lk.mass, lk.com, Inertia(*moments))
        discs = []
        for d in arm.discs:
            jx, jy, jz = (dec.values[model.symbol(d.name, f)] for f in _FIELDS)
            discs.append(replace(d, moments=(jx, jy, jz)))
        built = replace(arm, discs=tuple(discs))
        cws = tuple(
            PlacedCounterweight(c.link, c.mass, c.position, arm.counterweight(c.link).radius)  # type: ignore[union-attr]
            for c in dec.counterweights
        )
        ratios = dict(dec.ratio_values)
        balanced = build_system(built, f"{arm.name}_balanced", masses, cws, ratios)
        balanced.verify()
        original = build_system(arm, f"{arm.name}_original", with_discs=False)
        original.verify()
        check = decoupling_figures(balanced)
        tol = state.spec.verify.tolerance
        worst = max(check.off_diagonal, check.variation, check.gravity_variation)
        if not math.isfinite(worst) or worst > tol:
            raise DesignError(
                [
                    diagnostic(
                        state.spec.path,
                        state.spec.source_map,
                        "balance",
                        "the balanced arm as built is not decoupled (spatial back end, "
                        f"numbers only): off-diagonal {check.off_diagonal:.3g}, variation "
                        f"{check.variation:.3g}, gravity variation "
                        f"{check.gravity_variation:.3g} (limit {tol:g}); a counterweight "
                        "off the link's principal axes adds products of inertia: move the "
                        "link's centre of mass onto a DH axis",
                    )
                ]
            )
        seconds = {**state.seconds, self.name: time.perf_counter() - t0}
        design = ArmDesign(original, balanced, check, seconds)
        return replace(state, design=design, seconds=seconds)
