"""Robot specs: compile and exact verification times, each as a fresh process (wall time,
imports included) and as the tools report their own work."""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BIN = Path(sys.executable).parent


def main(specs: list[str]) -> None:
    print(
        f"{'robot spec':28}{'compile (s)':>14}{'verify (s)':>14}{'checks (s)':>14}  verdict"
        "   (fresh processes, wall; checks: verify's own time after the imports)"
    )
    for spec in specs:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / Path(spec).stem
            t0 = time.perf_counter()
            subprocess.run(
                [BIN / "balance", "robot", "compile", spec, "-o", out],
                check=True,
                capture_output=True,
            )
            t1 = time.perf_counter()
            r = subprocess.run(
                [BIN / "balance", "robot", "verify", out], capture_output=True, text=True
            )
            t2 = time.perf_counter()
            verdict = "PASS" if r.returncode == 0 else "FAIL"
            own = re.search(r"total ([0-9.]+) s", r.stdout)
            checks = float(own.group(1)) if own else float("nan")
            print(f"{Path(spec).stem:28}{t1 - t0:14.2f}{t2 - t1:14.2f}{checks:14.2f}  {verdict}")


if __name__ == "__main__":
    main(sys.argv[1:])
