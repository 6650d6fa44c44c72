"""design.json of a serial arm: inputs, every derived value (symbolic, as sympy text, and
numeric) and what `balance verify DIR` needs (the claim decoupled_dynamics, the models,
the random-state parameters, the tolerance, the constant loads the design allows).

Same layout and number rules as the linkages' design.json (compiler.emit.design_json).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import sympy as sp

from compiler.emit.arm_numbers import tidy
from compiler.emit.design_json import SCHEMA_VERSION, _dumps, _num, _plain
from compiler.emit.report import TOOL, tool_version
from compiler.emit.tex_prose import plain
from compiler.ir import names
from compiler.ir.arm import SerialArm
from compiler.ir.arm_design import Decoupling, StaticBalance

if TYPE_CHECKING:
    from compiler.pipeline import ArmCompileResult

Json = dict[str, Any]


def _expr(e: sp.Expr) -> str:
    return sp.sstr(tidy(e, 12), order="lex")


def _vec(v: tuple[float, float, float] | list[float]) -> list[float]:
    return [_num(x) for x in v]


def arm_document(result: ArmCompileResult) -> Json:
    spec = result.spec
    st = result.state
    model = st.need_model()
    dec = st.need_decoupling()
    arm = spec.arm
    symbols = [
        {
            "symbol": str(s.symbol),
            "body": s.body,
            "field": s.field,
            "meaning": plain(s.meaning),
            "unit": s.unit,
            "value": _num(dec.values[s.symbol]),
        }
        for s in model.symbols
    ]
    return {
        "tool": {"name": TOOL, "version": tool_version()},
        "schema_version": SCHEMA_VERSION,
        "spec": {"name": spec.name, "description": spec.description, "inputs": _plain(spec.inputs)},
        "design": {
            "strategy": spec.strategy,
            "claims": list(result.claims),
            "kind": "serial-arm",
            "joints": list(arm.joints),
            "symbols": symbols,
            "static_balancing": _static_balancing(st.need_statics(), dec),
            "discs": _discs(arm, dec),
            "requirements": [
                {
                    "symbol": str(r.symbol),
                    "condition": f"{r.symbol} = {_expr(r.value)}",
                    "given": _num(r.given),
                    "required": _num(r.required),
                    "practicality": r.practicality,
                    "judgement": plain(r.judgement),
                }
                for r in dec.requirements
            ],
            "decoupled": {
                lk.joint: {"k": _num(kv), "k_symbolic": _expr(k), "constant_load": _num(ld)}
                for lk, k, kv, ld in zip(arm.links, dec.k, dec.k_values, dec.loads, strict=True)
            },
            "symbolic_check": _symbolic_check(result),
        },
        "verification": _verification(result),
    }


def _static_balancing(statics: StaticBalance, dec: Decoupling) -> Json:
    return {
        "conditions": len(statics.equations),
        "centres_of_mass": {str(k): _expr(v) for k, v in statics.solution.items()},
        "inertia_coupling_centres": {str(k): _expr(v) for k, v in dec.com_requirements.items()},
        "lumped_centres_of_mass": {n: _vec(c) for n, c in dec.com.items()},
        "counterweights": [
            {
                "link": c.link,
                "name": names.counterweight_link(c.link),
                "mass": _num(c.mass),
                "position": _vec(c.position),
                **({} if c.needed else {"needed": False, "note": c.note}),
            }
            for c in dec.counterweights
        ],
    }


def _discs(arm: SerialArm, dec: Decoupling) -> Json:
    """Each disc's carrier, axle and drive (a belt, or a gear with its ratio, solved or
    given)."""
    discs = {}
    for d in arm.discs:
        if d.belt_from is not None:
            drive: Json = {"belt": d.belt_from}
        else:
            ratio = dec.ratio_values.get(d.name, d.ratio)
            drive = {
                "gear": d.gear_from,
                "ratio": _num(ratio if ratio is not None else 0.0),
                "solved": d.name in dec.ratios,
            }
            if d.name in dec.ratios:
                drive["ratio_symbolic"] = _expr(dec.ratios[d.name])
        discs[d.name] = {"carrier": d.carrier, "axle": names.disc_axle(d.name), **drive}
    return discs


def _symbolic_check(result: ArmCompileResult) -> Json:
    assert result.state.design is not None
    check = result.state.design.check
    return {
        "off_diagonal": "below 1e-12"
        if check.off_diagonal < 1e-12
        else _num(check.off_diagonal, 3),
        "variation": "below 1e-12" if check.variation < 1e-12 else _num(check.variation, 3),
        "gravity_variation": "below 1e-12"
        if check.gravity_variation < 1e-12
        else _num(check.gravity_variation, 3),
    }


def _verification(result: ArmCompileResult) -> Json:
    """What `balance verify DIR` reads: the models, samples, tolerance, gravity, the
    constant loads the design allows, the step response."""
    spec = result.spec
    arm = spec.arm
    dec = result.state.need_decoupling()
    loads = {lk.joint: _num(load) for lk, load in zip(arm.links, dec.loads, strict=True) if load}
    return {
        "models": {"original": "original.sdf", "balanced": "balanced.sdf"},
        "samples": spec.verify.samples,
        "seed": spec.verify.seed,
        "tolerance": spec.verify.tolerance,
        "joints": list(arm.joints),
        "gravity": _vec(arm.gravity),
        "constant_loads": loads,
        "step": {
            "joint": arm.joints[spec.verify.step_joint],
            "size": _num(spec.verify.step),
            "duration": _num(spec.verify.duration),
        },
    }


def render_arm_design(result: ArmCompileResult) -> str:
    return _dumps(arm_document(result)) + "\n"
