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
    from compiler.verify.law_check import LawCheck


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
    law: LawCheck | None = None,
) -> None:
    """Shaking force, shaking moment and input torque over the drive, original against
    balanced (Fig. 5 layout), and the balanced residuals on a log scale (the moment too
    where the design claims it); under a motion law also the law itself (crank speed and
    acceleration) and the shaking moment it produces."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    o, b = exact["original"], exact["balanced"]
    deg = np.degrees(o.angle - o.angle[0])
    rows = 2 if law is None else 3
    fig, axes = plt.subplots(rows, 2, figsize=(11.0, 3.75 * rows), sharex=True)
    (ax_f, ax_m), (ax_t, ax_r) = axes[0], axes[1]
    style = {"original": dict(color="tab:red", ls="--"), "balanced": dict(color="tab:blue")}
    for m, chk in exact.items():  # every design stage (Figs. 12 and 16: before, ..., after)
        st = style.get(m, dict(color="tab:orange", ls="-."))
        ax_f.plot(deg, chk.force_norm, label=m, **st)
        ax_m.plot(deg, chk.moment[:, 2], label=m, **st)
        ax_t.plot(deg, chk.input_torque[:, 0], label=m, **st)
    ax_f.set_ylabel("shaking force |F| (N)")
    ax_m.set_ylabel("shaking moment M_z (N m)")
    ax_t.set_ylabel("input torque (N m)")
    # exact zeros (a sample where the residual vanishes to the last bit) sit at a floor far
    # below round-off of the original's peak, not at 1e-300
    floor = 1e-18 * max(o.peak_force, o.peak_moment, 1e-300)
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
    if law is not None:
        ax_w, ax_l = axes[2]
        lo = law.exact["original"]
        x = np.degrees(lo.angle - lo.angle[0])
        ax_w.plot(x, law.crank_speed, color="tab:green", label="crank speed (rad/s)")
        ax_a = ax_w.twinx()
        ax_a.plot(x, law.crank_acceleration, color="tab:orange", ls="--", lw=0.9)
        ax_a.set_ylabel("crank acceleration (rad/s^2)", color="tab:orange")
        ax_w.set_ylabel("crank speed (rad/s)", color="tab:green")
        ax_w.set_title(f"the spec's law: {law.description}", fontsize=8)
        for m, chk in law.exact.items():
            ax_l.plot(x, chk.moment[:, 2], label=f"{m}, under the law", **style[m])
        ax_l.set_ylabel("shaking moment M_z under the law (N m)")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("input angle from start (deg)")
    fig.suptitle(f"{name}: shaking force, moment and input torque, {' vs '.join(exact)}")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, dpi=110, format="png")
    plt.close(fig)
    write_report_file(path, buf.getvalue())
