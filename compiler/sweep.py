"""`balance sweep SPEC alpha`: the free angle of an added Assur group over its full turn:
admissibility, the radii of gyration and counterweight mass it needs (Figs. 6 and 8 of
Briot & Arakelian 2016) and the peak input torque (Figs. 7 and 9)."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from compiler.errors import DesignError
from compiler.ir.config import LoadedSpec
from compiler.passes.assembly import AssemblyPass
from compiler.passes.assur_geometry import prepare_four_bar
from compiler.passes.base import State
from compiler.passes.topology import TopologyPass
from compiler.studies.alpha import (
    Study,
    Sweep,
    admissible_ranges,
    build_study,
    refine_optimum,
    run_study,
)
from compiler.studies.alpha_report import fmt_ranges


def paper_values(spec: LoadedSpec) -> tuple[float | None, float | None]:
    """The published optimum alpha (deg) and worst/optimum peak-torque ratio that the spec
    cites (balance.references), each None where it cites none."""
    refs = spec.balance.references
    return refs.get("alpha.optimum"), refs.get("alpha.peak_torque_ratio")


@dataclass(frozen=True)
class SweepSummary:
    kind: str
    optimum_deg: float
    optimum_torque: float
    worst_deg: float
    worst_torque: float
    ranges: str
    intervals: tuple[tuple[float, float], ...] = ()  # admissible (rad); through 0: hi > 2 pi

    @property
    def ratio(self) -> float:
        return self.worst_torque / self.optimum_torque


def study_for(spec: LoadedSpec) -> Study:
    if spec.balance.assur is None:
        raise DesignError(
            [
                spec.mechanism.diagnostic(
                    "balance.strategy",
                    f"sweep alpha needs an assur-rrr or assur-rrp strategy, got "
                    f"{spec.balance.strategy}",
                )
            ]
        )
    state = State(spec=spec, mechanism=spec.mechanism)
    for p in (TopologyPass(), AssemblyPass()):
        state = p.apply(state)
    mech = prepare_four_bar(state.mechanism, spec.balance.assur)
    return build_study(mech, spec.balance.assur, spec.balance.counterweights)


def sweep(
    study: Study, samples: int, points: int, progress: Callable[[int], None] | None = None
) -> tuple[Sweep, SweepSummary]:
    sw = run_study(study, samples, points, progress)
    ok = sw.admissible & np.isfinite(sw.peak_torque)
    if not ok.any():
        raise DesignError(
            [study.mech.diagnostic("balance.group", "no admissible alpha in the sweep")]
        )
    t = np.where(ok, sw.peak_torque, np.nan)
    j = int(np.nanargmax(t))
    best = refine_optimum(study, sw, samples)  # the grid's best, refined (as compile does)
    assert best is not None
    summary = SweepSummary(
        study.cfg.kind,
        math.degrees(best),
        study.peak_torque(best, samples),
        math.degrees(sw.alpha[j]),
        float(t[j]),
        fmt_ranges(intervals := admissible_ranges(study)),
        intervals,
    )
    return sw, summary


def to_csv(study: Study, sw: Sweep) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    ks = sorted(sw.k_squared)
    ms = sorted(sw.masses)
    w.writerow(
        [
            "alpha_deg",
            "geometric",
            "admissible",
            *[f"k_{b}_m" for b in ks],
            *[f"m_cw_{b}_kg" for b in ms],
            "peak_input_torque_Nm",
        ]
    )
    for n in range(len(sw.alpha)):
        kv = [math.sqrt(sw.k_squared[b][n]) if sw.k_squared[b][n] > 0 else math.nan for b in ks]
        w.writerow(
            [
                f"{math.degrees(sw.alpha[n]):.6g}",
                int(sw.geometric[n]),
                int(sw.admissible[n]),
                *[f"{v:.9g}" for v in kv],
                *[f"{sw.masses[b][n]:.9g}" for b in ms],
                f"{sw.peak_torque[n]:.9g}",
            ]
        )
    return buf.getvalue()


def plot(
    study: Study,
    sw: Sweep,
    summary: SweepSummary,
    out: Path,
    name: str,
    cites_paper: bool = False,
) -> list[Path]:
    """The two figures; their titles point at the paper's Figs. 6-9 only for a spec that
    cites the paper's values."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    deg = np.degrees(sw.alpha)
    ok = sw.admissible
    fig_no = ("6", "7") if study.cfg.kind == "RRR" else ("8", "9")
    paths = []
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for b, v in sorted(sw.k_squared.items()):
        ax[0].plot(deg[ok], np.sqrt(np.where(ok, v, np.nan))[ok], ".", ms=3, label=f"k ({b})")
    ax[0].set_xlabel("alpha (deg)")
    ax[0].set_ylabel("radius of gyration (m)")
    ax[0].legend()
    rocker = study.fb.rocker
    ax[1].plot(deg[ok], sw.masses[rocker][ok], ".", ms=3, label=f"m_cw ({rocker})")
    ax[1].set_xlabel("alpha (deg)")
    ax[1].set_ylabel("counterweight mass (kg)")
    ax[1].legend()
    cf = f" (cf. paper Fig. {fig_no[0]})" if cites_paper else ""
    fig.suptitle(f"{name}: design parameters against alpha{cf}; admissible alpha only")
    fig.tight_layout()
    p = out / f"{name}_fig{fig_no[0]}_parameters.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    paths.append(p)
    fig, ax1 = plt.subplots(figsize=(6, 4))
    ax1.plot(deg[ok], sw.peak_torque[ok], ".", ms=3)
    ax1.axvline(
        summary.optimum_deg, color="g", lw=0.8, label=f"optimum {summary.optimum_deg:.1f} deg"
    )
    ax1.set_xlabel("alpha (deg)")
    ax1.set_ylabel("max |input torque| (N m)")
    cf = f" (cf. paper Fig. {fig_no[1]})" if cites_paper else ""
    ax1.set_title(f"{name}: peak input torque{cf}")
    ax1.legend()
    fig.tight_layout()
    p = out / f"{name}_fig{fig_no[1]}_torque.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    paths.append(p)
    return paths
