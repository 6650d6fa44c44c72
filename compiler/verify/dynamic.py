"""Dynamic check: the emitted `plant.py` simulates both designs (SAP, discrete time).

The directory's plant.py runs its own `simulate` (in a subprocess with a time limit, on
the bytes verify read: compiler.verify.plant_run), so what is verified is the artifact
users get. SAP regularises the loop constraints: the
residual shaking force of a balanced design is first order in the time step (DRAKE-NOTES),
so each design runs at `dt` and `dt / 2` and the check reports both ratios and their
quotient (about 2 for first order). The two runs also give, sample by sample, the
Richardson extrapolation 2 W(dt/2) - W(dt) of the shaking wrench W: its first-order
error removed, it estimates the continuous-time wrench, which must vanish for a balanced
design (the exact check's claim, reached here from the dynamics alone). Every run starts
with a warm-up (plant.py's WARMUP_TURNS, from the kinematic state a fraction of a turn
before the initial configuration: the constraint forces build up over the first steps),
so the statistics cover whole recorded turns.
"""

from __future__ import annotations

import hashlib
import math
import time
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

R = NDArray[np.float64]
MODELS = ("original", "balanced")


@dataclass(frozen=True)
class RunStats:
    model: str
    dt: float
    steps: int
    peak_force: float
    rms_force: float
    peak_moment: float
    rms_moment: float
    peak_torque: float  # input actuator effort
    seconds: float

    def as_dict(self) -> dict[str, Any]:
        return {
            "model": self.model,
            "dt": self.dt,
            "steps": self.steps,
            "peak_force": self.peak_force,
            "rms_force": self.rms_force,
            "peak_moment": self.peak_moment,
            "rms_moment": self.rms_moment,
            "peak_torque": self.peak_torque,
            "seconds": self.seconds,
        }


@dataclass(frozen=True)
class DynamicCheck:
    dt: float
    cycles: int
    warmup: float  # turns simulated before the recorded ones
    period: float  # s, of the motion (plant.py's PERIOD)
    runs: dict[str, RunStats]  # keys "<model>@dt", "<model>@dt/2"
    series: dict[str, dict[str, R]]  # the runs at dt, by model (arrays of plant.simulate)
    series_half: dict[str, dict[str, R]]  # the runs at dt / 2
    seconds: float

    def run(self, model: str, half: bool = False) -> RunStats:
        return self.runs[f"{model}@{'dt/2' if half else 'dt'}"]

    @property
    def force_ratio(self) -> float:
        return ratio(self.run("balanced").peak_force, self.run("original").peak_force)

    @property
    def force_ratio_half(self) -> float:
        return ratio(self.run("balanced", True).peak_force, self.run("original", True).peak_force)

    @property
    def moment_ratio(self) -> float:
        return ratio(self.run("balanced").peak_moment, self.run("original").peak_moment)

    @property
    def moment_ratio_half(self) -> float:
        return ratio(self.run("balanced", True).peak_moment, self.run("original", True).peak_moment)

    def extrapolated(self, model: str) -> dict[str, R]:
        """2 W(dt/2) - W(dt) at the recorded instants of the run at dt (fx, fy, mz) that lie
        within the run at dt/2. W(dt/2) is interpolated linearly in time: exact where the
        instants coincide (the warm-up a whole number of steps), else an O(dt^2) error."""
        a, b = self.series[model], self.series_half[model]
        inside = (a["t"] >= b["t"][0]) & (a["t"] <= b["t"][-1])
        t = a["t"][inside]
        return {k: 2.0 * np.interp(t, b["t"], b[k]) - a[k][inside] for k in ("fx", "fy", "mz")}

    def extrapolated_peaks(self, model: str) -> tuple[float, float]:
        """Peak |F| and peak |M| of the extrapolated shaking wrench of `model`."""
        w = self.extrapolated(model)
        return float(np.max(np.hypot(w["fx"], w["fy"]))), float(np.max(np.abs(w["mz"])))

    @property
    def extrapolated_force_ratio(self) -> float:
        return ratio(self.extrapolated_peaks("balanced")[0], self.extrapolated_peaks("original")[0])

    @property
    def extrapolated_moment_ratio(self) -> float:
        return ratio(self.extrapolated_peaks("balanced")[1], self.extrapolated_peaks("original")[1])

    @property
    def convergence(self) -> float:
        """Force ratio at dt over force ratio at dt / 2: about 2 when first order in dt."""
        return ratio(self.force_ratio, self.force_ratio_half)

    def as_dict(self) -> dict[str, Any]:
        return {
            "dt": self.dt,
            "cycles": self.cycles,
            "warmup_turns": self.warmup,
            "force_ratio": self.force_ratio,
            "force_ratio_half_dt": self.force_ratio_half,
            "moment_ratio": self.moment_ratio,
            "moment_ratio_half_dt": self.moment_ratio_half,
            "dt_convergence": self.convergence,
            "extrapolated_force_ratio": self.extrapolated_force_ratio,
            "extrapolated_moment_ratio": self.extrapolated_moment_ratio,
            "runs": [self.runs[k].as_dict() for k in self.runs],
            "seconds": self.seconds,
        }


