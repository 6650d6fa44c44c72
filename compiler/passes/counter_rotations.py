"""Synthesis pass: complete shaking force and moment balancing the conventional way,
counterweights and then counter-rotating discs geared to the links.

1. The counterweights cancel the shaking force (the generic counterweight synthesis of
   `compiler.passes.counterweights`). A disc's mass rides on its carrier as a point mass
   at its axle: for the force balance (and the angular momentum) it is folded into the
   carrier body.
2. The angular momentum of the force-balanced mechanism about the origin, built from the
   IR by `compiler.model.planar_symbolic`, is H = sum_k C_k omega_k with constant C_k
   (the configuration-dependent parts carry the mass moments that the counterweights
   cancel; they are evaluated and must vanish). Each disc adds I_d omega_d, omega_d =
   carrier omega + ratio * (relative angular velocity of its drive). The shaking moment
   vanishes for every motion when the coefficient of every omega_k vanishes: a linear
   system in the discs' axial inertias, solved exactly (sympy). H is then zero, not only
   constant: the design is reactionless at any input speed and acceleration.

Default arrangement (no `discs` in the spec), taken from the leaves of the mechanism
towards the ground: for each link k whose coefficient C_k is nonzero, one disc on the
body at k's joint towards ground (ground for a link pivoted to ground; the link at the
outer joint of a floating coupler; the link a tree link hangs from), coaxial with that
joint and driven by it so that it turns at 2 omega_carrier - omega_k (ratio -1 relative
to the joint: one external gear pair) when C_k > 0; when C_k < 0, a disc turning with
link k (ratio +1, a flywheel fixed to it: no gear). A disc on a moving carrier adds
2 I_d to its carrier's coefficient, which that carrier's own disc then absorbs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import sympy as sp

from compiler.errors import DesignError
from compiler.ir.config import CounterRotationConfig, CounterweightRequest, DiscRequest
from compiler.ir.derivation import Derivation, DesignValue, Equation, Step, SymbolInfo
from compiler.ir.mechanism import GROUND, CounterRotation, Mechanism
from compiler.ir.stages import COUNTERWEIGHTS, Stage
from compiler.ir.texnames import latex_symbol
from compiler.model.momentum import DiscInertia, Unknown, fold_disc_masses
from compiler.model.planar_symbolic import (
    AngularMomentum,
    angular_momentum,
    largest_varying,
    split_identity_residual,
)
from compiler.passes.base import PassOrderError, State
from compiler.passes.counterweights import synthesize
from compiler.passes.force_system import _floats, _solve_linear, _Underdetermined
from compiler.passes.momentum_solve import Conditions, meets, stack, states_of
from compiler.passes.off_line_centre import raise_off_line_centre
from compiler.symbolic.planar import Symbols

ZERO_REL = 1e-10  # a coefficient below this fraction of the largest needs no disc
VARYING_REL = 1e-9  # configuration-dependent residue allowed after force balancing
AGREE_REL = 1e-9  # the synthesis' and the symbolic disc inertias, relative to the largest


def gear_pairs(d: CounterRotation) -> int:
    """Gear meshes that realise a disc's drive: none for ratio +1 (the disc turns with the
    driven body: fix it there), one external pair for a negative ratio, an external pair
    and an idler (two meshes) for a positive one."""
    if d.ratio == 1.0:
        return 0
    return 1 if d.ratio < 0 else 2


def _placed(mech: Mechanism, r: DiscRequest) -> CounterRotation:
    return CounterRotation(
        name=r.name,
        carrier=r.carrier,
        position=mech.body(r.carrier).point(r.at),
        ratio=r.ratio,
        inertia=0.0,
        mass=r.mass,
        drive_joint=r.drive_joint,
        drive_disc=r.drive_disc,
    )


def _fresh(mech: Mechanism, stem: str) -> str:
    taken = {b.name for b in mech.bodies} | {j.name for j in mech.joints}
    taken |= {d.name for d in mech.counter_rotations}
    name = stem
    while name in taken:
        name += "_"
    return name


def default_arrangement(mech: Mechanism, mass: float) -> tuple[CounterRotation, ...]:
    """Discs (inertia 0, to be solved) by the rule of the module docstring, from the
    coefficients of the force-balanced mechanism `mech` without discs."""
    sy = Symbols()
    am = angular_momentum(fold_disc_masses(mech), sy)
    vals = _floats(sy.values())
    k = {b: float(c.xreplace(vals)) for b, c in am.coefficients.items()}
    tree = am.tree
    scale = max((abs(v) for v in k.values()), default=0.0)
    # towards ground: (carrier, joint) of each body with its own angular velocity
    up: dict[str, tuple[str, str]] = dict(tree.parent)
    for b, (j1, _) in tree.split.items():
        up[b] = (mech.joint(j1).other(b), j1)
    depth: dict[str, int] = {}

    def level(b: str) -> int:
        if b == GROUND or b not in up:
            return 0
        if b not in depth:
            depth[b] = 1 + level(up[b][0])
        return depth[b]

    order = sorted(up, key=lambda b: (-level(b), list(up).index(b)))
    extra: dict[str, float] = {}
    discs: list[CounterRotation] = []
    out = mech
    for b in order:
        coeff = k[b] + extra.get(b, 0.0)
        if abs(coeff) <= ZERO_REL * scale:
            continue
        carrier, jn = up[b]
        j = mech.joint(jn)
        sign = -1.0 if coeff > 0 else 1.0  # effective ratio: relative rate of b to carrier
        ratio = sign if j.body_b == b else -sign
        inertia = coeff if coeff > 0 else -coeff
        if sign < 0:
            extra[carrier] = extra.get(carrier, 0.0) + 2 * inertia
        d = CounterRotation(
            name=_fresh(out, f"disc_{b}"),
            carrier=carrier,
            position=mech.body(carrier).point(j.point_on(carrier)),
            ratio=ratio,
            inertia=0.0,
            mass=mass,
            drive_joint=jn,
        )
        discs.append(d)
        out = replace(out, counter_rotations=out.counter_rotations + (d,))
    return tuple(discs)


def check_by_synthesis(balanced: Mechanism, exact: dict[str, float], scale: float) -> None:
    """The exact (symbolic) disc inertias against the momentum synthesis: solved by
    compiler/passes/momentum_solve.py (H = 0 for every motion, stacked at the drive's
    sampled states, DiscInertia unknowns of the momentum model, least squares), they must
    be `exact` to AGREE_REL of the largest coefficient, with no residual and no free
    unknown. The design keeps the exact values: where the model is symbolic the synthesis
    is solved exactly (issue 16 item 4); the least-squares values differ in the last bits."""
    us = tuple(Unknown(d.name, (DiscInertia(d.name),)) for d in balanced.counter_rotations)
    st = stack(balanced, states_of(balanced), us, Conditions(force=False, moment="any"))
    if st.undetermined and not st.failing and meets(st, [exact[u.name] for u in us], ["H_z"]):
        return  # the geometry leaves discs free (e.g. two pivots at one point): one of many
    out = {u.name: float(v) for u, v in zip(us, st.x, strict=True)}
    size = max([scale, *(abs(v) for v in exact.values())])
    worst = max((abs(out[n] - exact[n]) for n in out), default=0.0)
    if st.failing or st.undetermined or not worst <= AGREE_REL * size:
        raise PassOrderError(
            f"the momentum synthesis and the symbolic solution of the disc inertias differ "
            f"({worst:.3g} kg m^2; residual {st.residual}, free {st.undetermined})"
        )


@dataclass(frozen=True)
class DiscSolution:
    design: Mechanism
    steps: tuple[Step, ...]
    results: tuple[DesignValue, ...]
    symbols: tuple[SymbolInfo, ...]


def _field(default: bool, disc: str, key: str = "drive.ratio") -> str:
    return "balance.strategy" if default else f"balance.discs.{disc}.{key}"


def solve_discs(balanced: Mechanism, default: bool) -> DiscSolution:
    """Axial inertias of the discs of `balanced` (placed, inertia 0; `default`: placed by
    the default rule), which carries its counterweights."""
    if split_identity_residual() != 0:
        raise PassOrderError("split-link identity failed")
    model_mech = fold_disc_masses(balanced)
    sy0, am0, k0, scale, vary = _before_discs(balanced, model_mech)
    sy, am, sol, numeric = _disc_inertias(balanced, model_mech, default, scale)
    check_by_synthesis(balanced, numeric, scale)
    discs = tuple(replace(d, inertia=max(numeric[d.name], 0.0)) for d in balanced.counter_rotations)
    design = replace(balanced, counter_rotations=discs)
    steps = _steps(balanced, default, sy, am0, am, sol, max(vary.values(), default=0.0))
    results = _results(am0, k0, discs)
    symbols = tuple(sy0.info[k] for k in sorted(sy0.info)) + tuple(
        sy.info[k] for k in sorted(sy.info) if k not in sy0.info
    )
    return DiscSolution(design, steps, tuple(results), symbols)


def _before_discs(
    balanced: Mechanism, model_mech: Mechanism
) -> tuple[Symbols, AngularMomentum, dict[str, float], float, dict[str, float]]:
    """H of the force-balanced mechanism without discs: its coefficients (numeric), their
    scale, and the configuration-dependent parts, which must be round-off (no geared disc
    cancels them: a located error names the body)."""
    sy0 = Symbols()
    am0 = angular_momentum(replace(model_mech, counter_rotations=()), sy0)
    v0 = _floats(sy0.values())
    k0 = {b: float(c.xreplace(v0)) for b, c in am0.coefficients.items()}
    scale = max((abs(v) for v in k0.values()), default=0.0)
    vary = largest_varying(am0, v0)
    for b, v in vary.items():
        if v > VARYING_REL * max(scale, 1e-300):
            raise_off_line_centre(balanced, v)
            raise DesignError(
                [
                    balanced.diagnostic(
                        f"mechanism.bodies.{b}",
                        f"the angular momentum keeps a configuration-dependent coefficient of "
                        f"the angular velocity of {b} ({v:.3g} kg m^2) after force balancing, "
                        "which no geared disc cancels: the centres of mass of a floating "
                        "link must lie on the line of its joints, and a slider's on its pin",
                    )
                ]
            )
    return sy0, am0, k0, scale, vary


def _disc_inertias(
    balanced: Mechanism, model_mech: Mechanism, default: bool, scale: float
) -> tuple[Symbols, AngularMomentum, dict[sp.Symbol, sp.Expr], dict[str, float]]:
    """The disc inertias that make every coefficient of H vanish, solved (sympy) and
    evaluated; a located error when they are not determined, cannot cancel a coefficient,
    or would be negative."""
    placed = balanced
    sy = Symbols()
    unknown = {
        d.name: sy.get(
            f"I_{d.name}",
            latex_symbol("I", d.name),
            f"axial inertia of disc {d.name} (unknown)",
            None,
            "kg m^2",
        )
        for d in placed.counter_rotations
    }
    am = angular_momentum(model_mech, sy, {DiscInertia(n): s for n, s in unknown.items()})
    values = _floats(sy.values())
    unk = list(unknown.values())
    # coefficients without a disc term are checked below (numerically), not solved
    eqs = [am.coefficients[b] for b in am.omegas if am.coefficients[b].has(*unk)]
    try:
        sols = _solve_linear(eqs, unk)
    except _Underdetermined as e:
        free = sorted(n for n, s in unknown.items() if s in e.free)
        raise DesignError(
            [
                balanced.diagnostic(
                    _field(default, free[0], "drive"),
                    f"the inertias of disc(s) {', '.join(free)} are not determined: more "
                    "discs than independent angular velocities to cancel ("
                    + ", ".join(am.omegas)
                    + "); remove one or drive it from another joint",
                )
            ]
        ) from None
    sol = sols[0] if sols else {}
    numeric = {n: float(sol[s].xreplace(values)) for n, s in unknown.items() if s in sol}
    for b, c in am.coefficients.items():
        c = c.xreplace(sol).xreplace(values)
        left = float(c) if c.is_number else math.inf
        if abs(left) > 1e-9 * max(scale, 1e-300):
            raise DesignError(
                [
                    balanced.diagnostic(
                        "balance.discs" if not default else "balance.strategy",
                        "the discs cannot cancel the angular momentum: the coefficient of "
                        f"the angular velocity of {b} "
                        + (f"stays {left:.6g} kg m^2" if math.isfinite(left) else "is not met")
                        + f"; add a disc driven by a joint of {b}",
                    )
                ]
            )
    for d in placed.counter_rotations:
        i_d = numeric[d.name]
        if i_d < -1e-12 * max(scale, 1e-300):
            raise DesignError(
                [
                    balanced.diagnostic(
                        _field(default, d.name),
                        f"disc {d.name} would need a negative axial inertia "
                        f"({i_d:.6g} kg m^2) with ratio {d.ratio:g}: reverse the sign of its "
                        f"ratio (e.g. {-d.ratio:g}) or drive it from another joint",
                    )
                ]
            )
    return sy, am, sol, numeric


def _tree_text(am: AngularMomentum) -> str:
    return (
        "Bodies carried by revolute joints from ground: "
        + ", ".join(f"{b} (from {p} at {j})" for b, (p, j) in am.tree.parent.items())
        + ". "
        + (
            "Split (point masses at their joints, identity checked by sympy): "
            + ", ".join(f"{b} ({j1}, {j2})" for b, (j1, j2) in am.tree.split.items())
            + ". "
            if am.tree.split
            else ""
        )
        + (
            "Sliders lumped at their pins: "
            + ", ".join(f"{b} (at {j})" for b, (_, j, _) in am.tree.lumped.items())
            + "."
            if am.tree.lumped
            else ""
        )
    )


def _steps(
    placed: Mechanism,
    default: bool,
    sy: Symbols,
    am0: AngularMomentum,
    am: AngularMomentum,
    sol: dict[sp.Symbol, sp.Expr],
    varying_peak: float,
) -> tuple[Step, ...]:
    """The derivation: H before the discs, the discs' spins, the conditions, the solution."""
    unk = [sy.info[f"I_{d.name}"].symbol for d in placed.counter_rotations]
    h_sym = sy.get("H_O", "H_{O}", "angular momentum about the world origin", None, "kg m^2/s")
    kd = {
        b: sy.get(
            f"K_{b}",
            latex_symbol("K", b),
            f"coefficient of the angular velocity of {b} in H, discs included (must vanish)",
            None,
            "kg m^2",
        )
        for b in am.omegas
    }
    return (
        Step(
            "Angular momentum of the force-balanced mechanism",
            "`H` about the world origin, the sum of `m Im(conj(z) dz/dt) + I omega` over every "
            "mass. "
            + _tree_text(am)
            + " H is linear in the angular velocities; the coefficients below are its "
            "constant parts (before discs). The configuration-dependent parts carry the mass "
            "moments the counterweights cancel; evaluated, the largest is "
            f"`{varying_peak:.3g} kg m^2`.",
            tuple(
                Equation(
                    sy.get(
                        f"C_{b}",
                        latex_symbol("C", b),
                        f"coefficient of the angular velocity of {b} in H (no discs)",
                        None,
                        "kg m^2",
                    ),
                    am0.coefficients[b],
                )
                for b in am0.omegas
            ),
        ),
        Step(
            "Counter-rotating discs",
            "Absolute angular velocity of each disc: the carrier's angular velocity plus the "
            "ratio times the relative angular velocity of its drive."
            + (" Default arrangement (rule in docs/spec.md)." if default else ""),
            tuple(
                Equation(
                    sy.get(
                        f"omega_{d.name}",
                        latex_symbol(r"\omega", d.name),
                        f"angular velocity of disc {d.name}",
                        None,
                        "rad/s",
                    ),
                    am.disc_spin[d.name],
                )
                for d in placed.counter_rotations
            ),
        ),
        Step(
            "Moment balancing conditions",
            "With the discs, `H = sum_k K_k omega_k`; the shaking moment `dH/dt` vanishes for "
            "every motion when each coefficient `K_k` vanishes (then `H = 0`): one linear "
            "condition in the disc inertias per angular velocity.",
            (Equation(h_sym, sp.Add(*(kd[b] * w for b, w in am.omegas.items()))),)
            + tuple(Equation(kd[b], am.coefficients[b]) for b in am.omegas),
        ),
        Step(
            "Solved disc inertias",
            "The linear system solved for the axial inertias (sympy).",
            tuple(Equation(s, sp.factor_terms(sol[s])) for s in unk),
        ),
    )


