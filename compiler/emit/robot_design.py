"""Emitters of a compiled robot: one SDFormat model per design stage, design.json (the
design record and what `balance verify` reads: the legs' drive as exact doubles)
and derivation.tex (the conditions, the values next to the paper's, the discs)."""

from __future__ import annotations

import json
import math
from typing import Any

from compiler.emit.escape import fmt, fmt_exact, latex_escape, latex_paragraph
from compiler.emit.latex_summary import VERDICT
from compiler.emit.sdf import render_system
from compiler.emit.system_sketch import LEGEND, SKETCH_PREAMBLE, sketch_figure
from compiler.emit.tex import math_unit, turn_degrees
from compiler.emit.tex_prose import plain, prose
from compiler.robots.compile import CompiledRobot
from compiler.robots.idler_loop import UNKNOWNS as IDLER_UNKNOWNS
from compiler.robots.references import CONVENTIONAL_COUNTER_ROTATIONS, REFERENCES
from compiler.robots.scott_russell_legs import UNKNOWNS as SR_UNKNOWNS

UNITS = {"m": "kg", "I": "kg m^2"}
MEANING = {
    "m_cw1": "counterweight on each leg cylinder",
    "m_cw2": "counterweight on each leg rod",
    "m_cw5": "counterweight on idler link 5",
    "m_cw6": "counterweight on idler link 6",
    "I_cr1": "disc on the base at each `A_i`, geared to joint `A_i`",
    "I_cr2": "disc on link 6 at P, geared to joint P",
    "I_cr3": "disc on link 5 at F, geared to joint F",
    "I_cr4": "disc on the base at E, geared to joint E",
    "sr:m_cw1": "counterweight on each Scott-Russell link 1 (A-B)",
    "sr:m_cw2": "counterweight on each Scott-Russell link 2 (B-C)",
    "sr:m_cw3": "counterweight on each piston",
    "sr:m_cw4": "counterweight on each cylinder",
    "sr:I_S2": "axial inertia of each link 2 (the inertia condition)",
    "sr:I_cr": "disc on the base at each `A_i`, geared to joint `A_i`",
}
HOUSINGS = {
    "idler-loop": "Derived with the discs' housings (their mass at P and F), and with "
    "massless discs as the paper assumes; the difference and the reason are of the latter.",
    "scott-russell-legs": "The discs sit on the base: their masses do not move, and both "
    "derived columns agree.",
}
TITLE = {
    "idler-loop": "reactionless 3-RPR with an idler loop",
    "scott-russell-legs": "reactionless 3-RPR with Scott-Russell legs",
}


def _unknowns(c: CompiledRobot) -> tuple[str, ...]:
    return SR_UNKNOWNS if c.loaded.spec.balance.strategy == "scott-russell-legs" else IDLER_UNKNOWNS


def _meaning(c: CompiledRobot, k: str) -> str:
    sr = c.loaded.spec.balance.strategy == "scott-russell-legs"
    return MEANING[f"sr:{k}" if sr else k]


def _x(v: float) -> float:
    return float(fmt_exact(v))


def discs(c: CompiledRobot) -> list[dict[str, Any]]:
    """Every counter-rotation of the balanced model: carrier, driver joint, ratio, inertia."""
    sysb = c.systems["balanced"]
    out = []
    for cp in sysb.couplings:
        j = sysb.joint(cp.follower)
        disc = j.child
        out.append(
            {
                "disc": disc,
                "carrier": j.parent,
                "driver_joint": cp.leader,
                "ratio": cp.multiplier,
                "axial_inertia": _x(sysb.body(disc).inertia.izz),
                "mass": _x(sysb.body(disc).mass),
            }
        )
    return out


def _comparison(c: CompiledRobot) -> list[dict[str, Any]]:
    ref = c.loaded.spec.balance.reference
    if ref == "none":
        return []
    return [
        {
            "quantity": q,
            "derived": _x(c.values[q]),
            "derived_massless_discs": _x(c.values_massless_discs[q]),
            "paper": printed,
            "unit": unit,
            "relative_difference": _x((c.values_massless_discs[q] - printed) / printed),
            "reason": plain(reason),
        }
        for q, printed, unit, reason in REFERENCES[ref]
    ]