def ratio(a: float, b: float) -> float:
    if b == 0:
        return 0.0 if a == 0 else math.inf
    return a / b


def load_plant_module(plant_py: Path) -> ModuleType:
    """Import a generated plant.py under a private module name (not added to sys.modules,
    so two output directories never share one module): for tests of the emitted scripts;
    verify runs plant.py in a subprocess instead (compiler.verify.plant_run). The source is
    compiled in memory: no `__pycache__` is written next to it."""
    tag = hashlib.sha1(str(plant_py.resolve()).encode()).hexdigest()[:12]
    source = plant_py.read_bytes()
    module = ModuleType(f"_balance_plant_{tag}")
    module.__file__ = str(plant_py)
    exec(compile(source, str(plant_py), "exec"), module.__dict__)  # the emitted artifact
    return module


def run_stats(model: str, dt: float, run: dict[str, R], seconds: float) -> RunStats:
    force = np.hypot(run["fx"], run["fy"])
    return RunStats(
        model=model,
        dt=dt,
        steps=int(len(run["t"])),
        peak_force=float(np.max(force)),
        rms_force=float(np.sqrt(np.mean(force**2))),
        peak_moment=float(np.max(np.abs(run["mz"]))),
        rms_moment=float(np.sqrt(np.mean(run["mz"] ** 2))),
        peak_torque=float(np.max(np.abs(run["torque"]))),
        seconds=seconds,
    )


SERIES = ("t", "fx", "fy", "mz", "torque", "crank_angle")  # what verify reads of a run


def check_dynamic(
    model_dir: Path,
    dt: float | None = None,
    cycles: int | None = None,
    models: tuple[str, ...] = MODELS,
) -> DynamicCheck:
    """Simulate every design stage in `models` (original first, balanced last) with the
    plant.py in `model_dir` at dt and dt / 2 (dt, cycles default to the script's
    TIME_STEP and CYCLES, i.e. the spec's), in a subprocess (compiler.verify.plant_run)."""
    from compiler.verify.plant_run import Call, PlantError, run_plant

    t_all = time.perf_counter()
    turns: Any = {"const": "CYCLES"} if cycles is None else int(cycles)
    calls, labels = [], []
    for label, scale in (("dt", 1.0), ("dt/2", 0.5)):
        for model in models:
            h = {"const": "TIME_STEP", "times": scale} if dt is None else dt * scale
            calls.append(Call("simulate", ({"file": f"{model}.sdf"}, h, turns), keys=SERIES))
            labels.append((label, model))
    constants = ["TIME_STEP", "CYCLES", "WARMUP_TURNS", "PERIOD"]
    plant = run_plant(model_dir, [f"{m}.sdf" for m in models], constants, calls)
    try:
        c = {k: float(plant.constants[k]) for k in constants}
    except ValueError:
        raise PlantError(
            model_dir / "plant.py", f"{', '.join(constants)} must be numbers"
        ) from None
    step = c["TIME_STEP"] if dt is None else float(dt)
    runs: dict[str, RunStats] = {}
    series: dict[str, dict[str, R]] = {}
    series_half: dict[str, dict[str, R]] = {}
    for (label, model), result, seconds in zip(labels, plant.results, plant.seconds, strict=True):
        store = series if label == "dt" else series_half
        store[model] = result
        h = step if label == "dt" else step / 2
        runs[f"{model}@{label}"] = run_stats(model, h, result, seconds)
    return DynamicCheck(
        dt=step,
        cycles=int(c["CYCLES"]) if cycles is None else int(cycles),
        warmup=c["WARMUP_TURNS"],
        period=c["PERIOD"],
        runs=runs,
        series=series,
        series_half=series_half,
        seconds=time.perf_counter() - t_all,
    )
