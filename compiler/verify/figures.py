"""The report's CSV of the exact series and its figure (the layout of Briot and
Arakelian's Fig. 5), both from the file-closed states; written through compiler.output.

The figure puts the shaking force (N) and the shaking moment (N m) on separate axes, on a
linear scale (the signal) and on a log scale (balanced against original: the ratio spans
many decades), every design stage in one legend, and the input torque below; under a
motion law also the law and the shaking moment it produces. CSV columns carry their unit
(compiler.csv_columns)."""

from __future__ import annotations

import io
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from compiler.csv_columns import column
from compiler.output import write_report_file
from compiler.plot_files import new_figure, save_png

if TYPE_CHECKING:
    from compiler.verify.dynamic import DynamicCheck
    from compiler.verify.file_check import FileCheck
    from compiler.verify.law_check import LawCheck

STYLE: dict[str, dict[str, Any]] = {
    "original": {"color": "tab:red", "ls": "--"},
    "balanced": {"color": "tab:blue", "ls": "-"},
}
OTHER_STAGES = ({"color": "tab:orange", "ls": "-."}, {"color": "tab:green", "ls": ":"})


def stage_style(stages: list[str]) -> dict[str, dict[str, Any]]:
    """A line style per design stage: original dashed red, balanced solid blue, the stages
    between (counterweights, ...) in their own colours."""
    out, k = {}, 0
    for m in stages:
        if m in STYLE:
            out[m] = STYLE[m]
        else:
            out[m] = OTHER_STAGES[k % len(OTHER_STAGES)]
            k += 1
    return out


def _effort(kind: str) -> tuple[str, str]:
    return ("force", "N") if kind == "prismatic" else ("torque", "N m")


def csv_text(
    exact: dict[str, FileCheck],
    torque: dict[str, np.ndarray] | None,
    kinds: tuple[str, ...] = (),
) -> str:
    """Columns: t_s, the first input's position (theta_rad, or x_m for a prismatic input),
    then per stage fx/fy (N), mz (N m) and the input efforts: the compiler's kinematic one
    (`torque_<stage>_Nm`, one per input `torque<i>_...` when there are several) and Drake's
    inverse dynamics (`torque_drake_<stage>_Nm`); a prismatic input's are forces (N)."""
    o = exact["original"]
    n_in = o.input_torque.shape[1]
    kinds = kinds or ("revolute",) * n_in
    first = ("theta", "rad") if kinds[0] != "prismatic" else ("x", "m")
    cols: dict[str, np.ndarray] = {column("t", "s"): o.t, column(*first): o.angle}
    for m, chk in exact.items():
        cols[column(f"fx_{m}", "N")] = chk.force[:, 0]
        cols[column(f"fy_{m}", "N")] = chk.force[:, 1]
        cols[column(f"mz_{m}", "N m")] = chk.moment[:, 2]
        if torque is not None and torque[m].ndim == 1:
            q, unit = _effort(kinds[0])
            cols[column(f"{q}_{m}", unit)] = torque[m]
        elif torque is not None:  # several inputs: one column each
            for i in range(torque[m].shape[1]):
                q, unit = _effort(kinds[i])
                cols[column(f"{q}{i + 1}_{m}", unit)] = torque[m][:, i]
        for i in range(chk.input_torque.shape[1]):
            suffix = "" if chk.input_torque.shape[1] == 1 else str(i + 1)
            q, unit = _effort(kinds[i])
            cols[column(f"{q}_drake{suffix}_{m}", unit)] = chk.input_torque[:, i]
    table = np.column_stack(list(cols.values()))
    buf = io.StringIO()
    np.savetxt(buf, table, fmt="%.12g", delimiter=",", header=",".join(cols), comments="")
    return buf.getvalue()


def write_csv(
    path: Path,
    exact: dict[str, FileCheck],
    torque: dict[str, np.ndarray] | None,
    kinds: tuple[str, ...] = (),
) -> None:
    write_report_file(path, csv_text(exact, torque, kinds))


def write_plot(
    path: Path,
    name: str,
    exact: dict[str, FileCheck],
    dyn: DynamicCheck | None,
    moment_balanced: bool,
    law: LawCheck | None = None,
    kinds: tuple[str, ...] = (),
) -> None:
    fig = figure(name, exact, dyn, moment_balanced, law, kinds)
    save_png(fig, path)


