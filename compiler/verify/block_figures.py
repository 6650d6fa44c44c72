"""The block report's CSV and figure: shaking force and moment along the drive for every
design stage (the layout of Briot and Arakelian's Figs. 12 and 16: before, with
counterweights, with counter-rotations), from the file-closed states.

The figure: f_x, f_y (N) and M_z (N m) on their own axes (linear), and |F| (N) and |M_z|
(N m) on a log scale beside them, where the stages' ratios (many decades) show; one legend
names the stages. CSV columns carry their unit (compiler.csv_columns)."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from compiler.csv_columns import column
from compiler.output import write_report_file
from compiler.plot_files import new_figure, save_png

STYLE: dict[str, dict[str, Any]] = {
    "original": {"color": "black", "ls": "-"},
    "counterweights": {"color": "tab:blue", "ls": "--"},
    "balanced": {"color": "tab:gray", "ls": "-", "lw": 2.0},
}


def csv_text(exact: dict[str, Any]) -> str:
    stages = list(exact)
    cols: dict[str, np.ndarray] = {column("t", "s"): exact[stages[0]].t}
    for s in stages:
        cols[column(f"fx_{s}", "N")] = exact[s].force[:, 0]
        cols[column(f"fy_{s}", "N")] = exact[s].force[:, 1]
        cols[column(f"mz_{s}", "N m")] = exact[s].moment[:, 2]
    buf = io.StringIO()
    np.savetxt(
        buf,
        np.column_stack(list(cols.values())),
        fmt="%.12g",
        delimiter=",",
        header=",".join(cols),
        comments="",
    )
    return buf.getvalue()


def figure(name: str, exact: dict[str, Any]) -> Any:
    """The matplotlib Figure; its axes by label ("fx", "fy", "mz", "F_log", "M_log") in
    `fig.axes_by_label`."""
    stages = list(exact)
    t = exact[stages[0]].t
    fig = new_figure((11.0, 8.5))
    ax = fig.subplot_mosaic([["fx", "F_log"], ["fy", "F_log"], ["mz", "M_log"]], sharex=True)
    peak = max(
        max(float(np.max(np.abs(e.force))), float(np.max(np.abs(e.moment)))) for e in exact.values()
    )
    floor = 1e-18 * max(peak, 1e-300)  # exact zeros, drawn far below round-off
    for s in stages:
        st: dict[str, Any] = STYLE.get(s, {"color": "tab:orange", "ls": "-."})
        e = exact[s]
        ax["fx"].plot(t, e.force[:, 0], label=s, **st)
        ax["fy"].plot(t, e.force[:, 1], **st)
        ax["mz"].plot(t, e.moment[:, 2], **st)
        ax["F_log"].semilogy(t, np.maximum(np.hypot(e.force[:, 0], e.force[:, 1]), floor), **st)
        ax["M_log"].semilogy(t, np.maximum(np.abs(e.moment[:, 2]), floor), **st)
    labels = {
        "fx": "shaking force f_x (N)",
        "fy": "shaking force f_y (N)",
        "mz": "shaking moment M_z (N m)",
        "F_log": "shaking force |F| (N), log scale",
        "M_log": "shaking moment |M_z| (N m), log scale",
    }
    for k, a in ax.items():
        a.set_ylabel(labels[k])
        a.grid(True, alpha=0.3)
    for k in ("mz", "M_log"):
        ax[k].set_xlabel("t (s)")
    ax["F_log"].set_title("log scale: the stages' ratio", fontsize=9)
    fig.legend(loc="outside lower center", ncol=len(stages), fontsize=9)
    fig.suptitle(
        f"{name}: shaking force and moment along the trajectory, every design stage "
        "(from the files)"
    )
    fig.axes_by_label = ax
    return fig


def write_block_report(out_dir: Path, name: str, exact: dict[str, Any]) -> tuple[str, str]:
    csv_name, png_name = f"verify_{name}.csv", f"verify_{name}.png"
    write_report_file(out_dir / csv_name, csv_text(exact))
    save_png(figure(name, exact), out_dir / png_name)
    return csv_name, png_name
