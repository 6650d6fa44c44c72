"""Crash safety of `balance compile -o DIR` (issue 7, item 2): not run in CI.

    .venv/bin/python tests/kill_compiles.py [N]     (default 200)

Compiles two designs (fourbar_force and the same spec with a different crank mass, so that
every artifact differs between them) alternately into one directory, and kill -9s each
compile at a random instant of its run (uniform over 0-1.1x the measured duration of a
compile for half the runs, over 0.5-1.1x for the other half).
After every kill the directory must exist and hold exactly one of the two complete outputs
(byte for byte, manifest included): never missing, never a mix. Also starts pairs of
concurrent compiles into the directory, which must both succeed and leave one output.
Prints the figures.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SPEC = REPO / "specs" / "fourbar_force.yaml"


def argv(spec: Path, out: Path) -> list[str]:
    return [sys.executable, "-m", "compiler.cli", "compile", str(spec), "-o", str(out)]


def env() -> dict[str, str]:
    e = dict(os.environ)
    e["PYTHONPATH"] = str(REPO)
    return e


def snapshot(d: Path) -> dict[str, bytes] | None:
    if not d.is_dir():
        return None
    return {p.name: p.read_bytes() for p in d.iterdir()}


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    rng = random.Random(7)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        other = root / "other.yaml"
        text = SPEC.read_text(encoding="utf-8")
        other.write_text(text.replace("mass: 1 kg", "mass: 1.25 kg", 1), encoding="utf-8")
        out = root / "out"
        expected = []
        for spec in (SPEC, other):  # the two complete outputs, and the time a compile takes
            ref = root / f"ref_{spec.stem}"
            t0 = time.perf_counter()
            subprocess.run(argv(spec, ref), env=env(), check=True, capture_output=True)
            duration = time.perf_counter() - t0
            expected.append(snapshot(ref))
        assert expected[0] != expected[1]
        subprocess.run(argv(SPEC, out), env=env(), check=True, capture_output=True)
        counts = {"old": 0, "new": 0, "finished": 0}
        bad = []
        for i in range(n):
            spec = (other, SPEC)[i % 2]
            before = snapshot(out)
            proc = subprocess.Popen(
                argv(spec, out), env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
            )
            # half the kills anywhere in the run, half in its second half (where the output
            # is written and swapped in)
            lo = 0.0 if i % 4 < 2 else 0.5 * duration
            time.sleep(rng.uniform(lo, duration * 1.1))
            if proc.poll() is None:
                os.kill(proc.pid, signal.SIGKILL)
            else:
                counts["finished"] += 1
            proc.wait()
            after = snapshot(out)
            if after == before:
                counts["old"] += 1
            elif after == expected[(i + 1) % 2]:
                counts["new"] += 1
            else:
                bad.append((i, None if after is None else sorted(after)))
        leftovers = sorted(p.name for p in root.iterdir() if p.name.startswith(".out"))
        # concurrent writers into one directory serialise on the lock
        concurrent_ok = 0
        for _ in range(10):
            procs = [
                subprocess.Popen(
                    argv(s, out), env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
                )
                for s in (SPEC, other)
            ]
            codes = [p.wait() for p in procs]
            if codes == [0, 0] and snapshot(out) in expected:
                concurrent_ok += 1
        subprocess.run(argv(SPEC, out), env=env(), check=True, capture_output=True)
        leftovers_after = sorted(p.name for p in root.iterdir() if p.name.startswith(".out"))
    print(f"compile takes {duration:.2f} s; {n} compiles killed with SIGKILL at random instants")
    print(
        f"after the kill: old output intact {counts['old']}, new output complete "
        f"{counts['new']} (of which {counts['finished']} had finished before the kill), "
        f"missing or mixed {len(bad)}"
    )
    print(
        f"temporary directories stranded by kills: {len(leftovers)} (after one more compile: "
        f"{len(leftovers_after)})"
    )
    print(
        f"concurrent pairs of compiles into the directory: {concurrent_ok}/10 both exit 0 "
        "and leave one complete output"
    )
    for i, names in bad:
        print(f"  kill {i}: directory {'missing' if names is None else names}")
    return 1 if bad or concurrent_ok != 10 or leftovers_after else 0


if __name__ == "__main__":
    raise SystemExit(main())