def _drive_axis(o: Any) -> tuple[np.ndarray, tuple[float, float], str, Any]:
    """The x axis of the drive: the input angle from its start (deg) over one turn for one
    input; the time (s) over the sampled period for several inputs, or a drive longer than
    one turn of its input. Returns the exact samples' x, the limits, the label, and how a
    SAP run's records fold onto that period."""
    deg = np.degrees(o.angle - o.angle[0])
    n = len(deg)
    step = float(deg[1] - deg[0]) if n > 1 else 0.0
    span = float(deg[-1] - deg[0]) + step
    if o.input_torque.shape[1] == 1 and abs(span) <= 360.0 + 1e-6 * (1 + abs(step)):
        sign = 1.0 if span >= 0 else -1.0
        lim = (0.0, 360.0) if sign > 0 else (-360.0, 0.0)

        def fold_angle(run: Any) -> np.ndarray:
            x = np.degrees(run["crank_angle"] - o.angle[0])
            return np.asarray(sign * ((sign * x) % 360.0))

        return deg, lim, "input angle from start (deg)", fold_angle
    period = float(o.t[-1] + (o.t[1] - o.t[0])) if n > 1 else float(o.t[-1])

    def fold_time(run: Any) -> np.ndarray:
        return np.asarray(run["t"] % period)

    return np.asarray(o.t), (0.0, period), "t (s)", fold_time


def figure(
    name: str,
    exact: dict[str, FileCheck],
    dyn: DynamicCheck | None,
    moment_balanced: bool,
    law: LawCheck | None = None,
    kinds: tuple[str, ...] = (),
) -> Any:
    """Shaking force and shaking moment over the drive, every design stage, each on its own
    axes (linear: "F", "M"; log: "F_log", "M_log", with the SAP runs of the dynamic check
    where it ran), and the input torque ("T"); under a motion law also the law ("W") and
    the shaking moment under it ("L"). Returns the matplotlib Figure (axes by those labels
    in `fig.axes_by_label`)."""
    o = exact["original"]
    deg, xlim, xlabel, fold = _drive_axis(o)
    mosaic = [["F", "M"], ["F_log", "M_log"], ["T", "T" if law is None else "W"]]
    if law is not None:
        mosaic.append(["L", "L"])
    fig = new_figure((11.0, 3.3 * len(mosaic) + 0.6))
    ax = fig.subplot_mosaic(mosaic)
    style = stage_style(list(exact))
    # exact zeros (a sample where the residual vanishes to the last bit) sit at a floor far
    # below round-off of the original's peak, not at 1e-300
    floor = 1e-18 * max(o.peak_force, o.peak_moment, 1e-300)
    _plot_exact(ax, exact, deg, style, floor)
    if dyn is not None:
        _plot_sap(ax, dyn, fold, style, floor)
    q = _label_axes(ax, moment_balanced, dyn, kinds)
    if law is not None:
        _plot_law(ax, law, style)
    _x_axes(ax, xlim, xlabel, law is not None)
    handles, labels = [], []
    for a in (ax["F"], ax["F_log"]):
        h, lab = a.get_legend_handles_labels()
        handles += h
        labels += lab
    fig.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 4), fontsize=8)
    stages = ", ".join(exact)
    fig.suptitle(f"{name}: shaking force, shaking moment and input {q}; stages: {stages}")
    fig.axes_by_label = ax
    return fig


def _plot_exact(
    ax: Any, exact: dict[str, FileCheck], deg: np.ndarray, style: dict[str, Any], floor: float
) -> None:
    """Every design stage's exact series (Figs. 12 and 16: before, ..., after)."""
    for m, chk in exact.items():
        st = style[m]
        ax["F"].plot(deg, chk.force_norm, label=m, **st)
        ax["M"].plot(deg, chk.moment[:, 2], **st)
        ax["F_log"].semilogy(deg, np.maximum(chk.force_norm, floor), **st)
        ax["M_log"].semilogy(deg, np.maximum(np.abs(chk.moment[:, 2]), floor), **st)
        n_in = chk.input_torque.shape[1]
        for i in range(n_in):  # several inputs: one line each, named in the axes' legend
            label = f"{m}, input {i + 1}" if n_in > 1 else None
            ax["T"].plot(deg, chk.input_torque[:, i], **st, lw=1.5 / (1 + i), label=label)