def design_document(c: CompiledRobot) -> dict[str, Any]:
    d = c.drive
    spec = c.loaded.spec
    return {
        "tool": "balance-compiler",
        "kind": "planar-parallel-robot",
        "spec": {"name": spec.name, "description": spec.description, "inputs": c.loaded.raw},
        "design": {
            "strategy": spec.balance.strategy,
            "claims": ["shaking_force", "shaking_moment_any_motion"],
            "values": {k: _x(c.values[k]) for k in _unknowns(c)},
            "residual_below": 1e-12 if c.residual < 1e-12 else float(f"{c.residual:.1e}"),
            "counter_rotations": discs(c),
            "counter_rotation_count": len(discs(c)),
            "conventional_counter_rotation_count": CONVENTIONAL_COUNTER_ROTATIONS,
        },
        "comparisons": _comparison(c),
        "verification": {
            "models": {s: f"{s}.sdf" for s in c.systems},
            "inputs": [f"slide{i + 1}" for i in range(3)],
            "drive": {
                "law": "tabulated",
                "t": [_x(v) for v in d.t],
                "position": [[_x(v) for v in row] for row in d.travel],
                "rate": [[_x(v) for v in row] for row in d.rate],
                "acceleration": [[_x(v) for v in row] for row in d.accel],
            },
            "random_states": {
                "draws": spec.verify.random_states,
                "spread": spec.verify.spread,
                "seed": spec.verify.seed,
            },
            "tolerance": spec.verify.tolerance,
        },
    }


def render_design(c: CompiledRobot) -> str:
    return json.dumps(design_document(c), indent=2, ensure_ascii=True) + "\n"


def _num(v: float, digits: int = 6) -> str:
    if v == 0:
        return "0"
    return f"{v:.{digits}g}"


def _symbol(name: str) -> str:
    """m_cw1 -> m_{cw1} (the unknowns' names are fixed identifiers)."""
    base, sub = name.split("_", 1)
    return base + "_{" + sub + "}"


HOW = {
    "idler-loop": "Counterweights on the legs and on an added idler loop cancel the shaking "
    "force; counter-rotating discs geared to joints of the legs and of the loop cancel the "
    "angular momentum, so the base receives neither force nor moment for any motion.",
    "scott-russell-legs": "Each leg is a Scott-Russell linkage whose links balance one another; "
    "counterweights cancel the shaking force and one disc per leg, on the base, cancels the "
    "angular momentum: the base receives neither force nor moment for any motion.",
}


def _unit(text: str) -> str:
    return f"${math_unit(text)}$" if math_unit(text) else latex_escape(text)


def _residual(x: float) -> str:
    return "below $10^{-12}$" if x < 1e-12 else f"${fmt(x, 2)}$"


