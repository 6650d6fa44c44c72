"""Synthesis pass: what a design balanced at constant speed leaves under other motions,
and the disc that removes it (`balance.any_motion`).

A force-balanced design whose angular momentum is constant at constant input speed (the
Assur-group strategies) keeps H = c * crank speed: the builder of
`compiler.model.planar_symbolic` writes H = sum_k C_k omega_k with constant C_k, and
the remaining terms (the added group's) cancel through its kinematic identity, so c is
the crank's coefficient C_crank, symbolically; the pass evaluates c, checks along a turn
that H - c omega_crank vanishes (the engine's momentum of the design), and reports the
residual moment the spec's own motion law produces, c * max |crank acceleration|, next to
the original design's peak moment under the same law.

With `balance.any_motion: {disc: ...}`, one counter-rotating disc on the ground, geared to
the input joint (angular velocity rho * crank speed), adds I rho to the crank's
coefficient: H = (c + rho I) omega_crank = 0 for every motion when I = -c / rho (ratio
given, default -1) or rho = -c / I (inertia given). The design then claims the shaking
moment for any motion; its cost (the added inertia, the inertia reflected to the crank
I rho^2, the peak input torque under the law) is reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from compiler.errors import DesignError
from compiler.ir.config import AnyMotionConfig
from compiler.ir.derivation import DesignValue, Equation, Step, SymbolInfo
from compiler.ir.mechanism import GROUND, CounterRotation, Mechanism
from compiler.ir.texnames import latex_symbol
from compiler.kinematics import drive, solve
from compiler.model.dynamics import inertial, input_torque
from compiler.model.planar_symbolic import AngularMomentum, angular_momentum
from compiler.passes.base import PassOrderError, State
from compiler.symbolic.planar import Symbols
from compiler.symbolic.subs import floats as _floats

REST_REL = 1e-9  # |H - c omega| allowed, relative to |c omega|
LAW_SAMPLES = 720


def law_states(mech: Mechanism, n: int = LAW_SAMPLES) -> tuple[np.ndarray, ...]:
    """(t, theta, omega, alpha) of the input's law (the constant speed if it has none)."""
    im = mech.input
    return im.law.samples(im.angle0, im.speed, n)


def _peaks(mech: Mechanism, theta: np.ndarray, omega: np.ndarray, alpha: np.ndarray) -> tuple:
    mo = solve(mech, theta, omega, alpha)
    ine = inertial(mech, mo)
    return (
        float(np.max(np.abs(ine.force))),
        float(np.max(np.abs(ine.moment))),
        float(np.max(np.abs(input_torque(mech, mo)))),
        ine.angular_momentum,
    )


def _c_symbol(sy: Symbols, c: float) -> sp.Symbol:
    return sy.get("c_H", "c", "angular momentum per unit crank speed, `H = c omega`", c, "kg m^2")


def _drive_sign(mech: Mechanism) -> int:
    """d(relative angle of the input joint)/d(crank angle): +1 when the crank is body_b."""
    j = mech.joint(mech.input.joint)
    return 1 if j.body_b == mech.input.body else -1


@dataclass(frozen=True)
class AnyMotion:
    """The residual under the spec's law, and the disc of `balance.any_motion` (None: the
    design keeps its constant-speed claim)."""

    disc: AnyMotionConfig | None = None
    name: str = "any-motion"

    def apply(self, state: State) -> State:
        if state.derivation is None or state.original is None:
            raise PassOrderError("the any-motion pass runs after the moment balancing")
        mech, original = state.mechanism, state.original
        if len(mech.inputs) != 1:
            raise PassOrderError("the any-motion pass needs one input")
        im = mech.input
        crank = im.body
        sy = Symbols()
        am = angular_momentum(mech, sy)
        c_expr, c, c_own, rest = _crank_coefficient(mech, sy, am)
        t, th, om, al = law_states(mech)
        a_max = float(np.max(np.abs(al)))
        o_force, o_moment, o_torque, _ = _peaks(original, th, om, al)
        _, b_moment, b_torque, _ = _peaks(mech, th, om, al)
        c_sym = _c_symbol(sy, c)
        h_sym = sy.get("H_O", "H_{O}", "angular momentum about the world origin", None, "kg m^2/s")
        w_sym = am.omegas[crank]
        law_text = im.law.describe(im.speed)
        steps = [
            Step(
                "Angular momentum at any crank speed",
                "With the counterweights and the added group, `H = sum_k C_k omega_k` has "
                "constant coefficients, and the terms of the other links cancel through the "
                "added group's kinematic identity: along a constant-speed turn `|H - c omega|` "
                f"stays below `{rest:.3g} kg m^2/s`. So `H = c` times the crank speed: constant "
                "only while the crank speed is, and the frame receives c times the crank "
                f"acceleration. `c = {c:.6g} kg m^2`, of which the crank with its counterweight "
                f"contributes `{c_own:.6g} kg m^2` (the rest: the links it carries, through "
                f"their masses at its joints). Under the spec's law ({law_text}) the "
                f"crank acceleration reaches `{a_max:.6g} rad/s^2`: residual moment "
                f"`c max|alpha| = {c * a_max:.6g} N m` (the engine's peak: `{b_moment:.6g} N m`), "
                f"against `{o_moment:.6g} N m` of the original design under the same law.",
                (Equation(c_sym, c_expr), Equation(h_sym, c_sym * w_sym)),
            )
        ]
        results = _law_values(
            c, c_expr, c_own, a_max, law_text, (o_force, o_moment, o_torque), b_torque
        )
        symbols: list[SymbolInfo] = [sy.info[k] for k in sorted(sy.info)]
        cfg = self.disc
        if cfg is not None:
            mech, more_steps, more_results, more_symbols = _add_disc(
                mech, cfg, c, c_expr, w_sym, th, om, al, b_torque
            )
            steps += more_steps
            results += more_results
            symbols += more_symbols
        deriv = state.derivation
        known = {s.symbol.name for s in deriv.symbols}
        extra = {s.symbol.name: s for s in symbols if s.symbol.name not in known}
        derivation = replace(
            deriv,
            symbols=tuple(
                sorted(deriv.symbols + tuple(extra.values()), key=lambda s: s.symbol.name)
            ),
            steps=deriv.steps + tuple(steps),
            results=deriv.results + tuple(results),
        )
        return replace(state, mechanism=mech, derivation=derivation)


