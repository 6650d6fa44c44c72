"""Robot specs: compile and verification times, each as a fresh process (wall time, imports
included): `balance compile --no-cache` (issue 8's target: < 2 s), `balance verify
--no-dynamic` (the exact checks along the trajectory and at random states: < 3 s), and the
full `balance verify` with the dynamic check (SAP simulation of plant.py at dt and dt/2)."""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BIN = Path(sys.executable).parent


def _timed(*args: object) -> tuple[float, subprocess.CompletedProcess[str]]:
    t0 = time.perf_counter()
    r = subprocess.run([BIN / "balance", *map(str, args)], capture_output=True, text=True)
    return time.perf_counter() - t0, r


def main(specs: list[str]) -> None:
    print(
        f"{'robot spec':22}{'compile (s)':>12}{'verify exact (s)':>18}{'checks (s)':>12}"
        f"{'verify + dynamic (s)':>22}  verdict   (fresh processes, wall; checks: verify's "
        "own time for the exact checks, after the imports)"
    )
    for spec in specs:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / Path(spec).stem
            t_compile, c = _timed("compile", "--no-cache", spec, "-o", out)
            if c.returncode != 0:
                print(f"{Path(spec).stem:22} compile failed: {c.stderr.strip()}")
                continue
            t_exact, r = _timed("verify", "--no-dynamic", out, "-o", Path(tmp) / "r1")
            t_full, f = _timed("verify", out, "-o", Path(tmp) / "r2")
            own = re.search(r"exact total ([0-9.]+) s", r.stdout)
            checks = float(own.group(1)) if own else float("nan")
            ok = r.returncode == 0 and f.returncode == 0
            print(
                f"{Path(spec).stem:22}{t_compile:12.2f}{t_exact:18.2f}{checks:12.2f}"
                f"{t_full:22.2f}  {'PASS' if ok else 'FAIL'}"
            )


if __name__ == "__main__":
    main(sys.argv[1:])