def render_derivation(c: CompiledRobot) -> str:
    spec = c.loaded.spec
    rows = "\n".join(
        f"${_symbol(k)}$ & {prose(_meaning(c, k))} & "
        f"${_num(c.values[k])}$ & {_unit(UNITS[k[0]])} \\\\"
        for k in _unknowns(c)
    )
    disc_rows = "\n".join(
        f"{latex_escape(x['disc'])} & {latex_escape(x['carrier'])} & "
        f"{latex_escape(x['driver_joint'])} & ${fmt(x['ratio'], 6)}$ & "
        f"${_num(x['axial_inertia'])}$ \\\\"
        for x in discs(c)
    )
    comp = _comparison(c)
    comp_rows = "\n".join(
        f"${_symbol(x['quantity'])}$ & ${_num(x['derived'])}$ & "
        f"${_num(x['derived_massless_discs'])}$ & ${_num(x['paper'])}$ & "
        f"${100 * x['relative_difference']:+.2f}\\,\\%$ \\\\"
        for x in comp
    )
    reasons = "\n".join(
        f"\\item[${_symbol(q)}$] {prose(reason)}"
        for q, _, _, reason in REFERENCES.get(spec.balance.reference, ())
        if reason
    )
    comparison = (
        "\\section{Comparison with the paper}\n"
        f"{HOUSINGS[spec.balance.strategy]}\n\n"
        "\\begin{center}\\begin{tabular}{@{}l r r r r@{}}\n\\toprule\n"
        "quantity & derived & massless discs & paper & difference \\\\\n"
        "\\midrule\n"
        f"{comp_rows}\n\\bottomrule\n\\end{{tabular}}\\end{{center}}\n\n"
        "The differences, explained:\n\\begin{description}\n"
        f"{reasons}\n\\end{{description}}\n"
        if comp
        else "The spec names no paper reference to compare with.\n"
    )
    w0, wf = c.trajectory.waypoints[0], c.trajectory.waypoints[-1]
    sketch = "\n".join(
        sketch_figure(
            [c.systems["balanced"]],
            "The balanced robot at the first pose of its trajectory, seen along z: the base "
            "pivots A1 to A3, each leg a cylinder and a rod joined by a prismatic joint, the "
            "platform, and the parts the balancing added. " + LEGEND,
        )
    )
    return f"""\\documentclass[11pt]{{article}}
\\usepackage[a4paper,margin=2.2cm]{{geometry}}
\\usepackage{{amsmath}}
\\usepackage{{booktabs}}
{SKETCH_PREAMBLE}
\\begin{{document}}
\\begin{{center}}
{{\\Large\\bfseries {latex_escape(spec.name)}: {TITLE[spec.balance.strategy]}}}\\par\\smallskip
{{\\small balance-compiler}}
\\end{{center}}

\\section*{{Summary for review}}
{sketch}
\\textbf{{What was balanced, and how.}} {HOW[spec.balance.strategy]}
The design claims no shaking force and no shaking moment for any motion.

\\medskip\\noindent\\textbf{{Added parts}} (each solved so that the momenta vanish at every
state; relative residual {_residual(c.residual)}):

\\begin{{center}}\\small
\\begin{{tabular}}{{@{{}}l l r l@{{}}}}
\\toprule
unknown & element & value & unit \\\\
\\midrule
{rows}
\\bottomrule
\\end{{tabular}}
\\end{{center}}

\\noindent {len(discs(c))} counter-rotations, each geared to the relative angle of its driver
joint with ratio $-1$ (a conventional reactionless 3-RPR has {CONVENTIONAL_COUNTER_ROTATIONS}).

\\medskip\\noindent {VERDICT}

\\clearpage
{latex_paragraph(spec.description)}

\\section{{Derivation}}
The linear momentum $\\mathbf{{L}}$ and the angular momentum $H_O$ of every mass of the
robot (legs, platform, the added links, counterweights, counter-rotation discs and
their housings) are linear in the unknown counterweight masses and disc inertias at any
state. The robot transmits no force and no moment to its base for every motion iff
$\\mathbf{{L}} = 0$ and $H_O = 0$ at every state: the unknowns solve these equations at
{64} random states (platform poses near the initial one, random platform twists, inverse
kinematics of the legs and the idler), and the residual must vanish
(relative residual {_residual(c.residual)}).

\\begin{{tabular}}{{@{{}}l l r l@{{}}}}
\\toprule
unknown & element & value & unit \\\\
\\midrule
{rows}
\\bottomrule
\\end{{tabular}}

\\section{{Counter-rotations}}
{len(discs(c))} counter-rotations (a conventional reactionless 3-RPR:
{CONVENTIONAL_COUNTER_ROTATIONS}); each is a disc geared to the relative angle of its
driver joint (ratio $-1$: on a moving carrier it turns at $2\\omega_c - \\omega_d$).

\\begin{{tabular}}{{@{{}}l l l r r@{{}}}}
\\toprule
disc & carrier & driver joint & ratio & axial inertia ($\\mathrm{{kg\\,m^{{2}}}}$) \\\\
\\midrule
{disc_rows}
\\bottomrule
\\end{{tabular}}

{comparison}
\\section{{Trajectory}}
From $(x, y, \\varphi) = ({_num(w0.x)}\\,\\mathrm{{m}}, {_num(w0.y)}\\,\\mathrm{{m}},
{_num(turn_degrees(math.degrees(w0.phi)))}^\\circ)$ to $({_num(wf.x)}, {_num(wf.y)},
{_num(turn_degrees(math.degrees(wf.phi)))}^\\circ)$ in ${_num(wf.t - w0.t)}\\,\\mathrm{{s}}$ through
{len(c.trajectory.waypoints)} waypoints, fifth-order law between them (eqs. 70--71);
every pose checked for reach, stroke and singularity.
\\end{{document}}
"""


def render_robot_plant(name: str, systems: dict[str, Any], inputs: list[str]) -> str:
    """plant.py: SAP runs of every stage along the tabulated drive (design.json)."""
    from compiler.emit.templates import render

    mass = max(sum(b.mass for b in m.bodies) for m in systems.values())
    wn = 2 * math.pi * 30.0  # rad/s: the slides track well above the motion's bandwidth
    p = mass * wn**2
    d = 2 * 0.7 * math.sqrt(p * mass)
    return render(
        "robot_plant.py.j2",
        name=name,
        models=tuple(systems),
        inputs=list(inputs),
        gains=(float(f"{p:.3g}"), float(f"{d:.3g}")),
        time_step=1e-4,
    )


def robot_artifacts(c: CompiledRobot) -> dict[str, str]:
    out = {f"{s}.sdf": render_system(sysm, s) for s, sysm in c.systems.items()}
    out["plant.py"] = render_robot_plant(
        c.loaded.spec.name, c.systems, [f"slide{i + 1}" for i in range(3)]
    )
    out["design.json"] = render_design(c)
    out["derivation.tex"] = render_derivation(c)
    return out
