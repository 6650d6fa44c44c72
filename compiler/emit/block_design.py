"""Emitters of a compiled Scott-Russell block: one SDFormat model per design stage,
design.json (what `balance verify` reads) and derivation.tex (the conditions, the
values, and the comparison with the conventional solution of the slider-crank with
a != 0)."""

from __future__ import annotations

import json
import math
from typing import Any

from compiler.block.block_compile import CompiledBlock
from compiler.emit.escape import fmt_exact, latex_escape, latex_paragraph
from compiler.emit.latex_summary import VERDICT
from compiler.emit.sdf import render_system
from compiler.emit.system_sketch import LEGEND, SKETCH_PREAMBLE, sketch_figure


def _x(v: float) -> float:
    return float(fmt_exact(v))


def _num(v: float) -> str:
    return "0" if v == 0 else f"{v:.6g}"


def design_document(c: CompiledBlock) -> dict[str, Any]:
    spec = c.loaded.spec
    return {
        "tool": "balance-compiler",
        "kind": "scott-russell-block",
        "spec": {"name": spec.name, "description": spec.description, "inputs": c.loaded.raw},
        "design": {
            "strategy": spec.balance.strategy,
            "claims": ["shaking_force", "shaking_moment_any_motion"],
            "values": {k: _x(v) for k, v in c.values.items()},
            "counter_rotations": [],
            "counter_rotation_count": 0,
        },
        "conventional": c.conventional,
        "verification": {
            "models": {s: f"{s}.sdf" for s in c.systems},
            "inputs": ["O"],
            "drive": {
                "law": "tabulated",
                "t": [_x(v) for v in c.t],
                "position": [[_x(v) for v in row] for row in c.q],
                "rate": [[_x(v) for v in row] for row in c.v],
                "acceleration": [[_x(v) for v in row] for row in c.a],
            },
            "random_states": {
                "draws": spec.verify.random_states,  # type: ignore[union-attr]
                "spread": spec.verify.spread,  # type: ignore[union-attr]
                "seed": spec.verify.seed,
            },
            "tolerance": spec.verify.tolerance,
        },
    }