def _crank_coefficient(
    mech: Mechanism, sy: Symbols, am: AngularMomentum
) -> tuple[sp.Expr, float, float, float]:
    """c of `H = c omega` (symbolic and numeric), the crank's own part of it, and the
    largest |H - c omega| along a constant-speed turn (a located error unless it is
    round-off: the design is not moment-balanced at constant speed)."""
    im = mech.input
    crank = im.body
    values = _floats(sy.values())
    c_expr = am.coefficients[crank]
    c = float(c_expr.xreplace(values))
    # the crank's own part (its body and counterweight): the other bodies' masses zero
    others = {
        sy.info[f"m_{b.name}"].symbol: 0
        for b in mech.moving_bodies
        if b.name != crank and f"m_{b.name}" in sy.info
    }
    c_own = float(c_expr.xreplace(others).xreplace(values))
    # H - c omega along a constant-speed turn (the engine's momentum, discs included)
    theta = drive.cycle(mech, LAW_SAMPLES)
    h = inertial(mech, solve(mech, theta)).angular_momentum
    rest = float(np.max(np.abs(h - c * im.speed)))
    if rest > REST_REL * max(abs(c * im.speed), 1e-300):
        raise DesignError(
            [
                mech.diagnostic(
                    "balance.strategy",
                    f"the angular momentum is not c * crank speed (|H - c w| reaches "
                    f"{rest:.3g} kg m^2/s): the design is not moment-balanced at constant "
                    "speed",
                )
            ]
        )
    return c_expr, c, c_own, rest


def _law_values(
    c: float,
    c_expr: sp.Expr,
    c_own: float,
    a_max: float,
    law_text: str,
    original: tuple[float, float, float],
    torque_without: float,
) -> list[DesignValue]:
    """c, its crank part, and what the spec's law leaves: the residual moment, the original
    design's peaks (force, moment, input torque) and the input torque without a disc."""
    o_force, o_moment, o_torque = original
    b_torque = torque_without
    return [
        DesignValue(
            "angular_momentum.c",
            c,
            "kg m^2",
            "`H = c omega` with `omega` the crank speed (before any disc), "
            f"`c = {sp.sstr(c_expr)}`",
        ),
        DesignValue(
            "angular_momentum.c_crank",
            c_own,
            "kg m^2",
            "the part of c of the crank and its counterweight alone",
        ),
        DesignValue(
            "law.max_crank_acceleration", a_max, "rad/s^2", f"under the spec's law: {law_text}"
        ),
        DesignValue(
            "law.residual_moment",
            c * a_max,
            "N m",
            "`c max |alpha|` (`alpha` the crank acceleration): the moment balanced at constant "
            "speed leaves",
        ),
        DesignValue("law.original_peak_moment", o_moment, "N m", "original design, under the law"),
        DesignValue("law.original_peak_force", o_force, "N", "original design, under the law"),
        DesignValue("law.original_peak_input_torque", o_torque, "N m", "original, under the law"),
        DesignValue(
            "law.peak_input_torque_without_disc", b_torque, "N m", "under the law, no disc"
        ),
    ]


