"""Benchmarks: prints the figures the README records (run: `make bench`).

- compile: wall and CPU time of `balance compile SPEC` as a fresh process (what a user
  waits for, interpreter start and imports included), without and with the compile cache,
  and of the in-process work alone (load, passes, emitters), per spec; median of several
  runs.
- verify (exact): the check from the files of original and balanced over one turn, per
  spec (parse, loop closure, momentum rate, inverse dynamics), and the random states,
  with the one-time pydrake import reported apart.
- kinematics: configurations per second of the four-bar solve (positions, velocities,
  accelerations of every body) on 10^6 input angles.
- sweep: the alpha study of the Assur-group specs (181 alpha x 360 crank positions).

Timings on shared machines are noisy: read them as orders of magnitude, not as limits.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
SPECS = sorted((ROOT / "specs").glob("*.yaml"))
BALANCE = Path(sys.executable).with_name("balance")


def median_time(fn, runs: int) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _process(argv: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU seconds (user + system of the child) of one fresh process."""
    before = os.times()
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, capture_output=True, cwd=ROOT, env=env)
    wall = time.perf_counter() - t0
    after = os.times()
    cpu = (after.children_user - before.children_user) + (
        after.children_system - before.children_system
    )
    return wall, cpu


def bench_compile(runs: int = 5) -> None:
    from compiler.emit import artifacts
    from compiler.pipeline import load_and_compile

    print(
        f"compile: `balance compile SPEC -o DIR` as a fresh process (median of {runs}; wall "
        "and CPU seconds), without the compile cache (--no-cache: everything derived) and "
        "with a warm one; and the in-process work alone"
    )
    print(
        f"  {'spec':24s} {'no cache wall':>14s} {'cpu':>6s} {'cached wall':>12s} {'cpu':>6s} "
        f"{'in-process':>11s}"
    )
    with tempfile.TemporaryDirectory() as cache_dir:
        env = dict(os.environ, BALANCE_CACHE_DIR=cache_dir)
        for spec in SPECS:
            with tempfile.TemporaryDirectory() as tmp:
                out = str(Path(tmp) / "out")
                argv = [str(BALANCE), "compile", str(spec), "-o", out]
                cold = [_process([*argv, "--no-cache"], env) for _ in range(runs)]
                _process(argv, env)  # fills the cache
                warm = [_process(argv, env) for _ in range(runs)]
            load_and_compile(str(spec))  # warm the in-process caches once
            t_work = median_time(lambda spec=spec: artifacts(load_and_compile(str(spec))), runs)
            print(
                f"  {spec.stem:24s} {statistics.median(w for w, _ in cold):14.3f} "
                f"{statistics.median(c for _, c in cold):6.3f} "
                f"{statistics.median(w for w, _ in warm):12.3f} "
                f"{statistics.median(c for _, c in warm):6.3f} {t_work:11.3f}"
            )
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            subprocess.run(
                [str(BALANCE), "compile", "--no-cache", *map(str, SPECS)],
                check=True,
                capture_output=True,
                cwd=out,
                env=env,
            )
            t_all = time.perf_counter() - t0
    print(
        f"  all {len(SPECS)} specs in one process, no cache: {t_all:.3f} s "
        f"({t_all / len(SPECS):.3f} s per spec)"
    )
    print(f"  load average now: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")


def bench_verify(runs: int = 3) -> None:
    """The exact check of `balance verify DIR` on generated/<spec>/: per model, parse the
    SDFormat, close every joint state from it along the drive, momentum rate (autodiff)
    and projected inverse dynamics; then the random states of both models."""
    from compiler.verify.momentum import import_pydrake

    t_import = import_pydrake()
    print(
        "verify, exact check from the files (pydrake import once: "
        f"{t_import:.3f} s; median of {runs})"
    )
    print(
        f"  {'spec':24s} {'original [s]':>13s} {'balanced [s]':>13s} {'random states [s]':>18s}"
        f" {'closure residual [m]':>21s}"
    )
    for spec in SPECS:
        times, t_random, residual = _verify_one(ROOT / "generated" / spec.stem, runs)
        print(
            f"  {spec.stem:24s} {times['original']:13.3f} {times['balanced']:13.3f} "
            f"{t_random:18.3f} {residual:21.2e}"
        )


def _verify_one(directory: Path, runs: int) -> tuple[dict[str, float], float, float]:
    from compiler.verify.file_check import FileModel, check_file
    from compiler.verify.plan import load_plan
    from compiler.verify.random_states import check_random

    plan = load_plan(directory)
    models: dict[str, Any] = {}
    checks: dict[str, Any] = {}
    times = {}
    for m in ("original", "balanced"):

        def exact(m: str = m) -> None:
            models[m] = FileModel(plan.sdf_text(m), plan.drive.joints)
            checks[m] = check_file(models[m], m, plan.drive)

        times[m] = median_time(exact, runs)
    t_random = median_time(lambda: check_random(models, checks, plan.drive, plan.random), runs)
    residual = max(max(c.closed.residual, c.assembly_residual) for c in checks.values())
    return times, t_random, residual


def bench_kinematics() -> None:
    import numpy as np

    from compiler.kinematics import solve
    from compiler.pipeline import load_and_compile

    m = load_and_compile(str(ROOT / "specs" / "fourbar_force.yaml")).original
    th = np.linspace(0.0, 2 * np.pi, 1_000_000)
    solve(m, th[:1000])
    t = median_time(lambda: solve(m, th), 5)
    print(
        f"kinematics, four-bar: {th.size / t:.3e} configurations/s "
        f"({th.size} input angles in {t:.3f} s)"
    )
    m6 = load_and_compile(str(ROOT / "specs" / "fourbar_rrr.yaml")).balanced
    t6 = median_time(lambda: solve(m6, th), 3)
    print(f"kinematics, six-bar (RRR group): {th.size / t6:.3e} configurations/s")


def bench_sweep() -> None:
    from compiler.spec.loader import load_spec
    from compiler.studies.alpha import run_study
    from compiler.sweep import study_for, sweep

    for name in ("fourbar_rrr", "fourbar_rrp"):
        spec = load_spec(str(ROOT / "specs" / f"{name}.yaml"))
        t0 = time.perf_counter()
        study = study_for(spec)
        t_build = time.perf_counter() - t0
        t_grid = median_time(lambda study=study: run_study(study, 360, 181), 3)
        t_all = median_time(lambda study=study: sweep(study, 360, 181), 3)
        print(
            f"sweep {name}: 181 alpha x 360 crank positions in {t_grid:.3f} s; with the "
            f"golden-section refinement of the optimum {t_all:.3f} s "
            f"(symbolic set-up once: {t_build:.3f} s)"
        )


def main() -> None:
    os.chdir(ROOT)
    which = set(sys.argv[1:]) or {"compile", "verify", "kinematics", "sweep"}
    if "kinematics" in which:
        bench_kinematics()
    if "sweep" in which:
        bench_sweep()
    if "compile" in which:
        bench_compile()
    if "verify" in which:
        bench_verify()


if __name__ == "__main__":
    main()
