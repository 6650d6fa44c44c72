"""Results of a parameter study (the free angle alpha of an added Assur group)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from numpy.typing import NDArray


@dataclass(frozen=True)
class AlphaStudy:
    kind: str  # "RRR" | "RRP"
    alpha: NDArray[Any]  # rad, the swept values
    geometric: NDArray[Any]  # bool: the group never reaches a singular configuration
    admissible: NDArray[Any]  # bool: geometric and every k^2 > 0 and every mass > 0
    k_squared: dict[str, NDArray[Any]]  # body -> k^2 (m^2) per alpha
    counterweight_mass: dict[str, NDArray[Any]]  # body -> kg per alpha
    peak_torque: NDArray[Any]  # N m per alpha (NaN where not admissible)
    ranges: tuple[tuple[float, float], ...]  # admissible alpha intervals (rad), edges refined
    band: tuple[tuple[float, float], ...]  # geometric (singularity-free) intervals (rad)
    chosen: float  # rad
    optimum: float | None  # rad, argmin of peak torque over the admissible set
    criterion: str = "peak-input-torque"

    def worst(self) -> float | None:
        import numpy as np

        ok = self.admissible & np.isfinite(self.peak_torque)
        if not ok.any():
            return None
        return float(self.alpha[ok][np.argmax(self.peak_torque[ok])])