def _plot_sap(ax: Any, dyn: DynamicCheck, fold: Any, style: dict[str, Any], floor: float) -> None:
    """The SAP runs of the dynamic check (both time steps) on the log axes."""
    for series, h, ls in ((dyn.series, dyn.dt, "-"), (dyn.series_half, dyn.dt / 2, ":")):
        for m in ("original", "balanced"):
            run = series.get(m)
            if run is None:
                continue
            ang = fold(run)
            order = np.argsort(ang, kind="stable")
            kw = {"color": style[m]["color"], "alpha": 0.5, "ls": ls, "lw": 0.8}
            label = f"{m}, SAP simulation dt = {h:g} s"
            f = np.hypot(run["fx"], run["fy"])[order]
            ax["F_log"].semilogy(ang[order], np.maximum(f, floor), label=label, **kw)
            mz = np.abs(run["mz"])[order]
            ax["M_log"].semilogy(ang[order], np.maximum(mz, floor), **kw)


def _label_axes(
    ax: Any, moment_balanced: bool, dyn: DynamicCheck | None, kinds: tuple[str, ...]
) -> str:
    """Axis labels and titles; returns the input effort's name (torque or force)."""
    ax["F"].set_ylabel("shaking force |F| (N)")
    ax["M"].set_ylabel("shaking moment M_z (N m)")
    ax["F_log"].set_ylabel("shaking force |F| (N), log scale")
    ax["M_log"].set_ylabel("shaking moment |M_z| (N m), log scale")
    q, unit = _effort((kinds or ("revolute",))[0])
    ax["T"].set_ylabel(f"input {q} ({unit})")
    if ax["T"].get_legend_handles_labels()[0]:
        ax["T"].legend(fontsize=7)
    ax["F"].set_title("shaking force", fontsize=10)
    ax["M"].set_title(
        "shaking moment" + ("" if moment_balanced else " (not claimed balanced)"), fontsize=10
    )
    runs = "" if dyn is None else " and the SAP runs"
    ax["F_log"].set_title(f"shaking force, log scale: exact (from the files){runs}", fontsize=9)
    ax["M_log"].set_title(f"shaking moment, log scale: exact{runs}", fontsize=9)
    return q


def _plot_law(ax: Any, law: LawCheck, style: dict[str, Any]) -> None:
    """The spec's motion law (speed, acceleration) and the shaking moment under it."""
    ax_w, ax_l = ax["W"], ax["L"]
    lo = law.exact["original"]
    x = np.degrees(lo.angle - lo.angle[0])
    ax_w.plot(x, law.crank_speed, color="tab:green")
    ax_a = ax_w.twinx()
    ax_a.plot(x, law.crank_acceleration, color="tab:orange", ls="--", lw=0.9)
    ax_a.set_ylabel("crank acceleration (rad/s^2)", color="tab:orange")
    ax_w.set_ylabel("crank speed (rad/s)", color="tab:green")
    ax_w.set_title(textwrap.fill(f"the spec's law: {law.description}", 80), fontsize=8)
    for m, chk in law.exact.items():
        ax_l.plot(x, chk.moment[:, 2], **style.get(m, OTHER_STAGES[0]))
    ax_l.set_ylabel("shaking moment M_z (N m)")
    ax_l.set_title("shaking moment under the spec's motion law", fontsize=10)


def _x_axes(ax: Any, xlim: tuple[float, float], xlabel: str, has_law: bool) -> None:
    """The shared drive axis (the law's axes keep their own span)."""
    from matplotlib.ticker import MultipleLocator

    for k, a in ax.items():
        a.grid(True, alpha=0.3)
        if k in ("W", "L"):  # the law's own span (a turn, or a ramp)
            a.set_xlabel("crank angle from start under the law (deg)")
            continue
        a.set_xlim(*xlim)
        if xlabel.endswith("(deg)"):
            a.xaxis.set_major_locator(MultipleLocator(45))
        if k == "T":
            a.set_xlabel(xlabel)
        else:
            a.tick_params(labelbottom=False)
    if has_law:
        ax["W"].sharex(ax["L"])
