"""derivation.tex of a serial arm, in the paper's sequence: the arm (DH table, inertial
data, discs), the model M q'' + v + g = u, static balancing (g = 0), the coupled model
with the discs (M' = C^T M C, v' = C^T v, g' = C^T g), the conditions (gear ratios, then
the requirements that remain for v' = 0, with their practicality), the decoupled constants
k_i and the design table.

Text is escaped with `latex_escape`/`latex_paragraph`; mathematics is printed by sympy
from the passes' records (symbols carry their LaTeX names); long sums are broken over
lines (aligned), so no line of the file is longer than TeX's buffer allows.
"""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING

import sympy as sp

from compiler.emit.arm_numbers import tidy
from compiler.emit.escape import fmt, latex_escape, latex_paragraph
from compiler.emit.latex_summary import VERDICT
from compiler.emit.system_sketch import LEGEND, SKETCH_PREAMBLE, sketch_figure, view
from compiler.emit.tex_prose import prose
from compiler.ir import names

if TYPE_CHECKING:
    from compiler.ir.arm import SerialArm
    from compiler.pipeline import ArmCompileResult

_LINE_WIDTH = 56  # printed characters (estimated) of one line of a long sum


def _names(result: ArmCompileResult) -> dict[sp.Symbol, str]:
    model = result.state.need_model()
    out = {s.symbol: s.latex for s in model.symbols}
    n = len(result.spec.arm.links)
    for j in range(n + 1, n + 1 + len(result.spec.arm.discs)):
        out[sp.Symbol(f"beta_{j}", real=True)] = f"\\beta_{{{j}}}"
    for i, q in enumerate(model.model.q, start=1):
        out[q] = f"q_{{{i}}}"
    return out


def _tex(e: sp.Expr, sn: dict[sp.Symbol, str]) -> str:
    return sp.latex(tidy(e), symbol_names=sn, order="lex")


def _equation(lhs: str, e: sp.Expr, sn: dict[sp.Symbol, str]) -> str:
    """`lhs = e` in an aligned block, a long sum split over lines; a long quotient as
    lhs = N / D with N and D each written out."""
    e = tidy(e)
    if _width(_tex(e, sn)) <= _LINE_WIDTH:
        return f"\\begin{{align*}}\n{lhs} &= {_tex(e, sn)}\n\\end{{align*}}"
    if e.has(sp.Float):  # approximate: written out term by term, no common denominator
        return _sum(lhs, sp.expand(e), sn, "")
    num, den = sp.fraction(sp.together(e))
    if den != 1 and _width(_tex(den, sn)) > _LINE_WIDTH // 3:
        return "\n".join(
            (
                f"\\[ {lhs} = N / D \\]",
                _sum("N", sp.expand(num), sn, ""),
                _sum("D", sp.expand(den), sn, ""),
            )
        )
    return _sum(lhs, sp.expand(num), sn, "" if den == 1 else _tex(den, sn))


def _sum(lhs: str, num: sp.Expr, sn: dict[sp.Symbol, str], den: str) -> str:
    """lhs = (1/den) (t1 + t2 + ...), about _LINE_WIDTH printed characters per line."""
    pre = f"\\frac{{1}}{{{den}}}\\bigl(" if den else ""
    post = "\\bigr)" if den else ""
    lines: list[str] = []
    line = ""
    used = _width(lhs) + _width(pre)
    for t in sp.Add.make_args(num):
        tt = _tex(t, sn)
        if line and used + _width(line) + _width(tt) > _LINE_WIDTH:
            lines.append(line)
            line, used = "", 0
        line = tt if not line else (f"{line} {tt}" if tt.startswith("-") else f"{line} + {tt}")
    lines.append(line)
    body = lines[0] + "".join(
        f" \\\\\n&\\quad {ln}" if ln.startswith("-") else f" \\\\\n&\\quad + {ln}"
        for ln in lines[1:]
    )
    return f"\\begin{{align*}}\n{lhs} &= {pre}{body}{post}\n\\end{{align*}}"


def _width(tex: str) -> int:
    """Printed characters of a LaTeX math string, roughly: commands that print nothing,
    braces, and sub-/superscript markers dropped."""
    return len(re.sub(r"\\left|\\right|\\quad|[{}\\_^ ]", "", tex))


def _num(x: float) -> str:
    return fmt(x, 6)


