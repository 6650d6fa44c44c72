"""Benchmarks of `balance study` and `balance tolerance` (run: `make bench`).

- study throughput: points per second of the RRR four-bar (each point a full compile with
  the Assur-group synthesis, plus the exact check), in-process and on a LocalCluster of two
  workers; the cluster's start-up and each worker's first (import-heavy) batch are left
  out; scaling efficiency = rate(2 workers) / (2 x rate(in-process)).
- tolerance: the Monte Carlo of 10,000 manufactured copies of the RRR four-bar (42
  parameters, 360 crank positions each), in-process, wall time; setup (sensitivities and
  the second-order bound) reported apart.

The machine's load average is printed with the figures: on a shared machine they are an
order of magnitude, not a limit.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RRR = ROOT / "specs" / "fourbar_rrr.yaml"


def _study_tasks(points: int, batch: int) -> tuple[list[tuple[object, ...]], object]:
    from compiler.design_space.model import study_from
    from compiler.design_space.runner import batches
    from compiler.design_space.sampling import design_matrix
    from compiler.spec.loader import parse_document

    text = RRR.read_text(encoding="utf-8")
    data, _ = parse_document(text, str(RRR))
    doc = {
        "study_version": 1,
        "name": "bench",
        "sampling": {"method": "latin-hypercube", "points": points, "seed": 1},
        "batch_size": batch,
        "parameters": {
            "coupler_length": {
                "path": "mechanism.bodies.coupler.points.B",
                "range": ["260 mm", "290 mm"],
            },
            "alpha": {"path": "balance.group.alpha", "range": ["150 deg", "180 deg"]},
        },
    }
    st = study_from(doc, {}, "bench", "bench", data)
    x = design_matrix(st)
    names = tuple(p.name for p in st.parameters)
    paths = tuple(p.path for p in st.parameters)
    tasks = [
        (text, str(RRR), names, paths, idx, [tuple(map(float, x[i])) for i in idx])
        for _, idx in batches(st)
    ]
    return tasks, st


def study_rates(points: int = 40, batch: int = 4) -> tuple[float, float]:
    from compiler.design_space.evaluate import evaluate_batch

    tasks, _ = _study_tasks(points, batch)
    evaluate_batch(*tasks[0])  # warm: imports, caches
    t0 = time.perf_counter()
    for t in tasks:
        evaluate_batch(*t)
    one = points / (time.perf_counter() - t0)
    from distributed import Client, LocalCluster, wait

    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        warm = [client.submit(evaluate_batch, *tasks[k], pure=False) for k in range(2)]
        wait(warm)
        t0 = time.perf_counter()
        wait([client.submit(evaluate_batch, *t, pure=False) for t in tasks])
        two = points / (time.perf_counter() - t0)
    return one, two


def tolerance_time(samples: int = 10_000) -> tuple[float, float, float, bool]:
    from dataclasses import replace

    from compiler.design_space.model import default_tolerance
    from compiler.design_space.tolerance import report, setup
    from compiler.design_space.tolerance_run import monte_carlo
    from compiler.pipeline import load_and_compile

    result = load_and_compile(str(RRR))
    tol = replace(default_tolerance(), samples=samples)
    t0 = time.perf_counter()
    setup(result, tol)
    setup_s = time.perf_counter() - t0
    t0, c0 = time.perf_counter(), time.process_time()
    s, res, mc_s, where = monte_carlo(result, tol)
    total, cpu = time.perf_counter() - t0, time.process_time() - c0
    doc = report(s, tol, res, mc_s, where)
    holds = all(doc[q]["cross_check"]["holds"] for q in ("force", "moment"))
    return setup_s, total, cpu, holds


def main() -> None:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    setup_s, total, cpu, holds = tolerance_time()
    print(
        f"tolerance Monte Carlo, fourbar_rrr, 10,000 samples: {total:.2f} s wall, {cpu:.2f} s "
        f"CPU in-process (setup {setup_s:.2f} s of it); first order within its stated error: "
        f"{holds}"
    )
    one, two = study_rates()
    print(
        f"study, fourbar_rrr (compile + exact check per point): {one:.2f} points/s in-process, "
        f"{two:.2f} points/s on 2 local workers, scaling efficiency {two / (2 * one):.0%}"
    )
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
