"""The figures and CSVs a reviewer reads (docs/outputs.md): the sweep's bands whole at the
wrap, its marks, force and moment on axes of their own with their units, stage legends,
every CSV column with its unit, the same bytes for the same data."""

from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from compiler.csv_columns import SUFFIX, column
from compiler.spec.loader import load_spec
from compiler.sweep import study_for, sweep, to_csv
from compiler.sweep_plot import Marks, figures, inadmissible_bands, tick_angle, window_start
from tests.test_sweep import _uncited

REPO = Path(__file__).resolve().parents[1]
RRR = REPO / "specs" / "fourbar_rrr.yaml"
RRP = REPO / "specs" / "fourbar_rrp.yaml"

_UNIT = re.compile(r"_(?:" + "|".join(sorted(SUFFIX.values(), key=len, reverse=True)) + r")$")
_DIMENSIONLESS = {"index", "sample", "geometric", "admissible", "feasible", "balanced", "reason"}


def assert_units(header: list[str]) -> None:
    """Every column names its unit, or is one of the documented dimensionless kinds."""
    bare = [
        c for c in header if not (_UNIT.search(c) or c in _DIMENSIONLESS or c.endswith("_ratio"))
    ]
    assert not bare, f"columns without a unit: {bare}"
    assert len(set(header)) == len(header)


def test_the_unit_suffixes() -> None:
    assert column("mz_balanced", "N m") == "mz_balanced_Nm"
    assert column("added_inertia", "kg m^2") == "added_inertia_kgm2"
    assert column("force_ratio", "1") == "force_ratio"
    with pytest.raises(KeyError):
        column("x", "furlong")
    with pytest.raises(AssertionError):
        assert_units(["t", "fx_N"])  # the check itself can fail


# ---- the sweep ---------------------------------------------------------------------------
def _sweep(path: Path, points: int = 37) -> tuple[Any, Any, Any, Any]:
    spec = load_spec(str(path))
    study = study_for(spec)
    sw, summary = sweep(study, spec.verify.samples, points)
    return spec, study, sw, summary


def _spans(ax: Any) -> list[tuple[float, float]]:
    """The shaded inadmissible bands of `ax` (data x)."""
    spans = [p for p in ax.patches if p.get_gid() == "inadmissible"]
    return sorted((p.get_x(), p.get_x() + p.get_width()) for p in spans)


def test_window_starts_at_an_edge_so_no_band_is_cut() -> None:
    ranges = [(40.0, 160.0), (200.0, 320.0)]  # inadmissible: 320..40 (through 0), 160..200
    start = window_start(ranges)
    assert start in (-160.0, -200.0)
    bands = inadmissible_bands(ranges, start)
    assert len(bands) == 2
    assert any(a < 0.0 < b and math.isclose(b - a, 80.0) for a, b in bands)
    assert [tick_angle(v) for v in (-135.0, 315.0, 360.0, 405.0)] == [-135.0, 315.0, 0.0, 45.0]
    assert window_start([(0.0, 360.0)]) == 0.0  # all admissible: the plain turn
    assert inadmissible_bands([(0.0, 360.0)], 0.0) == []
    through_zero = [(300.0, 400.0)]  # one admissible range through 0
    s = window_start(through_zero)
    assert inadmissible_bands(through_zero, s) in ([(s + 100.0, s + 360.0)], [(s, s + 260.0)])


def test_the_rrp_sweeps_band_through_0_deg_is_one_patch() -> None:
    spec, study, sw, summary = _sweep(RRP)
    ranges = [(math.degrees(a), math.degrees(b)) for a, b in summary.intervals]
    assert len(ranges) == 2  # admissible 37.2..90.2 and 217.2..270.2 deg
    params, torque = figures(study, sw, summary, spec.name, Marks())
    for ax in [*params.axes, *torque.axes]:
        spans = _spans(ax)
        assert len(spans) == 2, spans  # not three: the band through 0 is not cut at the wrap
        lo, hi = ax.get_xlim()
        assert math.isclose(hi - lo, 360.0)
        wrap = [(a, b) for a, b in spans if a < 360.0 < b or a < 0.0 < b]
        assert len(wrap) == 1, spans
        a, b = wrap[0]
        assert b - a == pytest.approx(360.0 - 53.0 - 53.0 - (217.2 - 90.2), abs=1.0)
        # the admissible values are drawn only outside the shading
        for line in ax.get_lines():
            x, y = (np.asarray(v, float) for v in line.get_data())
            if len(x) > 5:
                inside = np.any([(x > a + 1) & (x < b - 1) for a, b in spans], axis=0)
                assert not np.isfinite(y[inside]).any()


