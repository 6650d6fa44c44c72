"""The figures of `balance sweep SPEC alpha` (the layout of Briot & Arakelian's Figs. 6-9):
the design parameters and the peak input torque against the free angle alpha.

The angle axis spans one turn that starts at an edge of the admissible alpha, the edge
nearest 0 deg or -180 deg: no band, admissible or not, is cut where the turn wraps, so a
band through 0 deg is drawn in one piece. Inadmissible bands are shaded (one patch each,
gid "inadmissible"); the optimum (and the worst admissible alpha on the torque figure), the
spec's alpha when it fixes one, and the paper's values only where the spec cites them
(balance.references) are marked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from compiler.plot_files import new_figure, save_png

if TYPE_CHECKING:
    from compiler.studies.alpha import Study, Sweep
    from compiler.studies.alpha_report import SweepSummary

TURN = 360.0
SHADE = {"color": "0.85", "lw": 0, "zorder": 0}


@dataclass(frozen=True)
class Marks:
    """What the figures mark besides the sweep itself (deg; None: not marked)."""

    spec_alpha: float | None = None  # the spec's fixed alpha (None: it optimises alpha)
    paper_alpha: float | None = None  # the published optimum, where the spec cites it
    paper_ratio: float | None = None  # published worst/optimum peak torque, where cited
    optimised: bool = False  # the spec lets the compiler choose alpha (the optimum)


def window_start(ranges_deg: list[tuple[float, float]]) -> float:
    """Where the one-turn angle axis starts (deg): the edge of an admissible range nearest
    0 deg or -180 deg, so that the axis ends at an edge and no band is split in two; 0 when
    every alpha is admissible (or none is)."""
    edges = sorted({e % TURN for lo, hi in ranges_deg for e in (lo, hi)})
    if not ranges_deg or all((hi - lo) >= TURN - 1e-9 for lo, hi in ranges_deg):
        return 0.0
    best = min(
        ((min(abs(r), abs(r + 180.0)), r) for e in edges for r in (e, e - TURN)),
        key=lambda sr: (round(sr[0], 9), -sr[1]),
    )
    return best[1]


def inadmissible_bands(
    ranges_deg: list[tuple[float, float]], start: float
) -> list[tuple[float, float]]:
    """The complement of the admissible ranges within the window [start, start + 360]."""
    spans = []
    for lo, hi in ranges_deg:
        a = (lo - start) % TURN + start
        if a >= start + TURN - 1e-9:
            a -= TURN
        spans.append((a, a + (hi - lo)))
    bands, at = [], start
    for a, b in sorted(spans):
        if a > at + 1e-9:
            bands.append((at, a))
        at = max(at, b)
    if at < start + TURN - 1e-9:
        bands.append((at, start + TURN))
    return bands


def tick_angle(v: float) -> float:
    """A tick's label: the angle itself within [-180, 360) deg, else less (or plus) whole
    turns (an axis from 37.2 deg reads ..., 270, 315, 0)."""
    return v if -180.0 <= v < TURN else v % TURN


def _in_window(deg: float, start: float) -> float:
    return (deg - start) % TURN + start


def _axis(ax: Any, start: float, bands: list[tuple[float, float]], labels: bool) -> None:
    from matplotlib.ticker import FuncFormatter, MultipleLocator

    for k, (a, b) in enumerate(bands):
        label = "inadmissible alpha (shaded)" if k == 0 and labels else None
        ax.axvspan(a, b, label=label, gid="inadmissible", **SHADE)
    ax.set_xlim(start, start + TURN)
    ax.xaxis.set_major_locator(MultipleLocator(45))
    minus = "\u2212"  # as matplotlib writes negative ticks
    ax.xaxis.set_major_formatter(
        FuncFormatter(lambda v, _: f"{tick_angle(v):g}".replace("-", minus))
    )
    ax.set_xlabel("alpha (deg)")
    ax.grid(True, alpha=0.3)


def _vlines(ax: Any, start: float, summary: SweepSummary, marks: Marks, labels: bool) -> None:
    opt = _in_window(summary.optimum_deg, start)
    ax.axvline(
        opt,
        color="tab:green",
        lw=1.2,
        label=(
            f"optimum {summary.optimum_deg:.1f} deg"
            + (" (the spec's alpha: optimised)" if marks.optimised else "")
            if labels
            else None
        ),
    )
    if marks.spec_alpha is not None:
        ax.axvline(
            _in_window(marks.spec_alpha, start),
            color="black",
            ls="--",
            lw=1.0,
            label=f"the spec's alpha {marks.spec_alpha % TURN:.1f} deg" if labels else None,
        )
    if marks.paper_alpha is not None:  # a line, and a marker above the axes (it may
        x = _in_window(marks.paper_alpha, start)  # coincide with the spec's alpha)
        ax.axvline(x, color="tab:purple", ls=":", lw=1.5)
        ax.plot(
            [x],
            [1.0],
            "v",
            color="tab:purple",
            ls=":",
            transform=ax.get_xaxis_transform(),
            clip_on=False,
            label=f"paper's optimum {marks.paper_alpha % TURN:.0f} deg" if labels else None,
        )


def _series(sw: Sweep, start: float, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """alpha in the window (sorted) and the values, NaN where alpha is inadmissible (so a
    line breaks there)."""
    x = (np.degrees(sw.alpha) - start) % TURN + start
    y = np.where(sw.admissible & np.isfinite(values), values, np.nan)
    order = np.argsort(x, kind="stable")
    return x[order], y[order]


def figures(
    study: Study, sw: Sweep, summary: SweepSummary, name: str, marks: Marks
) -> tuple[Any, Any]:
    """The parameters figure and the torque figure (matplotlib Figures, not saved)."""
    ranges = [(math.degrees(a), math.degrees(b)) for a, b in summary.intervals]
    start = window_start(ranges)
    bands = inadmissible_bands(ranges, start)
    fig_no = ("6", "7") if study.cfg.kind == "RRR" else ("8", "9")
    cites = marks.paper_alpha is not None or marks.paper_ratio is not None

    fig = new_figure((11, 4.6))
    ax = fig.subplots(1, 2)
    for b, v in sorted(sw.k_squared.items()):
        k = np.sqrt(np.where(v > 0, v, np.nan))
        ax[0].plot(*_series(sw, start, k), ".-", ms=3, lw=0.8, label=f"k of {b}")
    ax[0].set_ylabel("radius of gyration k (m)")
    rocker = study.fb.rocker
    ax[1].plot(
        *_series(sw, start, sw.masses[rocker]),
        ".-",
        ms=3,
        lw=0.8,
        color="tab:brown",
        label=f"counterweight mass on {rocker}",
    )
    ax[1].set_ylabel("counterweight mass m_cw (kg)")
    for i, a in enumerate(ax):
        _axis(a, start, bands, labels=i == 0)
        _vlines(a, start, summary, marks, labels=i == 0)
    handles, labels = [], []
    for a in ax:
        h, lab = a.get_legend_handles_labels()
        handles += h
        labels += lab
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=8)
    cf = f" (cf. the paper's Fig. {fig_no[0]})" if cites else ""
    fig.suptitle(f"{name}: design parameters against alpha{cf}", fontsize=11)
    params = fig

    fig = new_figure((7, 4.8))
    ax1 = fig.subplots()
    ax1.plot(*_series(sw, start, sw.peak_torque), ".-", ms=3, lw=0.8, label="peak input torque")
    _axis(ax1, start, bands, labels=True)
    _vlines(ax1, start, summary, marks, labels=True)
    ax1.plot(
        [_in_window(summary.optimum_deg, start)],
        [summary.optimum_torque],
        "o",
        color="tab:green",
        clip_on=False,
    )
    ax1.plot(
        [_in_window(summary.worst_deg, start)],
        [summary.worst_torque],
        "v",
        color="tab:red",
        clip_on=False,
        label=f"worst admissible {summary.worst_deg:.1f} deg",
    )
    ax1.set_ylabel("peak |input torque| (N m)")
    ratio = f"worst/optimum {summary.ratio:.3g}x"
    if marks.paper_ratio is not None:
        ratio += f" (paper: {marks.paper_ratio:.3g}x)"
    cf = f" (cf. the paper's Fig. {fig_no[1]})" if cites else ""
    ax1.set_title(f"{name}: peak input torque against alpha{cf}\n{ratio}", fontsize=10)
    fig.legend(loc="outside lower center", ncol=2, fontsize=8)
    return params, fig


def plot(
    study: Study, sw: Sweep, summary: SweepSummary, out: Path, name: str, marks: Marks
) -> list[Path]:
    """Write the two figures into `out`; their names keep the paper's figure numbers."""
    fig_no = ("6", "7") if study.cfg.kind == "RRR" else ("8", "9")
    params, torque = figures(study, sw, summary, name, marks)
    return [
        save_png(params, out / f"{name}_fig{fig_no[0]}_parameters.png"),
        save_png(torque, out / f"{name}_fig{fig_no[1]}_torque.png"),
    ]
