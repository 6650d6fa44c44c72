"""derivation.tex: deterministic, escaped by default, and a document LaTeX compiles."""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import pytest
import sympy as sp

from compiler.emit import latex
from compiler.emit.escape import latex_symbol
from compiler.emit.latex import DerivationPrinter, Tex, number, render_derivation, unit
from compiler.ir.derivation import Equation, SymbolInfo
from tests.clirun import under_seeds
from tests.emit_fixtures import NASTY, fourbar_result, slider_crank_result

ROOT = Path(__file__).resolve().parents[1]

RENDER = """
import sys
from tests.emit_fixtures import NASTY, fourbar_result
from compiler.emit.latex import render_derivation
sys.stdout.write(render_derivation(fourbar_result(NASTY, NASTY)))
"""


# ---- determinism ----------------------------------------------------------------------


def test_render_twice_is_identical() -> None:
    assert render_derivation(fourbar_result()) == render_derivation(fourbar_result())


def test_render_does_not_depend_on_the_hash_seed() -> None:
    a, b = under_seeds(RENDER, ("0", "1618033")).values()  # two interpreters at once
    assert a == b
    assert a == render_derivation(fourbar_result(NASTY, NASTY))


def test_no_date_and_plot_data_are_quantised() -> None:
    tex = render_derivation(fourbar_result())
    assert r"\today" not in tex  # no date anywhere: the heading is the document's own
    assert r"\maketitle" not in tex or r"\date{}" in tex
    # the balanced shaking force is round-off: drawn as exact zeros, not machine noise
    balanced = tex.split(r"\addlegendentry{original}")[1].split(r"\addlegendentry{balanced}")[0]
    values = re.findall(r"\(([-0-9.e]+),([-0-9.e]+)\)", balanced)
    assert len(values) == latex.PLOT_SAMPLES
    assert {y for _, y in values} == {"0"}
    assert "drawn as zero" in tex


# ---- escaping -------------------------------------------------------------------------


def test_text_from_the_spec_and_the_derivation_is_escaped() -> None:
    tex = render_derivation(fourbar_result(description=NASTY, text=NASTY))
    # the one \input is the document's own: the verdict balance verify writes beside it
    assert re.findall(r"\\input\{[^}]*\}", tex) == [r"\input{verification.tex}"]
    assert tex.count(r"\end{document}") == 1
    assert tex.rstrip().endswith(r"\end{document}")
    escaped = r"\textbackslash{}input\{/etc/passwd\} 100\% \$x\$ a\_b \{c\} \#1"
    # description, summary, step text and comparison note
    assert tex.count(escaped) == 4
    # the newline became a space: no value can start a paragraph or end a command
    assert r"line break\textbackslash{}\textbackslash{}" in tex
    for line in tex.splitlines():
        if "passwd" in line:
            assert re.search(r"(?<!\\)[%$#&~^]", line.split(escaped, 1)[1]) is None


def test_the_environment_escapes_every_plain_value() -> None:
    env = latex._environment()
    t = env.from_string("<< x >>|<< y >>|<< n >>")
    assert t.render(x="a_b%", y=Tex(r"\alpha"), n=3) == r"a\_b\%|\alpha|3"
    with pytest.raises(TypeError, match="float"):
        env.from_string("<< x >>").render(x=0.1)


def test_printer_uses_the_symbol_table_notation() -> None:
    m = sp.Symbol("m_cw1")
    info = SymbolInfo(m, latex_symbol("m", "cw1"), "mass", 2.0, "kg")
    p = DerivationPrinter([info])
    assert p.doprint(m**2) == r"m_{\mathrm{cw1}}^{2}"
    # a name outside the table that is not an identifier is escaped, never raw LaTeX
    evil = sp.Symbol(r"}\input{x")
    assert p.doprint(evil) == r"\text{\}\textbackslash{}input\{x}"
    f = sp.Function(r"\bad")(sp.Symbol("t"))
    assert r"\operatorname{\textbackslash{}bad}" in p.doprint(f)


def test_long_sums_are_broken_into_a_split() -> None:
    xs = sp.symbols("x0:30")
    p = DerivationPrinter([])
    out = p.equation(
        Equation(
            sp.Symbol("y"), sum(a * b for a, b in zip(xs[:-1], xs[1:], strict=True)), "eq. (7)"
        )
    )
    assert out.startswith("\\begin{split}\ny &= ")
    assert out.count("\\\\\n&\\quad{} ") >= 1
    assert out.rstrip().endswith("\\qquad\\text{(paper eq. (7))}\n\\end{split}")
    short = p.equation(Equation(sp.Symbol("y"), xs[0] + xs[1]))
    assert short == "y = x_{0} + x_{1}"