def render_arm_derivation(result: ArmCompileResult) -> str:
    spec = result.spec
    arm = spec.arm
    st = result.state
    statics = st.need_statics()
    coupled = st.need_coupled()
    dec = st.need_decoupling()
    assert st.design is not None
    sn = _names(result)
    n = len(arm.links)
    out: list[str] = [
        "\\documentclass[11pt]{article}",
        "\\usepackage[a4paper,margin=2.2cm]{geometry}",
        "\\usepackage{amsmath}",
        "\\usepackage{booktabs}",
        SKETCH_PREAMBLE,
        "\\allowdisplaybreaks",
        "\\begin{document}",
        "\\begin{center}",
        f"{{\\Large\\bfseries Decoupled dynamics of \\texttt{{{latex_escape(spec.name)}}}}}"
        "\\par\\smallskip",
        "{\\small balance-compiler}",
        "\\end{center}",
        *_summary(result),
        "\\clearpage",
        latex_paragraph(spec.description),
        "",
        "\\section{The arm}",
    ]
    out += _arm_table(arm)
    if arm.discs:
        out += ["Counter-rotating discs:", "\\begin{itemize}"]
        for j, d in enumerate(arm.discs, start=n + 1):
            if d.belt_from is not None:
                drive = f"belt from {d.belt_from}: its angle relative to the carrier is `q_k`"
            else:
                drive = f"gear from {d.gear_from}: the ratio times that disc's relative angle"
            out.append(
                f"\\item body {j}, {latex_escape(d.name)} on {latex_escape(d.carrier)}: "
                f"{prose(drive)} (axle {latex_escape(names.disc_axle(d.name))})"
            )
        out += ["\\end{itemize}", ""]
    out += [
        "\\section{Dynamic model}",
        "$M(q)\\,\\ddot q + v(q, \\dot q) + g(q) = u$ (eq. 1), from the spatial back end:",
        "every body's Jacobians in its own frame,",
        "$M = \\sum m\\,J_v^{\\mathsf T} J_v + J_\\omega^{\\mathsf T} I J_\\omega$, $v$ the",
        "Christoffel form of $M$, $g = \\partial V/\\partial q$. The entries of the gravity",
        "term, with every inertial parameter a symbol:",
    ]
    model = st.need_model()
    for row, joint in enumerate(model.moving):
        if joint not in model.joints:
            continue
        g = sp.Add(*(c * _key(model, k) for k, c in model.gravity[row].items()))
        out.append(_equation(f"g_{{{model.joints.index(joint) + 1}}}", g, sn))
    out += [
        "\\section{Static balancing}",
        "Every coefficient of $g$ by configuration monomial must vanish (a prismatic joint",
        "parallel to gravity keeps a constant load). The conditions are linear in the",
        f"centres of mass: {len(statics.equations)} coefficients give",
    ]
    for u, e in statics.solution.items():
        out.append(_equation(sn.get(u, str(u)), e, sn))
    for joint, load in statics.loads.items():
        out.append(_equation(f"g_{{\\mathrm{{{latex_escape(joint)}}}}}", load, sn))
    out.append(
        "Realised by counterweights: the lumped link (link and counterweight) has its centre\n"
        "at the solved point $c^\\star$ when the counterweight of mass $m_c$ sits at\n"
        "$((m_0 + m_c)\\,c^\\star - m_0 c_0) / m_c$ in the link frame\n"
        "($m_0$, $c_0$: the link's own)."
    )
    out += [
        latex_paragraph(c.note[0].upper() + c.note[1:] + ".")
        for c in dec.counterweights
        if not c.needed
    ]
    out += [
        "\\section{Coupling the discs}",
        "Orsino's subsystem coupling: $q_{\\mathrm{moving}} = C q$,",
        "$M' = C^{\\mathsf T} M C$, $v' = C^{\\mathsf T} v$, $g' = C^{\\mathsf T} g$",
        "($C$ constant in joint coordinates, so $\\dot C = 0$). The coupling matrix:",
    ]
    out.append(f"\\[ C = {_tex(coupled.coupling, sn)} \\]")
    out.append("The constant parts of the off-diagonal entries of $M'$:")
    zero = (0,) * len(model.kin)
    for a in range(n):
        for b in range(a + 1, n):
            e = coupled.mass[a][b].get(zero, sp.Integer(0))
            out.append(_equation(f"D'_{{{a + 1}{b + 1}}}", e, sn))
    out += ["\\section{Decoupling conditions}"]
    if dec.ratios:
        out.append("$M'$ diagonal: the gear ratios")
        for disc, e in dec.ratios.items():
            sym = coupled.ratios[disc]
            out.append(_equation(sn[sym], e, sn))
            out.append(f"\\[ {sn[sym]} = {_num(dec.ratio_values[disc])} \\]")
    if dec.com_requirements:
        out.append(latex_paragraph("Centres of mass the inertia coupling fixes:"))
        for u, e in dec.com_requirements.items():
            out.append(_equation(sn[u], e, sn))
    if dec.requirements:
        out.append(
            "$M'$ constant (so $v' = 0$): the conditions that remain, solved for principal "
            "inertias, each a design requirement:"
        )
        for r in dec.requirements:
            out.append(_equation(sn[r.symbol], r.value, sn))
            out.append(prose(f"{r.practicality}: {r.judgement}"))
    else:
        out.append("No condition remains: $v' = 0$ follows from $M'$ diagonal.")
    out += [
        "\\section{Decoupled model}",
        "$u_i = k_i\\,\\ddot q_i$ + (constant load): the decoupled constants",
    ]
    for i, (k, kv, load) in enumerate(zip(dec.k, dec.k_values, dec.loads, strict=True), 1):
        out.append(_equation(f"k_{{{i}}}", k, sn))
        line = f"\\[ k_{{{i}}} = {_num(kv)}"
        if load:
            line += f", \\quad \\text{{constant load }} {_num(load)}"
        out.append(line + " \\]")
    check = st.design.check
    out += [
        "\\section{Design}",
        "\\begin{center}\\begin{tabular}{lll}\\toprule",
        "quantity & value & unit \\\\ \\midrule",
    ]
    for c in dec.counterweights:
        pos = ", ".join(f"${_num(x)}$" for x in c.position)
        out.append(
            f"counterweight on {latex_escape(c.link)}{' (not needed)' * (not c.needed)} & "
            f"${_num(c.mass)}$ at ({pos}) & "
            "$\\mathrm{kg}$, $\\mathrm{m}$ \\\\"
        )
    for r in dec.requirements:
        info = model.info(r.symbol)
        out.append(
            f"{latex_escape(info.body)} {latex_escape(info.field)} & "
            f"${_num(r.given)} \\to {_num(r.required)}$ & $\\mathrm{{kg\\,m^{{2}}}}$ \\\\"
        )
    out += [
        "\\bottomrule\\end{tabular}\\end{center}",
        "Check of the balanced arm as built (spatial back end, numbers only, disc angles\n"
        "as free coordinates): largest off-diagonal coefficient of $M'$\n"
        f"{_small(check.off_diagonal)} of its diagonal, variation of the diagonal\n"
        f"{_small(check.variation)},\n"
        f"configuration-dependent gravity {_small(check.gravity_variation)}.",
        "\\end{document}",
        "",
    ]
    return "\n".join(out)


