"""derivation.tex of a serial arm: the values templates/derivation_arm.tex.j2 prints, in the
paper's sequence: the arm (DH table, inertial data, discs), the model M q'' + v + g = u,
static balancing (g = 0), the coupled model with the discs (M' = C^T M C, v' = C^T v,
g' = C^T g), the conditions (gear ratios, then the requirements that remain for v' = 0,
with their practicality), the decoupled constants k_i and the design table.

The template holds the document (derivation_base.tex.j2 its frame, shared with every kind);
this module only prepares what it prints: text as plain strings (escaped by the template
environment), numbers through `math_number`, mathematics through `AlignedPrinter` from the
passes' records (symbols carry their LaTeX names), long sums broken over the rows of an
aligned block, so that no line of the file is longer than TeX's buffer allows.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

import sympy as sp

from compiler.emit.escape import latex_paragraph
from compiler.emit.latex import _environment
from compiler.emit.report import tool_version
from compiler.emit.system_sketch import LEGEND, figure, view
from compiler.emit.tex import Tex, math_number, turn_degrees
from compiler.emit.tex_printer import AlignedPrinter
from compiler.emit.tex_prose import prose
from compiler.ir import names

if TYPE_CHECKING:
    from compiler.ir.arm import SerialArm
    from compiler.pipeline import ArmCompileResult

TEMPLATE = "derivation_arm.tex.j2"


def _names(result: ArmCompileResult) -> dict[sp.Symbol, str]:
    """The model's inertial symbols by their LaTeX names; the joint coordinates q1, q2, ...
    and the disc ratios beta_j print as sympy writes them (q_{1}, \\beta_{j})."""
    return {s.symbol: s.latex for s in result.state.need_model().symbols}


def _num(x: float) -> Tex:
    return Tex(math_number(x))


def _nums(xs: Iterable[float], angles: bool = False) -> Tex:
    """A vector's components; one below 1e-12 of the vector's length is round-off (the
    cosine of 90 degrees in a joint axis) and printed as 0, as `tex.vector` does."""
    xs = tuple(xs)
    if angles:
        return Tex(", ".join(_deg(x) for x in xs))
    floor = 1e-12 * math.hypot(*xs)
    return Tex(", ".join(_num(0.0 if abs(x) <= floor else x) for x in xs))


def _deg(rad: float) -> Tex:
    """An angle in degrees, in one turn [0, 360)."""
    return _num(turn_degrees(math.degrees(rad)))


def _small(x: float) -> dict[str, object]:
    return {"tiny": x < 1e-12, "value": Tex(math_number(x, 3))}


def _links(arm: SerialArm) -> tuple[bool, list[dict[str, object]]]:
    """The DH table's rows when every link was given by a DH row, else the bodies' and
    joints' (pose of the link frame, joint axis and point in the base frame)."""
    dh = all(lk.dh is not None for lk in arm.links)
    rows: list[dict[str, object]] = []
    for i, lk in enumerate(arm.links, start=1):
        row: dict[str, object] = {
            "i": i,
            "name": lk.name,
            "mass": _num(lk.mass),
            "joint": lk.joint,
            "kind": lk.kind,
        }
        if lk.dh is not None and dh:
            r = lk.dh
            row |= {"a": _num(r.a), "alpha": _deg(r.alpha), "d": _num(r.d)}
            row["theta"] = _deg(r.theta)
        else:
            row |= {"position": _nums(lk.position), "rpy": _nums(lk.rpy, angles=True)}
            row |= {"axis": _nums(lk.joint_axis), "at": _nums(lk.joint_at)}
        rows.append(row)
    return dh, rows


def _discs(result: ArmCompileResult) -> list[dict[str, object]]:
    arm = result.spec.arm
    dec = result.state.need_decoupling()
    out = []
    for j, d in enumerate(arm.discs, start=len(arm.links) + 1):
        if d.belt_from is not None:
            drive = f"belt from {d.belt_from}"
            how = f"belt from {d.belt_from}: its angle relative to the carrier is `q_k`"
        else:
            drive = f"gear from {d.gear_from}"
            how = f"gear from {d.gear_from}: the ratio times that disc's relative angle"
        ratio = dec.ratio_values.get(d.name)
        out.append(
            {
                "body": j,
                "name": d.name,
                "carrier": d.carrier,
                "drive": drive,
                "how": Tex(prose(how)),
                "axle": names.disc_axle(d.name),
                "ratio": None if ratio is None else _num(ratio),
            }
        )
    return out