def _results(
    am0: AngularMomentum, k0: dict[str, float], discs: tuple[CounterRotation, ...]
) -> list[DesignValue]:
    results: list[DesignValue] = [
        DesignValue(
            f"angular_momentum.coefficient.{b}",
            k0[b],
            "kg m^2",
            f"coefficient of the angular velocity of {b} in H before the discs",
        )
        for b in am0.omegas
    ]
    for d in discs:
        results.extend(
            [
                DesignValue(
                    f"disc.{d.name}.inertia", d.inertia, "kg m^2", f"axial inertia of {d.name}"
                ),
                DesignValue(
                    f"disc.{d.name}.ratio",
                    d.ratio,
                    "",
                    f"gear ratio of {d.name} (on {d.carrier}, driven by "
                    f"{d.drive_joint or d.drive_disc})",
                ),
            ]
        )
    results.append(
        DesignValue(
            "gear_pairs", float(sum(gear_pairs(d) for d in discs)), "", "gear meshes of the discs"
        )
    )
    return results


@dataclass(frozen=True)
class CounterRotationBalancing:
    """Counterweights for the shaking force, then discs (`settings.discs`, or the default
    arrangement with discs of `settings.disc_mass`) for the shaking moment."""

    settings: CounterRotationConfig
    counterweights: tuple[CounterweightRequest, ...]
    name: str = "counter-rotations"

    def apply(self, state: State) -> State:
        if not state.mechanism.dyads or not state.assembled:
            raise PassOrderError("counter-rotations need the topology and assembly passes")
        if state.derivation is not None:
            raise PassOrderError("the mechanism is already balanced")
        cfg = self.settings
        mech = state.mechanism
        requests = self.counterweights
        if cfg.discs:
            discs = tuple(_placed(mech, r) for r in cfg.discs)
        else:  # placed from the coefficients of the force-balanced mechanism
            bare, _ = synthesize(mech, requests)
            discs = default_arrangement(bare, cfg.disc_mass)
        placed = replace(mech, counter_rotations=discs)
        placed.verify()
        folded = fold_disc_masses(placed)
        forced, cw_deriv = synthesize(folded, requests)
        balanced = placed.with_counterweights(forced.counterweights, f"{mech.name}_balanced")
        ds = solve_discs(balanced, default=not cfg.discs)
        names = {s.symbol.name for s in cw_deriv.symbols}
        deriv = Derivation(
            strategy="counter-rotations",
            summary="Complete shaking force and moment balancing by counterweights and "
            "counter-rotating discs geared to the links (the conventional method).",
            symbols=tuple(
                sorted(
                    cw_deriv.symbols + tuple(s for s in ds.symbols if s.symbol.name not in names),
                    key=lambda s: s.symbol.name,
                )
            ),
            steps=cw_deriv.steps + ds.steps,
            results=cw_deriv.results + ds.results,
            comparisons=cw_deriv.comparisons,
        )
        original = state.original or mech
        # the design stage with counterweights only: the disc masses folded into their
        # carriers (the housings stay), no counter-rotation; force-balanced, not moment
        cw_only = replace(
            folded.with_counterweights(forced.counterweights, f"{mech.name}_counterweights"),
            counter_rotations=(),
        )
        stage = Stage(COUNTERWEIGHTS, "with counterweights", cw_only)
        return replace(
            state,
            mechanism=ds.design,
            original=original,
            derivation=deriv,
            stages=state.stages + (stage,),
        )
