"""The exact check under the spec's own motion law (servo law, start-up, braking), from
the files: every joint state closed from each SDFormat at the law's (angle, speed,
acceleration) samples as design.json's drive block records them, and the shaking force
and moment d/dt of Drake's momentum there (compiler.verify.file_check).

A design claims the moment either at constant speed only (H = c * crank speed: the
frame receives c * crank acceleration under any other law) or for any motion; the law's
criteria follow the claim, so a design moment-balanced at constant speed only that its
users run under a servo law fails here, naming the residual moment and the crank
acceleration it comes with.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from compiler.ir.claims import (
    SHAKING_FORCE,
    SHAKING_MOMENT_ANY_MOTION,
    SHAKING_MOMENT_CONSTANT_SPEED,
    Claim,
)
from compiler.verify.criteria import MODELS, Criterion, criterion, ratio
from compiler.verify.plan import Drive

if TYPE_CHECKING:
    from compiler.verify.file_check import FileCheck, FileModel

R = NDArray[np.float64]


@dataclass(frozen=True)
class LawCheck:
    description: str  # the law, in words
    crank_acceleration: R  # (n,) rad/s^2 at the samples
    crank_speed: R  # (n,) rad/s
    exact: dict[str, FileCheck]  # by model, under the law

    def peak_at(self, model: str) -> tuple[float, float, float]:
        """(peak |M| N m, crank acceleration, crank speed) at the sample of the peak."""
        mn = self.exact[model].moment_norm
        k = int(np.argmax(mn))
        return float(mn[k]), float(self.crank_acceleration[k]), float(self.crank_speed[k])

    def as_dict(self) -> dict[str, Any]:
        return {
            "law": self.description,
            "max_crank_acceleration": float(np.max(np.abs(self.crank_acceleration))),
            "speed_range": [float(np.min(self.crank_speed)), float(np.max(self.crank_speed))],
            "original": self.exact["original"].as_dict(),
            "balanced": self.exact["balanced"].as_dict(),
        }


def check_law(models: dict[str, FileModel], drive: Drive) -> LawCheck | None:
    """The exact check of both models under the drive's law; None at constant speed."""
    from compiler.verify.file_check import check_states

    inp = drive.law
    if inp is None:
        return None
    t, theta, alpha, q, v, a = drive.law_run()
    _, _, omega, _ = inp.motion.samples(inp.angle0, inp.speed, drive.samples)
    exact = {m: check_states(models[m], m, t, theta, q, v, a) for m in MODELS}
    return LawCheck(inp.motion.describe(inp.speed), alpha, omega, exact)


def law_criteria(
    claims: tuple[Claim, ...], law: LawCheck | None, tol: dict[str, float]
) -> list[Criterion]:
    if law is None:
        return []
    o, b = law.exact["original"], law.exact["balanced"]
    out = []
    if SHAKING_FORCE in claims:
        out.append(
            criterion(
                "law_force_ratio",
                ratio(b.peak_force, o.peak_force),
                tol["force_ratio"],
                f"peak shaking force under the spec's law ({law.description}), balanced / "
                "original, exact, closed from the files",
            )
        )
    any_motion = SHAKING_MOMENT_ANY_MOTION in claims
    if any_motion or SHAKING_MOMENT_CONSTANT_SPEED in claims:
        value = ratio(b.peak_moment, o.peak_moment)
        meaning = (
            f"peak shaking moment under the spec's law ({law.description}), balanced / "
            "original, exact, closed from the files"
        )
        c = criterion("law_moment_ratio", value, tol["moment_ratio"], meaning)
        if not c.passed:
            m, acc, w = law.peak_at("balanced")
            why = (
                "moment balanced at constant speed only"
                if not any_motion
                else "the moment is not balanced under the law"
            )
            c = Criterion(
                c.name,
                c.value,
                c.limit,
                False,
                f"{why}: {m:.3g} N m at {abs(acc):.3g} rad/s^2 (crank speed {w:.4g} rad/s) "
                f"under the spec's law ({law.description}); the original: "
                f"{o.peak_moment:.4g} N m"
                + ("; add balance.any_motion for the any-motion claim" if not any_motion else ""),
            )
        out.append(c)
    return out
