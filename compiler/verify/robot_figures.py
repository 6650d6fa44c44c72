"""The robot report's CSV and figure: shaking force and moment along the drive for every
design stage (the layout of Briot and Arakelian's Figs. 12 and 16: before, with
counterweights, with counter-rotations), from the file-closed states."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from compiler.output import write_report_file


def write_robot_report(out_dir: Path, name: str, exact: dict[str, Any]) -> tuple[str, str]:
    stages = list(exact)
    t = exact[stages[0]].t
    cols: dict[str, np.ndarray] = {"t": t}
    for s in stages:
        cols[f"fx_{s}"] = exact[s].force[:, 0]
        cols[f"fy_{s}"] = exact[s].force[:, 1]
        cols[f"mz_{s}"] = exact[s].moment[:, 2]
    buf = io.StringIO()
    np.savetxt(
        buf,
        np.column_stack(list(cols.values())),
        fmt="%.12g",
        delimiter=",",
        header=",".join(cols),
        comments="",
    )
    csv_name, png_name = f"verify_{name}.csv", f"verify_{name}.png"
    write_report_file(out_dir / csv_name, buf.getvalue())

    # the object-oriented API without pyplot (its import is a third of the figure's cost)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 8.5))
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True)
    style: dict[str, dict[str, Any]] = {
        "original": dict(color="black", ls="-"),
        "counterweights": dict(color="tab:blue", ls="--"),
        "balanced": dict(color="tab:gray", ls="-", lw=2.0),
    }
    for s in stages:
        st: dict[str, Any] = style.get(s, {"color": "tab:orange", "ls": "-."})
        axes[0].plot(t, exact[s].force[:, 0], label=s, **st)
        axes[1].plot(t, exact[s].force[:, 1], label=s, **st)
        axes[2].plot(t, exact[s].moment[:, 2], label=s, **st)
    for ax, lab in zip(
        axes, ("shaking force f_x (N)", "f_y (N)", "shaking moment M_z (N m)"), strict=True
    ):
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[2].set_xlabel("t (s)")
    fig.suptitle(f"{name}: shaking force and moment, every design stage (from the files)")
    fig.tight_layout()
    png = io.BytesIO()
    fig.savefig(png, dpi=110, format="png")
    write_report_file(out_dir / png_name, png.getvalue())
    return csv_name, png_name
