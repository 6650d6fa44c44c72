"""derivation.tex: the derivation of a balanced design as a standalone LaTeX document.

Escape by default: the template environment's `finalize` runs `latex_escape` on every
value it prints, except `Tex` values, which are LaTeX this module produced itself (sympy
printer output, symbol names the passes built with `latex_symbol`, numbers from `fmt`,
TikZ coordinates). Plain text from the spec or the derivation can therefore never reach
the document unescaped, whatever the template does. Expressions are printed here, with
`DerivationPrinter`, never in the template; the template holds the document's layout and
the TikZ/pgfplots drawing vocabulary, and only loops over what this module prepares.

Output is byte-deterministic: no dates, every number through `fmt`, and the plotted data
quantised to 1e-6 of each curve's scale, so round-off of the kinematic model (the balanced
shaking force of a force-balanced mechanism) is drawn as zero, not as machine noise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache
from importlib import resources
from pathlib import Path

import jinja2
import numpy as np
import sympy as sp

from compiler.emit.escape import fmt, latex_escape, latex_paragraph
from compiler.emit.latex_sketch import _schematic
from compiler.emit.latex_summary import summary
from compiler.emit.latex_tables import mechanism_tables
from compiler.emit.report import (
    ROUNDOFF_RELATIVE,
    CompileResultLike,
    Figures,
    ShakingSweep,
    at_roundoff,
    figures,
    one_turn,
    tool_version,
)
from compiler.emit.templates import environment
from compiler.emit.tex import (  # noqa: F401 (re-exported: tests and callers import them here)
    DIGITS,
    Tex,
    below,
    math_number,
    math_unit,
    number,
    turn_degrees,
    turn_value,
    unit,
    vector,
)
from compiler.emit.tex_printer import (  # noqa: F401 (re-exported)
    CONTINUATION_INDENT,
    LINE_WIDTH,
    DerivationPrinter,
    _width,
)
from compiler.emit.tex_prose import prose
from compiler.ir.derivation import Derivation, DesignValue, Equation, SymbolInfo

TEMPLATE = "derivation.tex.j2"
PLOT_SAMPLES = 145  # one point every 2.5 degrees of input angle, both ends included


def _finalize(value: object) -> str:
    if isinstance(value, Tex):
        return value
    if isinstance(value, str):
        return latex_escape(value)
    if isinstance(value, bool) or not isinstance(value, int):
        # floats must go through `number` (fmt) here, not be str()-ed by the template
        raise TypeError(f"the LaTeX template cannot print a {type(value).__name__} directly")
    return str(value)


_SOURCE_TEMPLATES = Path(__file__).resolve().parents[2] / "templates"


@cache
def _environment() -> jinja2.Environment:
    """The shared environment with LaTeX-friendly delimiters (`<< >>`, `<% %>`, `<# #>`:
    braces are LaTeX's own) and escape-by-default."""
    base = environment()
    loader = base.loader
    try:
        resources.files("compiler.templates")
    except ModuleNotFoundError:
        # Run from the source tree (PYTHONPATH), where `templates/` is not the package
        # `compiler.templates` (that mapping is made by the installed distribution).
        loader = jinja2.FileSystemLoader(str(_SOURCE_TEMPLATES))
    return base.overlay(
        block_start_string="<%",
        block_end_string="%>",
        variable_start_string="<<",
        variable_end_string=">>",
        comment_start_string="<#",
        comment_end_string="#>",
        finalize=_finalize,
        loader=loader,
    )


# ---- numbers and units ----------------------------------------------------------------


# ---- the document's parts -------------------------------------------------------------


def _solved_conditions(derivation: Derivation, printer: DerivationPrinter) -> list[Tex]:
    """Each symbol's last equation whose right-hand side is an expression the symbol table
    determines (every free symbol has a value), evaluated: the numbers the derivation solves
    for.
    A value that disagrees with the symbol's own tabulated value is shown beside it."""
    info = {s.symbol.name: s for s in derivation.symbols}
    values = {s.symbol: s.value for s in derivation.symbols if s.value is not None}
    last: dict[str, tuple[Equation, float]] = {}
    for step in derivation.steps:
        for eq in step.equations:
            if not (isinstance(eq.lhs, sp.Symbol) and eq.lhs.name in info):
                continue
            free = eq.rhs.free_symbols
            if isinstance(eq.rhs, sp.Symbol) or not free or not free <= set(values):
                continue  # an alias, a constant or not determined: nothing solved
            try:
                value = float(eq.rhs.xreplace(values))  # type: ignore[arg-type]
            except (TypeError, ValueError):  # complex or not a number
                continue
            if not math.isfinite(value):
                continue
            last.pop(eq.lhs.name, None)
            last[eq.lhs.name] = (eq, value)
    out = []
    for name, (eq, value) in last.items():
        si = info[name]
        table = si.value
        if table is not None and math.isclose(value, table, rel_tol=1e-9, abs_tol=0.0):
            table = None  # agrees: not shown
        out.append(printer.evaluated(eq, value, si.unit, table))
    return out


def _rel_difference(r: DesignValue) -> Tex:
    d = r.relative_difference
    if d is None or (r.paper == 0 and d == 0):
        return Tex("--")
    if math.isinf(d):
        return Tex(r"$\infty$")
    return number(0.0 if abs(d) < 1e-12 else d, 3)


def _curve(x_deg: np.ndarray, y: np.ndarray, scale: float) -> Tex:
    """pgfplots coordinates, y quantised to 1e-6 of the curve's scale."""
    q = 10.0 ** (math.floor(math.log10(scale)) - 5) if scale > 0 else 1.0
    pts = []
    for xd, yv in zip(x_deg, y, strict=True):
        yq = round(float(yv) / q) * q
        pts.append(f"({fmt(round(float(xd), 6), 6)},{fmt(yq, 8)})")
    lines = [" ".join(pts[i : i + 6]) for i in range(0, len(pts), 6)]
    return Tex("\n    ".join(lines))


def _plots(sweep: ShakingSweep) -> dict[str, object]:
    x = np.degrees(sweep.turn)
    fscale = float(max(np.max(sweep.force_original), np.max(sweep.force_balanced)))
    mscale = float(
        max(np.max(np.abs(sweep.moment_original)), np.max(np.abs(sweep.moment_balanced)))
    )
    return {
        "force_original": _curve(x, sweep.force_original, fscale),
        "force_balanced": _curve(x, sweep.force_balanced, fscale),
        "moment_original": _curve(x, sweep.moment_original, mscale),
        "moment_balanced": _curve(x, sweep.moment_balanced, mscale),
    }


def _figure_row(name: Tex, unit_text: str, orig: Figures, bal: Figures) -> dict[str, object]:
    def bounded(value: float) -> Tex:
        if at_roundoff(value, orig.peak):
            return below(ROUNDOFF_RELATIVE, relative=True)
        return number(value)

    ratio = bal.peak / orig.peak if orig.peak > 0 else 0.0
    return {
        "name": name,
        "unit": unit(unit_text),
        "orig_peak": number(orig.peak),
        "orig_rms": number(orig.rms),
        "bal_peak": bounded(bal.peak),
        "bal_rms": bounded(bal.rms),
        "ratio": below(ROUNDOFF_RELATIVE) if ratio <= ROUNDOFF_RELATIVE else number(ratio, 4),
    }


def _shaking(result: CompileResultLike) -> dict[str, object]:
    samples = max(result.spec.verify.samples, 2)
    table = one_turn(result.original, result.balanced, samples, endpoint=False)
    fo, fb = figures(table.force_original), figures(table.force_balanced)
    mo, mb = figures(table.moment_original), figures(table.moment_balanced)
    plot = one_turn(result.original, result.balanced, PLOT_SAMPLES, endpoint=True)
    return {
        "samples": samples,
        "rows": [
            _figure_row(Tex(r"force $|\mathbf{f}|$"), "N", fo, fb),
            _figure_row(Tex(r"moment $M$"), "N m", mo, mb),
        ],
        "force_roundoff": at_roundoff(fb.peak, fo.peak),
        "moment_roundoff": at_roundoff(mb.peak, mo.peak),
        "bound": number(ROUNDOFF_RELATIVE),
        "plot": _plots(plot),
    }


def _stages(result: CompileResultLike) -> list[dict[str, object]]:
    """Every design stage's peak shaking force and moment over one turn (the kinematic
    model, as the shaking table), relative to the original's."""
    samples = max(result.spec.verify.samples, 2)
    out = []
    for st in result.stages:
        sweep = one_turn(result.original, st.mechanism, samples, endpoint=False)
        fo, fs = figures(sweep.force_original), figures(sweep.force_balanced)
        mo, ms = figures(sweep.moment_original), figures(sweep.moment_balanced)
        out.append(
            {
                "title": st.title,
                "file": st.file,
                "force": bounded_peak(fs.peak, fo.peak),
                "force_ratio": _stage_ratio(fs.peak, fo.peak),
                "moment": bounded_peak(ms.peak, mo.peak),
                "moment_ratio": _stage_ratio(ms.peak, mo.peak),
            }
        )
    return out


def bounded_peak(value: float, reference: float) -> object:
    if at_roundoff(value, reference):
        return below(ROUNDOFF_RELATIVE * reference)
    return number(value, 6)


def _stage_ratio(value: float, reference: float) -> object:
    if at_roundoff(value, reference):
        return below(ROUNDOFF_RELATIVE)
    return number(value / reference, 4) if reference else Tex("--")


# ---- the document ---------------------------------------------------------------------


# The symbol table's order: by quantity (masses, lengths, then the derived quantities),
# then by name, so that a symbol is found where a reader looks for it.
_QUANTITY_ORDER = ("kg", "m", "m^2", "kg m", "kg m^2", "deg", "rad", "rad/s", "kg m^2/s")


def _symbol_key(s: SymbolInfo) -> tuple[int, int, str]:
    rank = _QUANTITY_ORDER.index(s.unit) if s.unit in _QUANTITY_ORDER else len(_QUANTITY_ORDER)
    return (rank, s.value is None, s.latex)


def _table_value(value: float, unit_text: str) -> float:
    """A tabulated value: an angle in one turn, round-off (below 1e-14) as 0."""
    value = turn_value(value, unit_text)
    return 0.0 if abs(value) < 1e-14 else value


def _symbols(symbols: Sequence[SymbolInfo]) -> list[dict[str, object]]:
    return [
        {
            "symbol": Tex(f"${s.latex}$"),
            "meaning": Tex(prose(s.meaning, wrap=False)),
            "value": (
                number(_table_value(s.value, s.unit)) if s.value is not None else Tex("symbolic")
            ),
            "unit": unit(s.unit),
        }
        for s in sorted(symbols, key=_symbol_key)
    ]


def derivation_context(result: CompileResultLike) -> dict[str, object]:
    """Everything the template prints, prepared: Tex values are LaTeX, str values text."""
    d = result.derivation
    printer = DerivationPrinter(d.symbols)
    steps = [
        {
            "title": s.title,
            "text": Tex(prose(s.text)),
            "equations": [printer.equation(e) for e in s.equations],
        }
        for s in d.steps
    ]
    results = [
        {
            "name": r.name,
            "meaning": Tex(prose(r.meaning, wrap=False)),
            "value": number(turn_value(r.value, r.unit)),
            "unit": unit(r.unit),
            "paper": number(turn_value(r.paper, r.unit)) if r.paper is not None else Tex("--"),
            "difference": _rel_difference(r),
            "differs": r.relative_difference is not None and abs(r.relative_difference) > 1e-9,
        }
        for r in d.results
    ]
    comparisons = [
        {
            "reference": c.reference,
            "printed": Tex(prose(c.printed, wrap=False)),
            "derived": Tex(prose(c.derived, wrap=False)),
            "agrees": Tex(r"$\checkmark$" if c.agrees else r"$\times$"),
            "note": Tex(prose(c.note, wrap=False)),
        }
        for c in d.comparisons
    ]
    shaking = _shaking(result)
    return {
        "name": result.spec.name,
        "description": Tex(latex_paragraph(result.spec.description)),
        "version": tool_version(),
        "strategy": d.strategy,
        "summary_text": Tex(prose(d.summary)),
        "mechanism": mechanism_tables(result.original, result.balanced),
        "symbols": _symbols(d.symbols),
        "steps": steps,
        "conditions": _solved_conditions(d, printer),
        "results": results,
        "comparisons": comparisons,
        "discs": [
            {
                "name": x.name,
                "carrier": x.carrier,
                "drive": x.drive_joint or x.drive_disc or "",
                "ratio": number(x.ratio),
                "inertia": number(x.inertia),
                "mass": number(x.mass),
                "gyration": number(math.sqrt(x.inertia / x.mass)),
            }
            for x in result.balanced.counter_rotations
        ],
        "solutions": [
            {
                "label": f.label if f.strategy in ("none", f.label) else f.strategy,
                "mass": number(f.added_mass),
                "inertia": number(f.added_inertia),
                "gears": number(float(f.gear_pairs)),
                "torque": number(f.peak_input_torque),
                "reaction": number(f.peak_joint_reaction),
                "joint": f.peak_reaction_joint,
            }
            for f in d.solutions
        ],
        "schematic": _schematic(result.original, result.balanced),
        "shaking": shaking,
        "summary": summary(result, shaking),
        "stages": _stages(result),
    }


def render_tex(template: str, **context: object) -> str:
    """A LaTeX template of templates/ rendered in this module's environment (delimiters
    `<< >>`, every text escaped unless Tex)."""
    return _environment().get_template(template).render(**context)


def render_derivation(result: CompileResultLike) -> str:
    """derivation.tex text: a standalone article that `latexmk -pdf` compiles."""
    return _environment().get_template(TEMPLATE).render(**derivation_context(result))


__all__ = ["DerivationPrinter", "Tex", "derivation_context", "number", "render_derivation", "unit"]
