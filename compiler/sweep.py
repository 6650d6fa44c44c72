"""`balance sweep SPEC alpha`: the free angle of an added Assur group over its full turn:
admissibility, the radii of gyration and counterweight mass it needs (Figs. 6 and 8 of
Briot & Arakelian 2016) and the peak input torque (Figs. 7 and 9)."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from compiler.csv_columns import column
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
from compiler.studies.alpha_report import SweepSummary, fmt_ranges


def paper_values(spec: LoadedSpec) -> tuple[float | None, float | None]:
    """The published optimum alpha (deg) and worst/optimum peak-torque ratio that the spec
    cites (balance.references), each None where it cites none."""
    refs = spec.balance.references
    return refs.get("alpha.optimum"), refs.get("alpha.peak_torque_ratio")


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
    w.writerow(  # the column names carry their unit (compiler.csv_columns)
        [
            column("alpha", "deg"),
            "geometric",
            "admissible",
            *[column(f"k_{b}", "m") for b in ks],
            *[column(f"m_cw_{b}", "kg") for b in ms],
            column("peak_input_torque", "N m"),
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
    spec: LoadedSpec,
) -> list[Path]:
    """The two figures (compiler.sweep_plot): the spec's alpha marked where it fixes one,
    the paper's values and figure numbers only where the spec cites them."""
    from compiler.sweep_plot import Marks
    from compiler.sweep_plot import plot as draw

    paper_alpha, paper_ratio = paper_values(spec)
    alpha = study.cfg.alpha
    spec_alpha = None if alpha is None else math.degrees(alpha)
    marks = Marks(spec_alpha, paper_alpha, paper_ratio, optimised=alpha is None)
    return draw(study, sw, summary, out, spec.name, marks)