def render_derivation(c: CompiledBlock) -> str:
    spec = c.loaded.spec
    v = c.values
    sr = c.block
    (m1, m2, m3), (r1, r2), (c1, c2) = sr.m, sr.r, sr.rcw
    ll = sr.length
    eq75_2 = -(m2 * r2 + m3) / c2
    eq75_1 = -(m1 * r1 + m2 + eq75_2 + m3) / c1
    left = sr.i_s1 + (m1 * r1**2 + eq75_1 * c1**2 + m2 + eq75_2 + m3) * ll**2
    eq79_corrected = left - (m2 * r2**2 + eq75_2 * c2**2 + m3) * ll**2
    eq79_printed = left - (m2 * r2**2 + eq75_1 * c1**2 + m3) * ll**2
    conv = c.conventional
    if conv is None:
        comparison = "The spec names no conventional design to compare with.\n"
    else:
        discs = ", ".join(
            f"{latex_escape(d['disc'])} on {latex_escape(d['carrier'])} geared to joint "
            f"{latex_escape(str(d['driver_joint']))} "
            f"(${_num(d['axial_inertia'])}\\,\\mathrm{{kg\\,m^{{2}}}}$)"
            for d in conv["counter_rotations"]
        )
        cws = sum(x["mass"] for x in conv["counterweights"])
        comparison = f"""\\section{{Comparison with the conventional solution}}
The same crank and masses with the guide offset by ${_num(conv["offset"])}\\,\\mathrm{{m}}$
($a \\neq 0$) and a rod of ${_num(conv["rod_length"])}\\,\\mathrm{{m}}$, balanced completely by the
conventional strategy
(counterweights and geared counter-rotations, compiled by the linkage pipeline):

\\begin{{center}}
\\begin{{tabular}}{{@{{}}l r r@{{}}}}
\\toprule
 & Scott-Russell ($a = 0$) & conventional ($a \\neq 0$) \\\\
\\midrule
counterweights & 2 (${_num(v["m_cw1"] + v["m_cw2"])}\\,\\mathrm{{kg}}$) &
{len(conv["counterweights"])} (${_num(cws)}\\,\\mathrm{{kg}}$) \\\\
counter-rotations & 0 & {len(conv["counter_rotations"])} \\\\
gear pairs & 0 & {conv["gear_pairs"]} \\\\
added disc inertia ($\\mathrm{{kg\\,m^{{2}}}}$) & 0 & ${_num(conv["added_inertia"])}$ \\\\
\\bottomrule
\\end{{tabular}}
\\end{{center}}

Discs of the conventional design: {discs}.
"""
    kgm2 = "$\\mathrm{kg\\,m^{2}}$"
    sketch = "\n".join(
        sketch_figure(
            [c.systems["original"], c.systems["balanced"]],
            "The original (left) and the balanced block (right) at the initial crank angle, to "
            "one scale, seen along z: the crank, the rod, the slider on its guide and the "
            "counterweights. " + LEGEND,
        )
    )
    return f"""\\documentclass[11pt]{{article}}
\\usepackage[a4paper,margin=2.2cm]{{geometry}}
\\usepackage{{amsmath}}
\\usepackage{{booktabs}}
{SKETCH_PREAMBLE}
\\begin{{document}}
\\begin{{center}}
{{\\Large\\bfseries {latex_escape(spec.name)}: the Scott-Russell block}}\\par\\smallskip
{{\\small balance-compiler}}
\\end{{center}}

\\section*{{Summary for review}}
{sketch}
\\textbf{{What was balanced, and how.}} A Scott-Russell linkage ($a = 0$, crank and rod of
equal length): two counterweights cancel the shaking force, and the rod, turning at
$-\\dot\\theta$ with the inertia $I_{{S2}}$ below, cancels the crank's angular momentum,
so the frame receives neither force nor moment for any motion, without a counter-rotating
disc or a gear.

\\medskip\\noindent\\textbf{{Added parts and the inertia condition:}}
\\begin{{center}}\\small
\\begin{{tabular}}{{@{{}}l l r l@{{}}}}
\\toprule
part & on & value & unit \\\\
\\midrule
counterweight $m_{{cw1}}$ & crank $AB$ & ${_num(v["m_cw1"])}$ & $\\mathrm{{kg}}$ \\\\
counterweight $m_{{cw2}}$ & rod $BC$ & ${_num(v["m_cw2"])}$ & $\\mathrm{{kg}}$ \\\\
inertia $I_{{S2}}$ & rod $BC$ & ${_num(v["I_S2"])}$ & {kgm2} \\\\
\\bottomrule
\\end{{tabular}}
\\end{{center}}

\\noindent {VERDICT}

\\clearpage
{latex_paragraph(spec.description)}

\\section{{Derivation}}
Crank $AB$ at $\\theta$, rod $BC$ at $-\\theta$ ($a = 0$,
$l_{{AB}} = l_{{BC}} = {_num(ll)}\\,\\mathrm{{m}}$),
slider $C = 2 l \\cos\\theta$. The linear momentum and the angular momentum about $A$ of
every mass are linear in $m_{{cw1}}$, $m_{{cw2}}$ and the rod's inertia $I_{{S2}}$; both
vanish at every state (random crank angles and rates) for

\\begin{{center}}
\\begin{{tabular}}{{@{{}}l r l l@{{}}}}
\\toprule
unknown & value & unit & closed form \\\\
\\midrule
$m_{{cw1}}$ & ${_num(v["m_cw1"])}$ & $\\mathrm{{kg}}$ & eq. (75): ${_num(eq75_1)}$ \\\\
$m_{{cw2}}$ & ${_num(v["m_cw2"])}$ & $\\mathrm{{kg}}$ & eq. (75): ${_num(eq75_2)}$ \\\\
$I_{{S2}}$ & ${_num(v["I_S2"])}$ & {kgm2} & eq. (79), corrected: ${_num(eq79_corrected)}$ \\\\
\\bottomrule
\\end{{tabular}}
\\end{{center}}

\\noindent The difference with the paper: eq. (79) as printed has $m_{{cw1}} r_{{cw1}}^2$ in the
rod's term, which gives ${_num(eq79_printed)}$~{kgm2}; the rod carries $m_{{cw2}}$, and with
$m_{{cw2}} r_{{cw2}}^2$ (as eq. 86 has it) the closed form agrees with the solved value.

No counter-rotation: the rod turns at $-\\dot\\theta$, so its inertia cancels the crank's
angular momentum (the inertia condition).

{comparison}\\end{{document}}
"""


def block_artifacts(c: CompiledBlock) -> dict[str, str]:
    out = {f"{s}.sdf": render_system(m, s) for s, m in c.systems.items()}
    out["plant.py"] = render_block_plant(c.loaded.spec.name, c.systems, ["O"])
    out["design.json"] = json.dumps(design_document(c), indent=2, ensure_ascii=True) + "\n"
    out["derivation.tex"] = render_derivation(c)
    return out


def render_block_plant(name: str, systems: dict[str, Any], inputs: list[str]) -> str:
    """plant.py: SAP runs of every stage along the tabulated drive (design.json)."""
    from compiler.emit.templates import render

    mass = max(sum(b.mass for b in m.bodies) for m in systems.values())
    wn = 2 * math.pi * 30.0  # rad/s: the slides track well above the motion's bandwidth
    p = mass * wn**2
    d = 2 * 0.7 * math.sqrt(p * mass)
    return render(
        "block_plant.py.j2",
        name=name,
        models=tuple(systems),
        inputs=list(inputs),
        gains=(float(f"{p:.3g}"), float(f"{d:.3g}")),
        time_step=1e-4,
    )