def _labels(fig: Any) -> list[str]:
    return [t.get_text() for leg in fig.legends for t in leg.get_texts()]


def test_the_sweep_marks_the_spec_alpha_the_optimum_and_cited_paper_values(
    tmp_path: Path,
) -> None:
    from compiler.sweep import paper_values

    spec, study, sw, summary = _sweep(RRR)
    alpha, ratio = paper_values(spec)
    _, torque = figures(study, sw, summary, spec.name, Marks(164.0, alpha, ratio))
    labels = _labels(torque)
    assert f"optimum {summary.optimum_deg:.1f} deg" in labels
    assert "the spec's alpha 164.0 deg" in labels
    assert "paper's optimum 164 deg" in labels
    assert "inadmissible alpha (shaded)" in labels
    title = torque.axes[0].get_title()
    assert "paper: 2.12x" in title and "Fig. 7" in title
    assert torque.axes[0].get_xlabel() == "alpha (deg)"
    assert "(N m)" in torque.axes[0].get_ylabel()

    uncited = load_spec(str(_uncited(tmp_path)))
    params, torque = figures(study, sw, summary, uncited.name, Marks(164.0, *paper_values(uncited)))
    for fig in (params, torque):
        assert not any("paper" in t for t in _labels(fig))
        assert "paper" not in fig.get_suptitle() + torque.axes[0].get_title()
    assert [a.get_ylabel() for a in params.axes] == [
        "radius of gyration k (m)",
        "counterweight mass m_cw (kg)",
    ]


def test_sweep_csv_units_and_the_same_png_bytes_twice(tmp_path: Path) -> None:
    from compiler.sweep import plot

    spec, study, sw, summary = _sweep(RRP, points=13)
    assert_units(next(csv.reader(io.StringIO(to_csv(study, sw)))))
    a = plot(study, sw, summary, tmp_path, spec)
    first = [p.read_bytes() for p in a]
    b = plot(study, sw, summary, tmp_path, spec)
    assert [p.read_bytes() for p in b] == first
    assert first and all(b"matplotlib" not in data for data in first)  # no version in the metadata


# ---- verify ------------------------------------------------------------------------------
def _check(n: int, scale: float, inputs: int = 1) -> SimpleNamespace:
    rng = np.random.default_rng(int(scale * 1e3) % 7919)
    x = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    force = np.zeros((n, 3))
    force[:, 0], force[:, 1] = scale * np.cos(x), scale * np.sin(2 * x) + 1e-3 * rng.random(n)
    moment = np.zeros((n, 3))
    moment[:, 2] = 0.3 * scale * np.sin(x) + 7.0  # N m, unlike any force value
    return SimpleNamespace(
        t=x / 10.0,
        angle=x,
        force=force,
        moment=moment,
        input_torque=np.column_stack([np.cos(x + k) for k in range(inputs)]),
        force_norm=np.linalg.norm(force, axis=1),
        peak_force=float(np.max(np.linalg.norm(force, axis=1))),
        peak_moment=float(np.max(np.abs(moment))),
    )