def _parts(result: ArmCompileResult, printer: AlignedPrinter) -> dict[str, object]:
    """The added counterweights and the inertia requirements, as the summary, the
    conditions and the design table print them."""
    st = result.state
    dec = st.need_decoupling()
    model = st.need_model()
    counterweights = [
        {
            "link": c.link,
            "needed": c.needed,
            "mass": _num(c.mass),
            "position": _nums(c.position),
            "note": Tex(latex_paragraph(c.note[0].upper() + c.note[1:] + ".")) if c.note else "",
        }
        for c in dec.counterweights
    ]
    requirements = []
    for r in dec.requirements:
        info = model.info(r.symbol)
        requirements.append(
            {
                "field": info.field,
                "body": info.body,
                "given": _num(r.given),
                "required": _num(r.required),
                "practicality": r.practicality,
                "displays": printer.displays(r.symbol, r.value),
                "judgement": Tex(prose(f"{r.practicality}: {r.judgement}")),
            }
        )
    return {"counterweights": counterweights, "requirements": requirements}


def _constants(result: ArmCompileResult, printer: AlignedPrinter) -> list[dict[str, object]]:
    dec = result.state.need_decoupling()
    rows = zip(result.spec.arm.links, dec.k, dec.k_values, dec.loads, strict=True)
    return [
        {
            "i": i,
            "joint": lk.joint,
            "kind": lk.kind,
            "revolute": lk.kind == "revolute",
            "displays": printer.displays(printer.indexed("k", i), k),
            "value": _num(kv),
            "load": _num(load),
            "loaded": bool(load),
        }
        for i, (lk, k, kv, load) in enumerate(rows, start=1)
    ]


def _conditions(result: ArmCompileResult, printer: AlignedPrinter) -> dict[str, object]:
    """The model's gravity entries, the static-balancing solution, the coupling matrix,
    the constant off-diagonal entries of M' and the gear ratios that cancel them."""
    st = result.state
    model = st.need_model()
    statics = st.need_statics()
    coupled = st.need_coupled()
    dec = st.need_decoupling()
    gravity = []
    for row, joint in enumerate(model.moving):
        if joint in model.joints:
            g = sp.Add(*(c * _key(model, k) for k, c in model.gravity[row].items()))
            gravity += printer.displays(printer.indexed("g", model.joints.index(joint) + 1), g)
    solved = [d for u, e in statics.solution.items() for d in printer.displays(u, e)]
    for joint, load in statics.loads.items():
        solved += printer.displays(printer.indexed("g", joint), load)
    n = len(result.spec.arm.links)
    zero = (0,) * len(model.kin)
    off = [
        d
        for a in range(n)
        for b in range(a + 1, n)
        for d in printer.displays(
            printer.indexed("D'", f"{a + 1}{b + 1}"), coupled.mass[a][b].get(zero, sp.Integer(0))
        )
    ]
    ratios = [
        {
            "displays": printer.displays(coupled.ratios[disc], e),
            "symbol": printer.tex(coupled.ratios[disc]),
            "value": _num(dec.ratio_values[disc]),
        }
        for disc, e in dec.ratios.items()
    ]
    com = [d for u, e in dec.com_requirements.items() for d in printer.displays(u, e)]
    return {
        "gravity": gravity,
        "statics": {"count": len(statics.equations), "displays": solved},
        "coupling": printer.tex(coupled.coupling),
        "off_diagonal": off,
        "ratios": ratios,
        "com_requirements": com,
    }


def arm_derivation_context(result: ArmCompileResult) -> dict[str, object]:
    """Everything derivation_arm.tex.j2 prints: Tex values are LaTeX, str values text."""
    spec = result.spec
    assert result.state.design is not None
    check = result.state.design.check
    printer = AlignedPrinter(_names(result))
    systems = [result.original, result.balanced]
    caption = (
        "The original (left) and the balanced arm (right) at `q = 0`, to one scale, "
        f"{view(systems)}. {LEGEND}"
    )
    dh, links = _links(spec.arm)
    return {
        "name": spec.name,
        "version": tool_version(),
        "description": Tex(latex_paragraph(spec.description)),
        "sketch": figure(systems, Tex(prose(caption, wrap=False))),
        "dh": dh,
        "links": links,
        "discs": _discs(result),
        "constants": _constants(result, printer),
        "check": {
            "off_diagonal": _small(check.off_diagonal),
            "variation": _small(check.variation),
            "gravity": _small(check.gravity_variation),
        },
        **_parts(result, printer),
        **_conditions(result, printer),
    }


def render_arm_derivation(result: ArmCompileResult) -> str:
    """derivation.tex text of a serial arm: a standalone article (`latexmk -pdf`)."""
    return _environment().get_template(TEMPLATE).render(**arm_derivation_context(result))


def _key(model: object, key: tuple[int, ...]) -> sp.Expr:
    from compiler.symbolic.coefficients import key_expr

    m = model.model  # type: ignore[attr-defined]
    return key_expr(m, list(model.kin), key)  # type: ignore[attr-defined]
