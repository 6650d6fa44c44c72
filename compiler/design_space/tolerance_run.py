"""Running the tolerance Monte Carlo (compiler/design_space/tolerance.py) in chunks, on the same
backends as a study, and writing its report directory:

    tolerance.json        the report (`balance tolerance --json` prints it)
    samples.csv           per sample: exact and first-order peaks
    tolerance.png         the residual distributions, exact and first order
"""

from __future__ import annotations

import io
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from compiler.design_space import backend
from compiler.design_space.model import Tolerance
from compiler.design_space.tolerance import CHUNK, evaluate_chunk, report, setup, table
from compiler.output import claim_directory, finish_claim, write_report_file

WRITER = "balance tolerance"


def monte_carlo(
    result: Any, tol: Tolerance, workers: int | None = None, scheduler: str | None = None
) -> tuple[Any, dict[str, Any], float, str]:
    s = setup(result, tol)
    n = tol.samples
    sizes = [min(CHUNK, n - k) for k in range(0, n, CHUNK)]
    tasks = [(s, tol.seed, c, m) for c, m in enumerate(sizes)]
    got: dict[int, dict[str, Any]] = {}

    def on_done(r: dict[str, Any]) -> None:
        got[int(r["chunk"][0])] = r

    t0 = time.perf_counter()
    where = backend.run(evaluate_chunk, tasks, on_done, workers, scheduler)
    seconds = time.perf_counter() - t0
    keys = [k for k in got[0] if k != "chunk"]
    res = {k: np.concatenate([got[c][k] for c in range(len(sizes))]) for k in keys}
    return s, res, seconds, where


def _plot(s: Any, res: dict[str, Any], out: Path, name: str) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, q, ref, unit in (
        (axes[0], "force", s.force_ref, "force"),
        (axes[1], "moment", s.moment_ref, "moment"),
    ):
        x = res[q] / ref
        bins = np.linspace(0.0, float(x.max()) * 1.05, 60)
        ax.hist(x, bins=bins, color="C0", alpha=0.7, label="Monte Carlo (exact)")
        ax.hist(
            res[f"{q}_linear"] / ref, bins=bins, histtype="step", color="C3", label="first order"
        )
        for p in (50, 95, 99):
            ax.axvline(float(np.percentile(x, p)), color="k", lw=0.7, ls=":")
        ax.set_xlabel(f"peak residual shaking {unit} / original's peak")
        ax.set_ylabel("samples")
        ax.legend(fontsize=8)
    fig.suptitle(
        f"{name}: residual shaking after manufacturing ({len(res['force'])} samples; "
        "dotted: median, 95th, 99th percentile)",
        fontsize=9,
    )
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    path = out / "tolerance.png"
    write_report_file(path, buf.getvalue())
    return path


def run_tolerance(
    result: Any, tol: Tolerance, out: Path, workers: int | None = None, scheduler: str | None = None
) -> dict[str, Any]:
    s, res, seconds, where = monte_carlo(result, tol, workers, scheduler)
    doc = {"name": result.spec.name, **report(s, tol, res, seconds, where)}
    claim_directory(out, WRITER)
    try:
        write_report_file(out / "tolerance.json", json.dumps(doc, indent=2) + "\n")
        write_report_file(out / "samples.csv", table(res))
        _plot(s, res, out, result.spec.name)
    finally:
        finish_claim(out, WRITER)
    return doc


def text_summary(doc: dict[str, Any]) -> list[str]:
    lines = [
        f"{doc['samples']} samples, {doc['parameters']} parameters, "
        f"{doc['seconds']:.2f} s ({doc['ran']})"
    ]
    for q in ("force", "moment"):
        d, x, top = doc[q]["residual_ratio"], doc[q]["cross_check"], doc[q]["largest_contributor"]
        lines.append(
            f"residual shaking {q} / original peak: median {d['median']:.3g}, "
            f"95% {d['p95']:.3g}, 99% {d['p99']:.3g}; largest contributor {top['item']} "
            f"({top['variance_share']:.0%} of the variance); first order within "
            f"{x['largest_percentile_difference_ratio']:.2g} (stated error "
            f"{x['stated_error_ratio']:.2g}: {'holds' if x['holds'] else 'DOES NOT HOLD'})"
        )
    return lines
