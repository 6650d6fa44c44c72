"""The result of `balance verify`: the checks, the criteria, a before/after table and
JSON."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from compiler.ir.claims import SHAKING_MOMENT_ANY_MOTION, SHAKING_MOMENT_CONSTANT_SPEED, Claim
from compiler.verify.criteria import MODELS, Criterion, finite, ratio

if TYPE_CHECKING:
    from compiler.verify.compare import CompilerComparison
    from compiler.verify.dynamic import DynamicCheck
    from compiler.verify.file_check import FileCheck
    from compiler.verify.law_check import LawCheck
    from compiler.verify.random_states import RandomCheck


@dataclass(frozen=True)
class VerifyReport:
    name: str
    strategy: str
    claims: tuple[Claim, ...]
    samples: int
    directory: str  # the verified directory
    exact: dict[str, FileCheck]  # by model, closed from the files
    compared: dict[str, CompilerComparison] | None  # the compiler's kinematics, if any
    compiler_note: str  # where the compiler's design came from, or why there is none
    random: RandomCheck | None
    dynamic: DynamicCheck | None
    # peak input torque over the simulated input angles (the engine's where available),
    # by model: what the simulation's actuator effort peak is compared with
    kinematic_torque_simulated: dict[str, float]
    criteria: tuple[Criterion, ...]
    files: tuple[str, ...]  # written into the report directory
    pydrake_import_seconds: float
    seconds: float
    law: LawCheck | None = None  # the exact check under the spec's motion law

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.criteria)

    @property
    def failed(self) -> list[str]:
        return [c.name for c in self.criteria if not c.passed]

    @property
    def force_ratio(self) -> float:
        return ratio(self.exact["balanced"].peak_force, self.exact["original"].peak_force)

    @property
    def moment_ratio(self) -> float:
        return ratio(self.exact["balanced"].peak_moment, self.exact["original"].peak_moment)

    def torque_peak(self, model: str) -> float:
        """Peak input torque along the drive, Drake's inverse dynamics from the file."""
        return self.exact[model].peak_input_torque

    def simulated_torque_peak(self, model: str) -> float | None:
        return None if self.dynamic is None else self.dynamic.run(model).peak_torque

    def torque_difference(self, model: str) -> float | None:
        """Relative difference of the simulated input torque peak from the kinematic one
        over the same input angles."""
        sim = self.simulated_torque_peak(model)
        if sim is None:
            return None
        kin = self.kinematic_torque_simulated[model]
        return ratio(abs(sim - kin), kin)

    @property
    def moment_claimed(self) -> bool:
        return (
            SHAKING_MOMENT_CONSTANT_SPEED in self.claims or SHAKING_MOMENT_ANY_MOTION in self.claims
        )

    # ---- text -----------------------------------------------------------------------
    def table(self) -> str:
        o, b = self.exact["original"], self.exact["balanced"]
        lines = [
            f"{self.name}: Drake verification ({self.strategy}; claims {', '.join(self.claims)})",
            f"files: {self.directory}",
            f"exact: d/dt of Drake's momentum along the drive, {self.samples} samples, every "
            "joint state closed from the files (Newton on the constraints; autodiff)",
        ]
        if self.law is not None:
            lines.append(
                f"law: the same under the spec's law ({self.law.description}), crank "
                f"acceleration up to {float(np.max(np.abs(self.law.crank_acceleration))):.4g} "
                "rad/s^2"
            )
        if self.dynamic is not None:
            d = self.dynamic
            lines.append(
                f"dynamic: plant.py, SAP, dt = {d.dt:g} s and {d.dt / 2:g} s, {d.cycles} "
                f"period(s) of {d.period:g} s (one turn of a single input, or the law's "
                f"ramp) after a {d.warmup:g}-period warm-up"
            )
        head = f"{'':34}{'original':>14}{'balanced':>14}{'ratio':>12}"
        rows = [head, "-" * len(head)]

        def row(label: str, a: float, c: float) -> None:
            rows.append(f"{label:34}{a:14.6g}{c:14.6g}{ratio(c, a):12.3e}")

        row("exact peak |F| (N)", o.peak_force, b.peak_force)
        row("exact RMS |F| (N)", o.rms_force, b.rms_force)
        row("exact peak |M| (N m)", o.peak_moment, b.peak_moment)
        row("exact RMS |M| (N m)", o.rms_moment, b.rms_moment)
        row(
            "input torque peak, Drake ID (N m)",
            self.torque_peak("original"),
            self.torque_peak("balanced"),
        )
        if self.compared is not None:
            co, cb = self.compared["original"], self.compared["balanced"]
            row(
                "input torque peak, kinematic (N m)",
                float(np.max(np.abs(co.kinematic_torque))),
                float(np.max(np.abs(cb.kinematic_torque))),
            )
        if self.random is not None:
            peaks = self.random.peaks
            for key, label in (
                ("momentum", "random states peak |L| (kg m/s)"),
                ("force", "random states peak |dL/dt| (N)"),
                ("angular", "random states peak |H| (kg m^2/s)"),
                ("moment", "random states peak |dH/dt| (N m)"),
            ):
                row(label, peaks["original"][key], peaks["balanced"][key])
        if self.law is not None:
            lo, lb = self.law.exact["original"], self.law.exact["balanced"]
            row("law peak |F| (N)", lo.peak_force, lb.peak_force)
            row("law peak |M| (N m)", lo.peak_moment, lb.peak_moment)
            row("law input torque peak, Drake ID (N m)", lo.peak_input_torque, lb.peak_input_torque)
        if self.dynamic is not None:
            d = self.dynamic
            for half, tag in ((False, "dt"), (True, "dt/2")):
                do, db = d.run("original", half), d.run("balanced", half)
                row(f"dynamic peak |F| @{tag} (N)", do.peak_force, db.peak_force)
                row(f"dynamic RMS |F| @{tag} (N)", do.rms_force, db.rms_force)
                row(f"dynamic peak |M| @{tag} (N m)", do.peak_moment, db.peak_moment)
                row(f"dynamic RMS |M| @{tag} (N m)", do.rms_moment, db.rms_moment)
            do, db = d.run("original"), d.run("balanced")
            row("input torque peak, simulated (N m)", do.peak_torque, db.peak_torque)
        lines += rows
        lines.append("")
        lines += [c.line() for c in self.criteria]
        lines.append("")
        lines.append(
            "closure from the files: max residual "
            f"{max(self.exact[m].closed.residual for m in MODELS):.2e} m "
            f"(at q = 0: {max(self.exact[m].assembly_residual for m in MODELS):.2e} m), "
            f"<= {max(self.exact[m].closed.iterations for m in MODELS)} Newton steps a "
            f"sample, conditioning >= {min(self.exact[m].closed.conditioning for m in MODELS):.2e}"
        )
        if self.compared is not None:
            c = self.compared
            lines.append(
                f"files vs kinematics engine ({self.compiler_note}): max |L| difference "
                f"{max(c[m].momentum_difference for m in MODELS):.2e} kg m/s, max |H| "
                f"{max(c[m].angular_momentum_difference for m in MODELS):.2e} kg m^2/s, "
                f"body points {max(c[m].point_difference for m in MODELS):.2e} m, joint "
                f"coordinates {max(c[m].joint_difference for m in MODELS):.2e}"
            )
        else:
            lines.append(f"files vs kinematics engine: not compared ({self.compiler_note})")
        if self.dynamic is not None:
            d = self.dynamic
            lines.append(
                f"dt-convergence of the dynamic force ratio: {d.force_ratio:.3e} at dt, "
                f"{d.force_ratio_half:.3e} at dt/2, quotient {d.convergence:.2f} "
                "(2 = first order in dt)"
            )
            moment = f", peak |M| {d.extrapolated_moment_ratio:.3e}" if self.moment_claimed else ""
            lines.append(
                "extrapolated to dt -> 0 (2 W(dt/2) - W(dt)): balanced / original peak |F| "
                f"{d.extrapolated_force_ratio:.3e}{moment}"
            )
            lines.append(
                "simulated vs kinematic input torque peak (same input angles): "
                + ", ".join(f"{m} {self.torque_difference(m):.2%}" for m in MODELS)
            )
        timing = ", ".join(f"exact {m} {self.exact[m].seconds:.2f} s" for m in MODELS)
        if self.random is not None:
            timing += f", random states {self.random.seconds:.2f} s"
        if self.dynamic is not None:
            timing += f", dynamic {self.dynamic.seconds:.2f} s"
        lines.append(
            f"time: {timing}, total {self.seconds:.2f} s "
            f"(pydrake import {self.pydrake_import_seconds:.2f} s)"
        )
        verdict = "PASS" if self.passed else f"FAIL ({', '.join(self.failed)})"
        lines.append(f"verdict: {verdict}")
        return "\n".join(lines) + "\n"

    def as_dict(self) -> dict[str, Any]:
        torque: dict[str, Any] = {}
        for m in MODELS:
            torque[m] = {
                "drake_peak": self.torque_peak(m),
                "kinematic_peak": None
                if self.compared is None
                else float(np.max(np.abs(self.compared[m].kinematic_torque))),
                "simulated_peak": self.simulated_torque_peak(m),
                "kinematic_peak_simulated_angles": self.kinematic_torque_simulated.get(m),
                "relative_difference": self.torque_difference(m),
            }
        return {
            "name": self.name,
            "strategy": self.strategy,
            "claims": list(self.claims),
            "passed": self.passed,
            "criteria": [c.as_dict() for c in self.criteria],
            "directory": self.directory,
            "exact": {
                "samples": self.samples,
                "force_ratio": finite(self.force_ratio),
                "moment_ratio": finite(self.moment_ratio),
                "original": self.exact["original"].as_dict(),
                "balanced": self.exact["balanced"].as_dict(),
            },
            "compiler": {
                "note": self.compiler_note,
                "original": None if self.compared is None else self.compared["original"].as_dict(),
                "balanced": None if self.compared is None else self.compared["balanced"].as_dict(),
            },
            "law": None if self.law is None else self.law.as_dict(),
            "random_states": None if self.random is None else self.random.as_dict(),
            "dynamic": None if self.dynamic is None else self.dynamic.as_dict(),
            "input_torque": torque,
            "files": list(self.files),
            "seconds": {"total": self.seconds, "pydrake_import": self.pydrake_import_seconds},
        }

    def to_json(self) -> str:
        return json.dumps(json_safe(self.as_dict()), indent=2) + "\n"


def json_safe(x: Any) -> Any:
    if isinstance(x, float):
        return finite(x)
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [json_safe(v) for v in x]
    return x