def _arm_table(arm: SerialArm) -> list[str]:
    """The DH table when every link was given by a DH row, else the bodies and joints."""
    rows = [lk.dh for lk in arm.links]
    if all(r is not None for r in rows):
        out = [
            "Standard Denavit--Hartenberg convention: frame $i$ is fixed to link $i$,",
            "$T_{i-1,i} = R_z(\\theta_i)\\,T_z(d_i)\\,T_x(a_i)\\,R_x(\\alpha_i)$; joint $i$ moves",
            "link $i$ about (revolute) or along (prismatic) the $z$ axis of frame $i-1$; $q_i$ is",
            "zero at the configuration below. Centres of mass and principal inertias are in the",
            "link's frame. Bodies are numbered as in the paper: links 1 to $n$, then the discs.",
            "Angles in degrees, in $[0^\\circ, 360^\\circ)$.",
            "\\begin{center}\\begin{tabular}{llrrrrrl}\\toprule",
            "$i$ & link & $a$ (m) & $\\alpha$ (deg) & $d$ (m) & $\\theta$ (deg) & mass (kg) & "
            "joint \\\\ \\midrule",
        ]
        for i, (lk, r) in enumerate(zip(arm.links, rows, strict=True), start=1):
            assert r is not None
            out.append(
                f"{i} & {latex_escape(lk.name)} & {_num(r.a)} & {_deg(r.alpha)} & {_num(r.d)} & "
                f"{_deg(r.theta)} & {_num(lk.mass)} & {latex_escape(lk.joint)} ({lk.kind}) \\\\"
            )
        return [*out, "\\bottomrule\\end{tabular}\\end{center}", ""]
    out = [
        "Links as bodies and joints: each link frame's pose in the base frame at the",
        "reference configuration (every $q_i$ zero; position, roll-pitch-yaw), and joint $i$,",
        "which moves link $i$ about (revolute) or along (prismatic) its axis through its point",
        "(base frame). Centres of mass and principal inertias are in the link's frame. Bodies",
        "are numbered links 1 to $n$, then the discs. Angles in degrees.",
        "\\begin{center}\\begin{tabular}{llllllr}\\toprule",
        "$i$ & link & position (m) & rpy (deg) & joint & axis, point (m) & mass (kg) "
        "\\\\ \\midrule",
    ]
    for i, lk in enumerate(arm.links, start=1):
        pos = ", ".join(_num(x) for x in lk.position)
        rpy = ", ".join(_deg(x) for x in lk.rpy)
        axis = ", ".join(_num(0.0 if abs(x) < 1e-12 else x) for x in lk.joint_axis)  # unit
        at = ", ".join(_num(x) for x in lk.joint_at)
        out.append(
            f"{i} & {latex_escape(lk.name)} & ${pos}$ & ${rpy}$ & {latex_escape(lk.joint)} "
            f"({lk.kind}) & ${axis}$; ${at}$ & ${_num(lk.mass)}$ \\\\"
        )
    return [*out, "\\bottomrule\\end{tabular}\\end{center}", ""]


