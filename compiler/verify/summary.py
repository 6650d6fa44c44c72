"""The result of `balance verify`: the checks, the criteria, a before/after table and
JSON."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from compiler.ir.claims import SHAKING_MOMENT_ANY_MOTION, SHAKING_MOMENT_CONSTANT_SPEED, Claim
from compiler.verify.criteria import Criterion, finite, ratio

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
    # the first input's joint kind: its peak effort is a torque (N m) or a force (N)
    first_input: str = "revolute"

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
    @property
    def stages(self) -> tuple[str, ...]:
        """The design stages checked, in order (original first, balanced last)."""
        return tuple(self.exact)

    def table(self) -> str:
        lines = self._preamble()
        lines += self._rows()
        lines.append("")
        lines += [c.line() for c in self.criteria]
        lines.append("")
        lines += self._notes()
        return "\n".join(lines) + "\n"

    def _preamble(self) -> list[str]:
        """What was checked: the design, the files, the exact, law and dynamic checks."""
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
        return lines

    def _rows(self) -> list[str]:
        """The before/after table: one column per design stage and the ratio."""
        stages = self.stages
        w = max(14, *(len(m) + 2 for m in stages))
        head = f"{'':34}" + "".join(f"{m:>{w}}" for m in stages) + f"{'ratio':>12}"
        rows = [head, "-" * len(head)]

        def row(label: str, values: dict[str, float]) -> None:
            cells = "".join(f"{values[m]:{w}.6g}" if m in values else f"{'-':>{w}}" for m in stages)
            rows.append(f"{label:34}{cells}{ratio(values['balanced'], values['original']):12.3e}")

        ex = self.exact
        row("exact peak |F| (N)", {m: ex[m].peak_force for m in stages})
        row("exact RMS |F| (N)", {m: ex[m].rms_force for m in stages})
        row("exact peak |M| (N m)", {m: ex[m].peak_moment for m in stages})
        row("exact RMS |M| (N m)", {m: ex[m].rms_moment for m in stages})
        row("input torque peak, Drake ID (N m)", {m: self.torque_peak(m) for m in stages})
        if self.compared is not None:
            c = self.compared
            row(
                "input torque peak, kinematic (N m)",
                {m: float(np.max(np.abs(c[m].kinematic_torque))) for m in stages},
            )
        if self.random is not None:
            peaks = self.random.peaks
            for key, label in (
                ("momentum", "random states peak |L| (kg m/s)"),
                ("force", "random states peak |dL/dt| (N)"),
                ("angular", "random states peak |H| (kg m^2/s)"),
                ("moment", "random states peak |dH/dt| (N m)"),
            ):
                row(label, {m: peaks[m][key] for m in stages})
        if self.law is not None:
            lx = self.law.exact
            row("law peak |F| (N)", {m: lx[m].peak_force for m in lx})
            row("law peak |M| (N m)", {m: lx[m].peak_moment for m in lx})
            row(
                "law input torque peak, Drake ID (N m)",
                {m: lx[m].peak_input_torque for m in lx},
            )
        if self.dynamic is not None:
            d = self.dynamic
            for half, tag in ((False, "dt"), (True, "dt/2")):
                runs = {m: d.run(m, half) for m in stages}
                row(f"dynamic peak |F| @{tag} (N)", {m: r.peak_force for m, r in runs.items()})
                row(f"dynamic RMS |F| @{tag} (N)", {m: r.rms_force for m, r in runs.items()})
                row(f"dynamic peak |M| @{tag} (N m)", {m: r.peak_moment for m, r in runs.items()})
                row(f"dynamic RMS |M| @{tag} (N m)", {m: r.rms_moment for m, r in runs.items()})
            row("input torque peak, simulated (N m)", {m: d.run(m).peak_torque for m in stages})
        return rows

    def _notes(self) -> list[str]:
        """Closure, the comparison with the compiler, the dynamic check's convergence, the
        times and the verdict."""
        lines: list[str] = []
        lines.append(
            "closure from the files: max residual "
            f"{max(self.exact[m].closed.residual for m in self.stages):.2e} m "
            f"(at q = 0: {max(self.exact[m].assembly_residual for m in self.stages):.2e} m), "
            f"<= {max(self.exact[m].closed.iterations for m in self.stages)} Newton steps a "
            "sample, conditioning >= "
            f"{min(self.exact[m].closed.conditioning for m in self.stages):.2e}"
        )
        if self.compared is not None:
            c = self.compared
            lines.append(
                f"files vs kinematics engine ({self.compiler_note}): max |L| difference "
                f"{max(c[m].momentum_difference for m in self.stages):.2e} kg m/s, max |H| "
                f"{max(c[m].angular_momentum_difference for m in self.stages):.2e} kg m^2/s, "
                f"body points {max(c[m].point_difference for m in self.stages):.2e} m, joint "
                f"coordinates {max(c[m].joint_difference for m in self.stages):.2e}"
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
                + ", ".join(f"{m} {self.torque_difference(m):.2%}" for m in self.stages)
            )
        timing = ", ".join(f"exact {m} {self.exact[m].seconds:.2f} s" for m in self.stages)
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
        return lines

    def as_dict(self) -> dict[str, Any]:
        torque: dict[str, Any] = {}
        for m in self.stages:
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
                **{m: self.exact[m].as_dict() for m in self.stages},
            },
            "compiler": {
                "note": self.compiler_note,
                **{
                    m: None if self.compared is None else self.compared[m].as_dict()
                    for m in self.stages
                },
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
