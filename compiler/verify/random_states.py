"""Random states: what a balanced design claims for EVERY motion, checked away from the
drive.

A force-balanced mechanism keeps its centre of mass still for every motion: its linear
momentum vanishes at every configuration and every input velocity, and so does the
shaking force at every input acceleration. A design that claims the moment for any motion
(`shaking_moment_any_motion`) has zero angular momentum in every state as well. (The
Assur-group designs are moment balanced at constant speed only: their angular momentum is
c times the input speed, so it is not judged at random states unless claimed.)

Each draw (seeded, deterministic): a random sample of the drive, input positions moved
from it by up to `spread` of each input's range of motion (uniform), closed from the file
by continuation from that sample (both models; a draw that does not assemble or is
singular in either is skipped, and at least `min_accepted` must remain), then random input
velocities and accelerations (normal, scaled by the drive's rates). Judged: the peak over
the draws of the balanced model's |L| and |dL/dt| (and |H|, |dH/dt|) against the
original's at the same input states.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.verify.closure import ClosureError
from compiler.verify.file_check import FileCheck, FileModel
from compiler.verify.plan import Drive, RandomStates

R = NDArray[np.float64]
MODELS = ("original", "balanced")
DEFAULT_SPAN = 0.1  # rad or m: the spread of an input that does not move along the drive


@dataclass(frozen=True)
class RandomCheck:
    draws: int
    accepted: int
    min_accepted: int
    # peak over the accepted draws, by model: |L|, |dL/dt|, |H|, |dH/dt|
    peaks: dict[str, dict[str, float]]
    seconds: float

    def ratio(self, quantity: str) -> float:
        o, b = self.peaks["original"][quantity], self.peaks["balanced"][quantity]
        if o == 0:
            return 0.0 if b == 0 else float("inf")
        return b / o

    def as_dict(self) -> dict[str, Any]:
        return {
            "draws": self.draws,
            "accepted": self.accepted,
            "min_accepted": self.min_accepted,
            "peaks": self.peaks,
            "ratios": {k: self.ratio(k) for k in ("momentum", "force", "angular", "moment")},
            "seconds": self.seconds,
        }


def check_random(
    models: dict[str, FileModel],
    along: dict[str, FileCheck],
    drive: Drive,
    params: RandomStates,
) -> RandomCheck:
    t0 = time.perf_counter()
    rng = np.random.default_rng(params.seed)
    q_in, _, _ = drive.states()
    span = np.ptp(q_in, axis=0)
    span = np.where(span > 0, span, DEFAULT_SPAN)
    rate = np.array([abs(i.rate) or 1.0 for i in drive.inputs])
    n, k = q_in.shape
    peaks = {m: {"momentum": 0.0, "force": 0.0, "angular": 0.0, "moment": 0.0} for m in models}
    accepted = 0
    for _ in range(params.draws):
        # every random number of a draw is taken, accepted or not: the sequence is fixed
        sample = int(rng.integers(n))
        target = q_in[sample] + params.spread * span * rng.uniform(-1.0, 1.0, k)
        v_in = rate * rng.standard_normal(k)
        a_in = rate**2 * rng.standard_normal(k)
        states = {}
        try:
            for m in models:  # every design stage
                lc = models[m].closure
                q = lc.walk(along[m].closed.q[sample], target)
                qs, v, vd, *_ = lc.state(q, target, v_in, a_in)
                states[m] = (qs, v, vd)
        except ClosureError:
            continue
        accepted += 1
        for m, (qs, v, vd) in states.items():
            lin, ang, dlin, dang = models[m].momentum(qs[None], v[None], vd[None])
            p = peaks[m]
            p["momentum"] = max(p["momentum"], float(np.linalg.norm(lin[0])))
            p["force"] = max(p["force"], float(np.linalg.norm(dlin[0])))
            p["angular"] = max(p["angular"], float(np.linalg.norm(ang[0])))
            p["moment"] = max(p["moment"], float(np.linalg.norm(dang[0])))
    return RandomCheck(
        draws=params.draws,
        accepted=accepted,
        min_accepted=params.min_accepted,
        peaks=peaks,
        seconds=time.perf_counter() - t0,
    )
