"""Plots of a study table: the Pareto front of added mass against peak input torque, and
each recorded figure against each parameter. Balanced points are drawn; infeasible points
(which have no figures) are marked on the parameter plots' axis so their extent shows."""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any

import numpy as np

from compiler.design_space.evaluate import FIGURE_COLUMNS
from compiler.design_space.model import Study
from compiler.design_space.table import numeric_columns
from compiler.output import write_report_file

PARETO = "pareto_added_mass_vs_peak_input_torque.png"
FIGURES = "figures_vs_parameters.png"


def pareto_mask(x: np.ndarray[Any, Any], y: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    """Points no other point beats in both (lower is better in each); NaN never on it."""
    ok = np.isfinite(x) & np.isfinite(y)
    order = np.lexsort((y, x))
    mask = np.zeros(len(x), dtype=bool)
    best = math.inf
    for i in order:
        if ok[i] and y[i] < best:
            mask[i] = True
            best = y[i]
    return mask


def _save(fig: Any, path: Path) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    write_report_file(path, buf.getvalue())
    return path


def plot_study(study: Study, table: str, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = {k: np.asarray(v) for k, v in numeric_columns(study, table).items()}
    good = cols["balanced"] == 1
    paths = []
    if "added_mass" in cols and "peak_input_torque" in cols:
        x, y = cols["added_mass"], cols["peak_input_torque"]
        x = np.where(good, x, np.nan)
        front = pareto_mask(x, y)
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        ax.plot(x[good], y[good], ".", ms=4, color="0.6", label=f"balanced points ({good.sum()})")
        o = np.argsort(x[front])
        ax.plot(
            x[front][o], y[front][o], "o-", ms=4, color="C3", label=f"Pareto front ({front.sum()})"
        )
        ax.set_xlabel("added mass (kg)")
        ax.set_ylabel("peak input torque (N m)")
        ax.set_title(f"{study.name}: added mass vs peak input torque")
        ax.legend()
        fig.tight_layout()
        paths.append(_save(fig, out / PARETO))
        plt.close(fig)
    figs = [f for f in study.figures if f in cols]
    params = study.parameters
    if figs and params:
        fig, axes = plt.subplots(
            len(figs), len(params), figsize=(3.6 * len(params), 2.4 * len(figs)), squeeze=False
        )
        for i, f in enumerate(figs):
            unit = FIGURE_COLUMNS[f][0]
            for j, p in enumerate(params):
                ax = axes[i][j]
                xs = cols[p.name]
                scale, shown = (180 / math.pi, "deg") if p.dimension == "angle" else (1.0, p.unit)
                y = cols[f]
                ax.plot(xs[good] * scale, y[good], ".", ms=2.5)
                bad = ~good
                if bad.any():
                    lo = np.nanmin(y[good]) if good.any() else 0.0
                    ax.plot(xs[bad] * scale, np.full(bad.sum(), lo), "x", ms=2.5, color="C3")
                if f.endswith("_ratio") and (y[good] > 0).all() and good.any():
                    ax.set_yscale("log")
                if i == len(figs) - 1:
                    ax.set_xlabel(f"{p.name} ({shown})")
                if j == 0:
                    ax.set_ylabel(f"{f}\n({unit})", fontsize=8)
                ax.tick_params(which="both", labelsize=7)
        fig.suptitle(
            f"{study.name}: figures vs parameters (x: infeasible or not balanced, drawn at "
            "the axis floor)",
            fontsize=9,
        )
        fig.tight_layout(rect=(0, 0, 1, 0.98))
        paths.append(_save(fig, out / FIGURES))
        plt.close(fig)
    return paths
