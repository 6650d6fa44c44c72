"""The verdict of `balance verify`: criteria, each a measured value against a limit.

Judged on the files alone (the states closed from each SDFormat's own numbers), following
the design's claims:
- `loop_closure`: the file's constraints hold at q = 0 (its assembled configuration) and
  along the drive after Newton (m);
- `exact_force_ratio` (claim shaking_force), `exact_moment_ratio`
  (shaking_moment_constant_speed or shaking_moment_any_motion): peak shaking force /
  moment, balanced / original, along the drive at constant speed, exact (d/dt of Drake's
  momentum); under the spec's motion law, `law_force_ratio` and `law_moment_ratio`
  (compiler.verify.law_check);
- `random_states_accepted`, `random_momentum_ratio`, `random_force_ratio` (shaking_force):
  linear momentum and its rate at random configurations, input velocities and
  accelerations, balanced / original peak; `random_angular_momentum_ratio`,
  `random_moment_ratio` only for shaking_moment_any_motion (a design balanced at constant
  speed keeps H = c * speed);
- the dynamic (SAP) criteria of compiler.verify.dynamic when it runs.
Against the compiler (a separate question: a compiler bug, not a defect of the file):
- `drake_matches_kinematics`: Drake's momentum at the file-closed states against the
  kinematics engine's, relative to the gross momentum;
- `closure_matches_kinematics`: body points of the file-closed states against the
  engine's, relative to the model's size;
- `input_torque_matches_drake`: Drake's inverse dynamics projected onto the input at the
  file-closed states against the engine's Lagrangian torque, relative to its peak.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from compiler.ir.claims import (
    SHAKING_FORCE,
    SHAKING_MOMENT_ANY_MOTION,
    SHAKING_MOMENT_CONSTANT_SPEED,
    Claim,
)

if TYPE_CHECKING:
    from compiler.verify.compare import CompilerComparison
    from compiler.verify.dynamic import DynamicCheck
    from compiler.verify.file_check import FileCheck
    from compiler.verify.random_states import RandomCheck

MODELS = ("original", "balanced")
# The files against the kinematics engine (the SDFormat numbers are exact doubles: ~1e-14
# is left, and near a singular configuration the closure amplifies round-off).
CONSISTENCY = 1e-9
LOOP_GAP = 1e-9  # m, at q = 0 and along the drive
# SAP's PD-tracked input and regularised constraints vs the exact Lagrangian torque
TORQUE_AGREEMENT = 0.05


@dataclass(frozen=True)
class Criterion:
    name: str
    value: float
    limit: float
    passed: bool
    meaning: str
    at_least: bool = False  # passes when value >= limit (a count), else value < limit

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "value": finite(self.value),
            "limit": self.limit,
            "passed": self.passed,
            "meaning": self.meaning,
        }

    def line(self) -> str:
        mark = "PASS" if self.passed else "FAIL"
        if self.at_least:
            rel = ">=" if self.passed else "<"
            return f"{mark}  {self.name}: {self.value:g} {rel} {self.limit:g}  ({self.meaning})"
        rel = "<" if self.passed else ">="
        return f"{mark}  {self.name}: {self.value:.3e} {rel} {self.limit:.1e}  ({self.meaning})"


def criterion(name: str, value: float, limit: float, meaning: str) -> Criterion:
    return Criterion(name, value, limit, bool(value < limit), meaning)


def finite(x: float) -> float | str:
    return x if math.isfinite(x) else str(x)


def ratio(a: float, b: float) -> float:
    if b == 0:
        return 0.0 if a == 0 else math.inf
    return a / b


def file_criteria(
    claims: tuple[Claim, ...],
    exact: dict[str, FileCheck],
    random: RandomCheck | None,
    tol: dict[str, float],
) -> list[Criterion]:
    o, b = exact["original"], exact["balanced"]
    moment = SHAKING_MOMENT_CONSTANT_SPEED in claims or SHAKING_MOMENT_ANY_MOTION in claims
    out = [
        criterion(
            "loop_closure",
            max(max(e.assembly_residual, e.closed.residual) for e in exact.values()),
            LOOP_GAP,
            "max constraint gap (m) of the files at q = 0 and along the drive",
        )
    ]
    if SHAKING_FORCE in claims:
        out.append(
            criterion(
                "exact_force_ratio",
                ratio(b.peak_force, o.peak_force),
                tol["force_ratio"],
                "peak shaking force, balanced / original, exact, closed from the files",
            )
        )
    if moment:
        out.append(
            criterion(
                "exact_moment_ratio",
                ratio(b.peak_moment, o.peak_moment),
                tol["moment_ratio"],
                "peak shaking moment, balanced / original, exact, closed from the files",
            )
        )
    if random is not None:
        out.append(
            Criterion(
                "random_states_accepted",
                random.accepted,
                random.min_accepted,
                random.accepted >= random.min_accepted,
                f"random states that assemble in both files, of {random.draws} drawn",
                at_least=True,
            )
        )
        judged = []
        if SHAKING_FORCE in claims:
            judged += [("momentum", "linear momentum", "force_ratio")]
            judged += [("force", "shaking force", "force_ratio")]
        if SHAKING_MOMENT_ANY_MOTION in claims:
            judged += [("angular", "angular momentum", "moment_ratio")]
            judged += [("moment", "shaking moment", "moment_ratio")]
        names = {
            "momentum": "random_momentum_ratio",
            "force": "random_force_ratio",
            "angular": "random_angular_momentum_ratio",
            "moment": "random_moment_ratio",
        }
        for key, what, limit in judged:
            out.append(
                criterion(
                    names[key],
                    random.ratio(key),
                    tol[limit],
                    f"peak {what} at random states, balanced / original",
                )
            )
    return out


def compiler_criteria(
    compared: dict[str, CompilerComparison] | None, exact: dict[str, FileCheck], note: str
) -> list[Criterion]:
    """The files against the kinematics engine; failed, with the reason, when the
    compiler's design is not available (`note`)."""
    specs = (
        (
            "drake_matches_kinematics",
            "max momentum difference, Drake at the file-closed states - kinematics engine, "
            "relative to the gross momentum",
        ),
        (
            "closure_matches_kinematics",
            "max body point difference, file-closed - kinematics engine, relative to the size",
        ),
        (
            "input_torque_matches_drake",
            "max |Drake inverse dynamics (file-closed) - Lagrangian| input torque, relative "
            "to its peak",
        ),
    )
    if compared is None:
        return [Criterion(n, math.inf, CONSISTENCY, False, f"{m} ({note})") for n, m in specs]
    torque = []
    for m in compared:  # every design stage the compiler's design has
        kin = compared[m].kinematic_torque
        drake = exact[m].input_torque
        drake = drake[:, 0] if drake.ndim == 2 and kin.ndim == 1 else drake
        torque.append(ratio(float(np.max(np.abs(drake - kin))), float(np.max(np.abs(kin)))))
    values = (
        max(c.momentum_relative for c in compared.values()),
        max(c.points_relative for c in compared.values()),
        max(torque),
    )
    return [criterion(n, v, CONSISTENCY, m) for (n, m), v in zip(specs, values, strict=True)]


def dynamic_criteria(
    dyn: DynamicCheck, tol: dict[str, float], torque_sim: dict[str, float]
) -> list[Criterion]:
    out = [
        criterion(
            "dynamic_force_ratio",
            dyn.force_ratio,
            tol["dynamic_force_ratio"],
            f"peak shaking force, balanced / original, SAP at dt = {dyn.dt:g} s",
        ),
        criterion(
            "extrapolated_force_ratio",
            dyn.extrapolated_force_ratio,
            tol["extrapolated_force_ratio"],
            "peak shaking force, balanced / original, SAP extrapolated to dt -> 0 "
            "(2 F(dt/2) - F(dt))",
        ),
    ]
    # The input torque (the criterion that picks alpha) along the motion against the
    # simulated actuator effort at the same input angles.
    diffs = [ratio(abs(dyn.run(m).peak_torque - t), t) for m, t in torque_sim.items()]
    out.append(
        criterion(
            "input_torque_matches_simulation",
            max(diffs),
            TORQUE_AGREEMENT,
            "peak input torque, |simulated - Lagrangian| / Lagrangian, worse model",
        )
    )
    return out
