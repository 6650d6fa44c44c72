"""Crash safety of `balance compile -o DIR` (issue 7, item 2): not run in CI.

    .venv/bin/python tests/kill_compiles.py [N]     (default 200)

Compiles two designs (fourbar_force and the same spec with a different crank mass, so that
every artifact differs between them) alternately into one directory, and kill -9s each
compile at a random instant: a third anywhere in the run (uniform over 0-1.1x the measured
duration of a compile), two thirds in the write (uniform over 3x the measured time of the
write, from the moment the temporary directory beside the output appears).
After every kill the directory must exist and hold exactly one of the two complete outputs
(byte for byte, manifest included): never missing, never a mix. Also starts pairs of
concurrent compiles into the directory, which must both succeed and leave one output.
Prints the figures.
"""

from __future__ import annotations

import hashlib
import json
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


def whole(files: dict[str, bytes]) -> bool:
    """One compile's complete output: exactly the files its manifest lists, each with the
    SHA-256 listed there."""
    try:
        entries = json.loads(files[".balance-manifest.json"])["entries"]
    except (KeyError, ValueError):
        return False
    if set(files) != set(entries) | {".balance-manifest.json"}:
        return False
    return all(hashlib.sha256(files[n]).hexdigest() == sha for n, sha in entries.items())


def snapshot(d: Path) -> dict[str, bytes] | None:
    if not d.is_dir():
        return None
    return {p.name: p.read_bytes() for p in d.iterdir()}


def _write_time(out: Path) -> float:
    """Seconds a write_atomically of this output takes here (temporary directory, files,
    fsync, swap, removal of the old one), times 3 so that kills also land after it."""
    sys.path.insert(0, str(REPO))
    from compiler.output import MANIFEST, write_atomically

    files = {p.name: p.read_text(encoding="utf-8") for p in out.iterdir() if p.name != MANIFEST}
    manifest = (out / MANIFEST).read_text(encoding="utf-8")
    t0 = time.perf_counter()
    for _ in range(5):
        write_atomically(out, files, manifest)
    return 3.0 * (time.perf_counter() - t0) / 5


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
        write_time = _write_time(out)
        counts = {"old": 0, "new": 0, "finished": 0, "in_write": 0}
        bad = []
        for i in range(n):
            spec = (other, SPEC)[i % 2]
            before = snapshot(out)
            proc = subprocess.Popen(
                argv(spec, out), env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
            )
            if i % 3 == 0:  # a third of the kills anywhere in the run
                time.sleep(rng.uniform(0.0, duration * 1.1))
            else:  # the others in the write: once the temporary directory appears, within
                # the time the write and swap take (some ms), or just after
                while proc.poll() is None and not any(
                    p.name.startswith(".out.tmp-") for p in root.iterdir()
                ):
                    time.sleep(0.0005)
                time.sleep(rng.uniform(0.0, write_time))
            if proc.poll() is None:
                os.kill(proc.pid, signal.SIGKILL)
            else:
                counts["finished"] += 1
            proc.wait()
            after = snapshot(out)
            if any(p.name.startswith(".out.tmp-") for p in root.iterdir()):
                counts["in_write"] += 1  # killed with the new output half written or swapped
            if after is None or not whole(after):
                bad.append((i, None if after is None else sorted(after)))
            elif after == before:
                counts["old"] += 1
            elif after == expected[(i + 1) % 2]:
                counts["new"] += 1
            else:  # whole, but neither output: the code changed under the script
                bad.append((i, ["a complete output of another compiler version"]))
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
            final = snapshot(out)
            if codes == [0, 0] and final is not None and whole(final) and final in expected:
                concurrent_ok += 1
        subprocess.run(argv(SPEC, out), env=env(), check=True, capture_output=True)
        leftovers_after = sorted(p.name for p in root.iterdir() if p.name.startswith(".out"))
    print(
        f"compile takes {duration:.2f} s, its write {write_time / 3 * 1e3:.1f} ms; {n} compiles "
        "killed with SIGKILL at random instants (1/3 anywhere, 2/3 within 3x the write time "
        "after the temporary directory appeared)"
    )
    print(
        f"after the kill: old output intact {counts['old']}, new output complete "
        f"{counts['new']} (of which {counts['finished']} had finished before the kill), "
        f"missing or mixed {len(bad)}"
    )
    print(
        "kills that stranded a temporary directory (during the write or just after the "
        f"swap): {counts['in_write']}; each was removed by the next compile"
    )
    print(
        f"temporary directories left at the end: {len(leftovers)} (after one more compile: "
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
