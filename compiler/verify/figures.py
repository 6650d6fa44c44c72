"""The report's CSV of the exact series and its figure (the layout of Briot and
Arakelian's Fig. 5), both from the file-closed states; written through compiler.output."""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from compiler.output import write_report_file

if TYPE_CHECKING:
    from compiler.verify.dynamic import DynamicCheck
    from compiler.verify.file_check import FileCheck


def csv_text(exact: dict[str, FileCheck], torque: dict[str, np.ndarray] | None) -> str:
    o = exact["original"]
    cols: dict[str, np.ndarray] = {"t": o.t, "theta": o.angle}
    for m, chk in exact.items():
        cols[f"fx_{m}"] = chk.force[:, 0]
        cols[f"fy_{m}"] = chk.force[:, 1]
        cols[f"m_{m}"] = chk.moment[:, 2]
        if torque is not None and torque[m].ndim == 1:
            cols[f"torque_{m}"] = torque[m]
        elif torque is not None:  # several inputs: one column each
            for i in range(torque[m].shape[1]):
                cols[f"torque{i + 1}_{m}"] = torque[m][:, i]
        for i in range(chk.input_torque.shape[1]):
            suffix = "" if chk.input_torque.shape[1] == 1 else str(i + 1)
            cols[f"torque_drake{suffix}_{m}"] = chk.input_torque[:, i]
    table = np.column_stack(list(cols.values()))
    buf = io.StringIO()
    np.savetxt(buf, table, fmt="%.12g", delimiter=",", header=",".join(cols), comments="")
    return buf.getvalue()


def write_csv(
    path: Path, exact: dict[str, FileCheck], torque: dict[str, np.ndarray] | None
) -> None:
    write_report_file(path, csv_text(exact, torque))


def write_plot(
    path: Path,
    name: str,
    exact: dict[str, FileCheck],
    dyn: DynamicCheck | None,
    moment_balanced: bool,
) -> None:
    """Shaking force, shaking moment and input torque over the drive, original against
    balanced (Fig. 5 layout), and the balanced residuals on a log scale (the moment too
    where the design claims it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    o, b = exact["original"], exact["balanced"]
    deg = np.degrees(o.angle - o.angle[0])
    fig, axes = plt.subplots(2, 2, figsize=(11.0, 7.5), sharex=True)
    (ax_f, ax_m), (ax_t, ax_r) = axes
    style = {"original": dict(color="tab:red", ls="--"), "balanced": dict(color="tab:blue")}
    for m, chk in exact.items():  # every design stage (Figs. 12 and 16: before, ..., after)
        st = style.get(m, dict(color="tab:orange", ls="-."))
        ax_f.plot(deg, chk.force_norm, label=m, **st)
        ax_m.plot(deg, chk.moment[:, 2], label=m, **st)
        ax_t.plot(deg, chk.input_torque[:, 0], label=m, **st)
    ax_f.set_ylabel("shaking force |F| (N)")
    ax_m.set_ylabel("shaking moment M_z (N m)")
    ax_t.set_ylabel("input torque (N m)")
    floor = 1e-300
    residuals = [("|F| (N)", "tab:blue", lambda fx, fy, mz: np.hypot(fx, fy))]
    if moment_balanced:
        residuals.append(("|M| (N m)", "tab:purple", lambda fx, fy, mz: np.abs(mz)))
    for label, colour, size in residuals:
        ax_r.semilogy(
            deg,
            np.maximum(size(b.force[:, 0], b.force[:, 1], b.moment[:, 2]), floor),
            color=colour,
            label=f"{label}, exact",
        )
        if dyn is None:
            continue
        for series, h, ls in ((dyn.series, dyn.dt, "-"), (dyn.series_half, dyn.dt / 2, ":")):
            run = series["balanced"]
            ang = np.degrees(run["crank_angle"] - o.angle[0]) % 360.0
            order = np.argsort(ang, kind="stable")
            values = size(run["fx"], run["fy"], run["mz"])
            ax_r.semilogy(
                ang[order],
                np.maximum(values[order], floor),
                color=colour,
                alpha=0.6,
                ls=ls,
                lw=0.8,
                label=f"{label}, SAP dt = {h:g} s",
            )
    ax_r.set_ylabel("balanced residual")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("input angle from start (deg)")
    fig.suptitle(f"{name}: shaking force, moment and input torque, {' vs '.join(exact)}")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, dpi=110, format="png")
    plt.close(fig)
    write_report_file(path, buf.getvalue())