def _small(x: float) -> str:
    return "below $10^{-12}$" if x < 1e-12 else f"${fmt(x, 3)}$"


def _deg(rad: float) -> str:
    """An angle of the DH table in degrees, in one turn [0, 360)."""
    d = math.degrees(rad) % 360.0
    return _num(0.0 if math.isclose(d, 360.0, abs_tol=1e-9) or abs(d) < 1e-9 else d)


def _summary(result: ArmCompileResult) -> list[str]:
    """Page 1: what was balanced and how, the added parts, the ratios and the constants
    k_i (the input torque per unit joint acceleration), the verdict of balance verify."""
    arm = result.spec.arm
    st = result.state
    dec = st.need_decoupling()
    n = len(arm.links)
    out = [
        "\\section*{Summary for review}",
        *sketch_figure(
            [result.original, result.balanced],
            "The original (left) and the balanced arm (right) at $q = 0$, to one scale, "
            + view([result.original, result.balanced])
            + ". "
            + LEGEND,
        ),
        f"\\textbf{{What was balanced, and how.}} The serial arm of {n} links is balanced so "
        "that its dynamics decouple: counterweights make the gravity term constant (static "
        "balancing), and counter-rotating discs, geared or belted to the links with the "
        "ratios below, make the mass matrix diagonal and constant. Each joint's input is then "
        "$u_i = k_i\\,\\ddot q_i$ plus a constant load: no joint feels another's motion.",
        "",
        "\\medskip\\noindent\\textbf{Added parts.}",
        "\\begin{center}\\small\\begin{tabular}{@{}l l l r@{}}\\toprule",
        "part & on & drive & value \\\\ \\midrule",
    ]
    for c in dec.counterweights:
        pos = ", ".join(_num(x) for x in c.position)
        out.append(
            f"counterweight & {latex_escape(c.link)} & -- & ${_num(c.mass)}\\,\\mathrm{{kg}}$ "
            f"at $({pos})\\,\\mathrm{{m}}$ \\\\"
        )
    for d in arm.discs:
        drive = (
            f"belt from {d.belt_from}" if d.belt_from is not None else f"gear from {d.gear_from}"
        )
        ratio = dec.ratio_values.get(d.name)
        value = f"ratio ${_num(ratio)}$" if ratio is not None else "ratio 1 (belt)"
        out.append(
            f"disc {latex_escape(d.name)} & {latex_escape(d.carrier)} & {latex_escape(drive)} & "
            f"{value} \\\\"
        )
    model = st.need_model()
    for r in dec.requirements:
        info = model.info(r.symbol)
        out.append(
            f"{latex_escape(info.field)} & {latex_escape(info.body)} & -- & "
            f"${_num(r.given)} \\to {_num(r.required)}\\,\\mathrm{{kg\\,m^{{2}}}}$ "
            f"({latex_escape(r.practicality)}) \\\\"
        )
    out += ["\\bottomrule\\end{tabular}\\end{center}", ""]
    out += [
        "\\noindent\\textbf{Result:} the decoupled constants (input torque or force per unit "
        "joint acceleration):",
        "\\begin{center}\\small\\begin{tabular}{@{}l l r r@{}}\\toprule",
        "joint & kind & $k_i$ & constant load \\\\ \\midrule",
    ]
    for lk, kv, load in zip(arm.links, dec.k_values, dec.loads, strict=True):
        rev = lk.kind == "revolute"
        k_unit, load_unit = ("kg\\,m^{2}", "N\\,m") if rev else ("kg", "N")
        out.append(
            f"{latex_escape(lk.joint)} & {lk.kind} & ${_num(kv)}\\,\\mathrm{{{k_unit}}}$ & "
            f"${_num(load)}\\,\\mathrm{{{load_unit}}}$ \\\\"
        )
    assert st.design is not None
    check = st.design.check
    out += [
        "\\bottomrule\\end{tabular}\\end{center}",
        "Check of the balanced arm as built: largest off-diagonal coefficient of $M'$ "
        f"{_small(check.off_diagonal)} of its diagonal, variation of the diagonal "
        f"{_small(check.variation)}, configuration-dependent gravity "
        f"{_small(check.gravity_variation)}.",
        "",
        "\\medskip\\noindent " + VERDICT,
        "",
    ]
    return out


def _key(model: object, key: tuple[int, ...]) -> sp.Expr:
    from compiler.symbolic.coefficients import key_expr

    m = model.model  # type: ignore[attr-defined]
    return key_expr(m, list(model.kin), key)  # type: ignore[attr-defined]