def test_numbers_and_units() -> None:
    assert number(1.5e-5) == r"$1.5\times 10^{-5}$"
    assert number(1e-9) == r"$10^{-9}$"
    assert number(-0.0) == "$0$"
    assert unit("kg m^2") == r"$\mathrm{kg\,m^{2}}$"
    assert unit("rad/s") == r"$\mathrm{rad/s}$"
    assert unit("") == ""
    assert unit(r"m^{2}\x") == r"m\textasciicircum{}\{2\}\textbackslash{}x"


# ---- content --------------------------------------------------------------------------


def test_document_has_every_part() -> None:
    tex = render_derivation(fourbar_result())
    for part in (
        r"\section{Mechanism}",
        r"\section{Symbols}",
        r"\section{Derivation}",
        r"\section{Solved conditions, evaluated}",
        r"\section{Design}",
        r"\section{Comparison with the paper}",
        r"\section{Shaking force and moment}",
        r"\pgfplotsset{compat=1.18}",
    ):
        assert part in tex
    # symbols come from SymbolInfo.latex; the solved condition is evaluated
    assert r"m_{\mathrm{cw1}} = \frac{" in tex
    assert r"= 2\ \mathrm{kg}\qquad\text{(paper eq. (23))}" in tex
    # schematic: two counterweight discs (balanced only), two pivots per picture
    assert tex.count(r"\fill[counterweight]") == 2
    assert tex.count(r"{pivot};") == 4
    assert r"$-0.0909$" in tex  # relative difference from the paper's 1.1 kg


# ---- compiling ------------------------------------------------------------------------


def _latexmk(tmp_path: Path, name: str, text: str) -> Path:
    if shutil.which("latexmk") is None:
        pytest.skip("latexmk is not on PATH")
    src = tmp_path / f"{name}.tex"
    src.write_text(text, encoding="ascii")
    proc = subprocess.run(
        [
            "latexmk",
            "-pdf",
            "-no-shell-escape",
            "-halt-on-error",
            "-interaction=nonstopmode",
            src.name,
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    log = tmp_path / f"{name}.log"
    assert proc.returncode == 0, log.read_text(errors="replace")[-3000:] if log.exists() else proc
    pdf = tmp_path / f"{name}.pdf"
    assert pdf.read_bytes().startswith(b"%PDF")
    return log


def test_fourbar_document_compiles(tmp_path: Path) -> None:
    log = _latexmk(tmp_path, "fourbar", render_derivation(fourbar_result(NASTY, NASTY)))
    assert "Undefined control sequence" not in log.read_text(errors="replace")
    # the recorder's list of every file TeX opened: /etc/passwd is not among them
    fls = (tmp_path / "fourbar.fls").read_text(errors="replace")
    assert "INPUT" in fls and "passwd" not in fls


def test_slider_crank_document_compiles(tmp_path: Path) -> None:
    log = _latexmk(tmp_path, "slider_crank", render_derivation(slider_crank_result()))
    assert "Overfull" not in log.read_text(errors="replace")


def test_mechanism_table_marks_what_the_balancing_changed() -> None:
    r = fourbar_result()
    assert r"$^{\dag}$" not in render_derivation(r)
    rocker = replace(r.balanced.body("rocker"), inertia=0.02)
    balanced = replace(
        r.balanced, bodies=tuple(rocker if b.name == "rocker" else b for b in r.balanced.bodies)
    )
    tex = render_derivation(replace(r, balanced=balanced))
    assert r"\texttt{rocker}$^{\dag}$" in tex and "changed by the balancing" in tex


def test_an_evaluated_condition_shows_its_unit_and_a_disagreeing_table_value() -> None:
    m = sp.Symbol("m_cw", positive=True)
    printer = DerivationPrinter([SymbolInfo(m, "m_{c}", "a mass", 2.0, "kg")])
    eq = Equation(m, sp.Integer(3) / 2)
    agrees = printer.evaluated(eq, 1.5, "kg")
    assert agrees == r"m_{c} = \frac{3}{2} = 1.5\ \mathrm{kg}"
    differs = printer.evaluated(eq, 1.5, "kg m^2", table=2.0)
    assert differs.endswith(r"= 1.5\ \mathrm{kg\,m^{2}}\quad\text{(symbol table: }2\text{)}")
    assert printer.evaluated(eq, 1.5, "") == r"m_{c} = \frac{3}{2} = 1.5"