def _add_disc(
    mech: Mechanism,
    cfg: AnyMotionConfig,
    c: float,
    c_expr: sp.Expr,
    w_sym: sp.Symbol,
    th: np.ndarray,
    om: np.ndarray,
    al: np.ndarray,
    torque_without: float,
) -> tuple[Mechanism, list[Step], list[DesignValue], list[SymbolInfo]]:
    im = mech.input
    joint = mech.joint(im.joint)
    at = cfg.at or joint.point_on(GROUND)
    sign = _drive_sign(mech)
    sy = Symbols()
    i_sym = sy.get(
        f"I_{cfg.name}", latex_symbol("I", cfg.name), "axial inertia of the disc", None, "kg m^2"
    )
    r_sym = sy.get(
        f"rho_{cfg.name}",
        latex_symbol(r"\rho", cfg.name),
        "gear ratio of the disc to the input joint",
        None,
        "",
    )
    c_sym = _c_symbol(sy, c)
    k_expr = c_sym + sign * r_sym * i_sym  # the crank's coefficient with the disc
    inertia, ratio, solved, target = _disc_size(mech, cfg, c, sign, k_expr, (i_sym, r_sym))
    position = mech.body(GROUND).point(at)
    disc = CounterRotation(cfg.name, GROUND, position, ratio, inertia, cfg.mass, im.joint)
    design = replace(mech, counter_rotations=(*mech.counter_rotations, disc))
    # the disc from the builder: its spin and the crank's coefficient with it
    _check_cancelled(design, c)
    # H along the law with the disc (the engine: discs included) and the cost
    _, peak_moment, torque, h = _peaks(design, th, om, al)
    h_peak = float(np.max(np.abs(h)))
    omega_disc = sy.get(
        f"omega_{cfg.name}",
        latex_symbol(r"\omega", cfg.name),
        f"angular velocity of disc {cfg.name}",
        None,
        "rad/s",
    )
    k_sym = sy.get(
        "K_H",
        "K",
        "coefficient of the crank speed in H with the disc (must vanish)",
        None,
        "kg m^2",
    )
    steps = [
        Step(
            "A counter-rotating disc for any motion",
            f"A disc on the ground at {at}, geared to the input joint {im.joint}: it turns at "
            f"`rho` times the crank speed and adds `I rho` to the crank's coefficient. `H = 0` for "
            "every motion when the coefficient vanishes"
            + (
                " (inertia given, ratio solved)."
                if cfg.inertia is not None
                else " (ratio given, inertia solved)."
            )
            + f" Along the law, with the disc, `|H|` stays below `{h_peak:.3g} kg m^2/s` and the "
            f"peak shaking moment below `{peak_moment:.3g} N m` (the engine).",
            (
                Equation(omega_disc, sign * r_sym * w_sym),
                Equation(k_sym, k_expr),
                Equation(target, solved),
                Equation(target, sp.Float(ratio if target is r_sym else inertia, 15)),
            ),
        )
    ]
    results = _disc_values(cfg.name, im.joint, inertia, ratio, torque, torque_without)
    symbols = [sy.info[k] for k in sorted(sy.info)]
    return design, steps, results, symbols


def _disc_size(
    mech: Mechanism,
    cfg: AnyMotionConfig,
    c: float,
    sign: int,
    k_expr: sp.Expr,
    syms: tuple[sp.Symbol, sp.Symbol],
) -> tuple[float, float, sp.Expr, sp.Symbol]:
    """The disc's inertia and ratio (one given, the other solved so that the crank's
    coefficient vanishes), the solved expression and the symbol it is solved for."""
    i_sym, r_sym = syms
    field = "balance.any_motion.disc"
    if cfg.inertia is not None:
        inertia = cfg.inertia
        ratio = -c / (sign * inertia)
        solved, target = sp.solve(k_expr, r_sym)[0], r_sym
    else:
        ratio = cfg.ratio if cfg.ratio is not None else -1.0
        inertia = -c / (sign * ratio)
        solved, target = sp.solve(k_expr, i_sym)[0], i_sym
        if inertia <= 0:
            raise DesignError(
                [
                    mech.diagnostic(
                        f"{field}.ratio",
                        f"the disc would need a negative axial inertia ({inertia:.6g} kg m^2) "
                        f"with ratio {ratio:g}: reverse the sign of the ratio (e.g. {-ratio:g})",
                    )
                ]
            )
    return inertia, ratio, solved, target


def _check_cancelled(design: Mechanism, c: float) -> None:
    """The disc, from the momentum builder, cancels the crank's coefficient (a compiler
    check: the sizing and the builder agree)."""
    im = design.input
    sy2 = Symbols()
    am2 = angular_momentum(design, sy2)
    v2 = _floats(sy2.values())
    k_num = float(am2.coefficients[im.body].xreplace(v2))
    scale = max(abs(c), 1e-300)
    if abs(k_num) > 1e-12 * scale:
        raise AssertionError(f"the disc leaves {k_num:.3g} kg m^2 of the crank's coefficient")


def _disc_values(
    name: str, joint: str, inertia: float, ratio: float, torque: float, torque_without: float
) -> list[DesignValue]:
    return [
        DesignValue("any_motion.disc.inertia", inertia, "kg m^2", f"axial inertia of {name}"),
        DesignValue("any_motion.disc.ratio", ratio, "", f"gear ratio of {name} to {joint}"),
        DesignValue(
            "any_motion.reflected_inertia",
            inertia * ratio * ratio,
            "kg m^2",
            "the disc's inertia reflected to the crank, `I rho^2` (added inertia)",
        ),
        DesignValue("law.peak_input_torque", torque, "N m", "under the law, with the disc"),
        DesignValue(
            "any_motion.torque_increase",
            torque / torque_without - 1.0 if torque_without > 0 else math.inf,
            "",
            "relative increase of the peak input torque under the law by the disc",
        ),
    ]
