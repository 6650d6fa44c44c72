"""Robot specs (mechanism specs: specs/rpr3_idler.yaml, specs/rpr3_scott_russell.yaml)
and the Scott-Russell block spec: compile and verification times, each as a fresh process
(wall time, imports included): `balance compile --no-cache`, `balance verify --no-dynamic`
(the exact checks along the trajectory and at random states), and the full `balance verify`
with the dynamic check (SAP simulation of plant.py at dt and dt/2)."""

from __future__ import annotations

import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BIN = Path(sys.executable).parent


CPU: list[float] = []  # the CPU time (user + system) of each process run by _timed


def _timed(*args: object) -> tuple[float, subprocess.CompletedProcess[str]]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run([BIN / "balance", *map(str, args)], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return wall, r


def _checks_time(detail: str) -> float:
    """verify's own time for the exact checks: a mechanism's exact runs of every stage and
    its random states (`time: exact original ... s, ...`), the block's `exact total`."""
    own = re.search(r"exact total ([0-9.]+) s", detail)
    if own:
        return float(own.group(1))
    line = re.search(r"^time: (.*)$", detail, re.M)
    if not line:
        return float("nan")
    parts = re.findall(r"(exact \w+|random states) ([0-9.]+) s", line.group(1))
    return sum(float(x) for _, x in parts) if parts else float("nan")


def main(specs: list[str]) -> None:
    print(
        f"fresh processes, wall (CPU user + system in parentheses), load average "
        f"{os.getloadavg()[0]:.1f}; checks: verify's own time for the exact checks"
    )
    print(
        f"{'robot spec':22}{'compile (s)':>16}{'verify exact (s)':>18}{'checks (s)':>12}"
        f"{'verify + dynamic (s)':>22}  verdict"
    )
    for spec in specs:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / Path(spec).stem
            t_compile, c = _timed("compile", "--no-cache", spec, "-o", out)
            if c.returncode != 0:
                print(f"{Path(spec).stem:22} compile failed: {c.stderr.strip()}")
                continue
            t_exact, r = _timed("verify", "--detail", "--no-dynamic", out, "-o", Path(tmp) / "r1")
            t_full, f = _timed("verify", out, "-o", Path(tmp) / "r2")
            checks = _checks_time(r.stdout)
            ok = r.returncode == 0 and f.returncode == 0
            walls = (t_compile, t_exact, t_full)
            c, e, d = (f"{w:.2f} ({u:.2f})" for w, u in zip(walls, CPU[-3:], strict=True))
            verdict = "PASS" if ok else "FAIL"
            print(f"{Path(spec).stem:22}{c:>16}{e:>18}{checks:12.2f}{d:>22}  {verdict}")


if __name__ == "__main__":
    main(sys.argv[1:])
