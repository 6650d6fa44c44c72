"""Dynamic check of a compiled Scott-Russell block: its emitted `plant.py` simulates the original
and the balanced design (SAP, discrete time, the actuated joints PD-driven along the
tabulated drive) at the script's time step dt and at dt / 2, as the linkages' check does
(compiler.verify.dynamic): the peak shaking force and moment, balanced / original, at dt,
and extrapolated to dt -> 0 (Richardson, 2 W(dt/2) - W(dt) sample by sample). SAP
regularises the loop constraints, so the residual of a balanced design is first order in
dt; the limits are the linkages' defaults (compiler.ir.config.Tolerances) for the force and,
as the block also claims a vanishing moment, the same limits for the moment."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from compiler.verify.dynamic import ratio

MODELS = ("original", "balanced")


@dataclass(frozen=True)
class BlockDynamic:
    dt: float
    peaks: dict[str, tuple[float, float]]  # "<model>@dt", "<model>@dt/2" -> (|F|, |M|)
    extrapolated: dict[str, tuple[float, float]]  # model -> (|F|, |M|) of 2 W(dt/2) - W(dt)
    seconds: float

    def ratio(self, i: int, half: bool = False) -> float:
        at = "dt/2" if half else "dt"
        return ratio(self.peaks[f"balanced@{at}"][i], self.peaks[f"original@{at}"][i])

    def extrapolated_ratio(self, i: int) -> float:
        return ratio(self.extrapolated["balanced"][i], self.extrapolated["original"][i])

    def criteria(self) -> list[tuple[str, float, float, bool]]:
        from compiler.ir.config import Tolerances

        tol = Tolerances()
        at_dt, to_zero = tol.dynamic_force_ratio, tol.extrapolated_force_ratio
        out = []
        for i, q in enumerate(("force", "moment")):
            for name, value, limit in (
                (f"dynamic_{q}_ratio", self.ratio(i), at_dt),
                (f"extrapolated_{q}_ratio", self.extrapolated_ratio(i), to_zero),
            ):
                out.append((name, value, limit, bool(value < limit)))
        return out

    def as_dict(self) -> dict[str, Any]:
        return {
            "dt": self.dt,
            "peaks": {k: {"force": f, "moment": m} for k, (f, m) in self.peaks.items()},
            "extrapolated": {
                k: {"force": f, "moment": m} for k, (f, m) in self.extrapolated.items()
            },
            "force_ratio": self.ratio(0),
            "force_ratio_half_dt": self.ratio(0, True),
            "moment_ratio": self.ratio(1),
            "moment_ratio_half_dt": self.ratio(1, True),
            "extrapolated_force_ratio": self.extrapolated_ratio(0),
            "extrapolated_moment_ratio": self.extrapolated_ratio(1),
            "seconds": self.seconds,
        }


def _peaks(run: dict[str, np.ndarray]) -> tuple[float, float]:
    return float(np.max(np.hypot(run["fx"], run["fy"]))), float(np.max(np.abs(run["mz"])))


def check_block_dynamic(directory: Path) -> BlockDynamic:
    """Run `directory`'s plant.py on original.sdf and balanced.sdf at dt and dt / 2."""
    from compiler.verify.plant_run import Call, PlantError, run_plant

    t0 = time.perf_counter()
    calls, labels = [], []
    for label, scale in (("dt", 1.0), ("dt/2", 0.5)):
        for model in MODELS:
            h = {"const": "TIME_STEP", "times": scale}
            calls.append(
                Call("simulate", ({"file": f"{model}.sdf"}, h), keys=("t", "fx", "fy", "mz"))
            )
            labels.append(f"{model}@{label}")
    plant = run_plant(Path(directory), [f"{m}.sdf" for m in MODELS], ["TIME_STEP"], calls)
    try:
        dt = float(plant.constants["TIME_STEP"])
    except ValueError:
        raise PlantError(Path(directory) / "plant.py", "TIME_STEP must be a number") from None
    runs: dict[str, dict[str, np.ndarray]] = dict(zip(labels, plant.results, strict=True))
    extrapolated = {}
    for model in MODELS:
        a, b = runs[f"{model}@dt"], runs[f"{model}@dt/2"]
        inside = (a["t"] >= b["t"][0]) & (a["t"] <= b["t"][-1])
        w = {
            k: 2.0 * np.interp(a["t"][inside], b["t"], b[k]) - a[k][inside]
            for k in ("fx", "fy", "mz")
        }
        extrapolated[model] = _peaks(w)
    return BlockDynamic(
        dt,
        {k: _peaks(r) for k, r in runs.items()},
        extrapolated,
        time.perf_counter() - t0,
    )