def test_verify_figure_force_and_moment_on_their_own_axes_with_units() -> None:
    from compiler.verify.figures import csv_text, figure

    exact = {"original": _check(90, 1000.0), "counterweights": _check(90, 5.0)}
    exact["balanced"] = _check(90, 1e-12)
    fig = figure("demo_spec", exact, None, moment_balanced=True)
    ax = fig.axes_by_label
    assert ax["F"] is not ax["M"] and ax["F_log"] is not ax["M_log"]
    assert "(N)" in ax["F"].get_ylabel() and "N m" not in ax["F"].get_ylabel()
    assert "(N m)" in ax["M"].get_ylabel()
    assert ax["F_log"].get_yscale() == "log" and ax["M_log"].get_yscale() == "log"
    for m, line in zip(exact, ax["F"].get_lines(), strict=True):
        assert np.allclose(line.get_ydata(), exact[m].force_norm)  # force, not moment
    for m, line in zip(exact, ax["M"].get_lines(), strict=True):
        assert np.allclose(line.get_ydata(), exact[m].moment[:, 2])
    for a in fig.axes:
        assert re.search(r"\((N|N m|rad/s|rad/s\^2)\)", a.get_ylabel()), a.get_ylabel()
    assert ax["T"].get_xlabel() == "input angle from start (deg)"
    assert _labels(fig) == ["original", "counterweights", "balanced"]
    assert "demo_spec" in fig.get_suptitle()
    from compiler.plot_files import png_bytes

    once, again = (png_bytes(figure("demo_spec", exact, None, True)) for _ in range(2))
    assert once == again  # the same data, the same bytes
    header = csv_text(exact, None).splitlines()[0].split(",")
    assert_units(header)
    assert header[:6] == [
        "t_s",
        "theta_rad",
        "fx_original_N",
        "fy_original_N",
        "mz_original_Nm",
        "torque_drake_original_Nm",
    ]
    two = {m: _check(20, 1.0, inputs=2) for m in ("original", "balanced")}
    fig = figure("two_inputs", two, None, moment_balanced=False)  # several inputs: time
    assert fig.axes_by_label["T"].get_xlabel() == "t (s)"
    assert fig.axes_by_label["F"].get_xlim()[1] == pytest.approx(2 * np.pi / 10.0)
    torque = {m: np.ones((20, 2)) for m in two}
    header = csv_text(two, torque, ("revolute", "prismatic")).splitlines()[0].split(",")
    assert_units(header)
    assert "force2_original_N" in header and "torque1_original_Nm" in header


def test_robot_figure_and_csv() -> None:
    from compiler.verify.block_figures import csv_text, figure

    exact = {
        m: _check(50, s)
        for m, s in (("original", 30.0), ("counterweights", 1e-13), ("balanced", 1e-14))
    }
    fig = figure("rpr_demo", exact)
    ax = fig.axes_by_label
    assert ax["mz"].get_ylabel() == "shaking moment M_z (N m)"
    assert ax["fx"].get_ylabel() == "shaking force f_x (N)"
    assert ax["F_log"].get_yscale() == "log" and "(N)" in ax["F_log"].get_ylabel()
    assert ax["M_log"].get_yscale() == "log" and "(N m)" in ax["M_log"].get_ylabel()
    assert _labels(fig) == ["original", "counterweights", "balanced"]
    assert "rpr_demo" in fig.get_suptitle()
    assert_units(csv_text(exact).splitlines()[0].split(","))


# ---- studies and tolerance ---------------------------------------------------------------
def test_study_table_and_tolerance_samples_carry_units() -> None:
    import json

    from compiler.design_space.model import load_study
    from compiler.design_space.table import column_metadata, header
    from compiler.design_space.tolerance import table
    from compiler.spec.loader import parse_document

    data = parse_document(RRR.read_text(encoding="utf-8"), str(RRR))[0]
    st = load_study(str(REPO / "specs" / "studies" / "fourbar_rrr_geometry.yaml"), data)
    cols = header(st)
    assert_units(cols)
    meta = json.loads(column_metadata(st))["columns"]
    assert list(meta) == cols  # the metadata names exactly the table's columns
    for name, doc in meta.items():
        assert name == column(doc.get("quantity", name), doc["unit"]) or doc["unit"] in (
            "1",
            "bool",
            "text",
        )
    res = {k: np.ones(3) for k in ("force", "moment", "force_linear", "moment_linear")}
    assert_units(table(res).splitlines()[0].split(","))


def test_the_figures_do_not_import_pyplot() -> None:
    """The report figures are drawn on Agg canvases (pyplot's import is a third of the cost)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from tests.test_plots import _check\n"
        "from compiler.verify import block_figures, figures\n"
        "from compiler.plot_files import png_bytes\n"
        "ex = {m: _check(30, s) for m, s in (('original', 9.0), ('balanced', 1e-12))}\n"
        "png_bytes(figures.figure('x', ex, None, True))\n"
        "png_bytes(block_figures.figure('x', ex))\n"
        "assert 'matplotlib.pyplot' not in sys.modules\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
