"""`balance verify` of a design that claims `decoupled_dynamics` (a serial arm): the
criterion set of that claim, judged on the files (compiler.verify.arm_check).

Criteria (limit: design.json's verification.tolerance, 1e-9 by default):
- `reduced_mass_off_diagonal`: balanced.sdf's C^T M C, largest off-diagonal / smallest
  diagonal entry, over the random states;
- `reduced_mass_variation`: its diagonal's largest relative change over the states;
- `reduced_bias`: C^T (C(q, v) v) over max k * max q'^2;
- `gravity_variation`: the configuration-dependent part of C^T tau_g over m g reach (a
  constant load is allowed; it is reported);
- `k_matches_design`, `loads_match_design`: Drake's diagonal and constant loads against
  design.json's k_i and loads (the compiler's derivation against the file);
- `step_disturbance` (with the dynamic check): plant.py's step in one joint, the other
  joints' largest excursion over the step size (SAP's regularised mimic couplings leave a
  little: limit 1e-3).
The original's figures are printed beside (it is expected to be coupled).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from compiler.output import write_report_file
from compiler.verify.arm_check import (
    MODELS,
    ArmPlan,
    ModelFigures,
    StepFigures,
    check_model,
    check_step,
    load_arm_plan,
)
from compiler.verify.criteria import CONSISTENCY, Criterion, criterion, finite
from compiler.verify.files import model_text
from compiler.verify.plan import VerifyInputError

STEP_DISTURBANCE = 1e-3


@dataclass(frozen=True)
class ArmVerifyReport:
    name: str
    strategy: str
    claims: tuple[str, ...]
    directory: str
    samples: int
    figures: dict[str, ModelFigures]
    step: StepFigures | None
    criteria: tuple[Criterion, ...]
    files: tuple[str, ...]
    seconds: float

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.criteria)

    @property
    def failed(self) -> list[str]:
        return [c.name for c in self.criteria if not c.passed]

    def table(self) -> str:
        o, b = self.figures["original"], self.figures["balanced"]
        lines = [
            f"{self.name}: Drake verification ({self.strategy}; claims {', '.join(self.claims)})",
            f"files: {self.directory}",
            f"{self.samples} random configurations and velocities of the arm's joints; discs "
            "set through the files' drake:mimic couplings (C)",
        ]
        head = f"{'':40}{'original':>14}{'balanced':>14}"
        rows = [head, "-" * len(head)]
        for label, key in (
            ("C^T M C off-diagonal / diagonal", "off_diagonal"),
            ("C^T M C diagonal variation", "variation"),
            ("C^T bias / (k q'^2)", "bias"),
            ("gravity variation / (m g reach)", "gravity_variation"),
        ):
            rows.append(f"{label:40}{getattr(o, key):14.3e}{getattr(b, key):14.3e}")
        if self.step is not None:
            s = self.step
            rows.append(
                f"{'step ' + s.joint + ': other joints (rad|m)':40}"
                f"{s.disturbance['original']:14.3e}{s.disturbance['balanced']:14.3e}"
            )
        k = ", ".join(f"{x:.6g}" for x in b.diagonal)
        loads = ", ".join(f"{x:.6g}" for x in b.loads)
        rows.append(f"balanced: k_i = {k}; constant loads {loads}")
        verdict = ["", *(c.line() for c in self.criteria)]
        verdict.append(f"verdict: {'PASS' if self.passed else 'FAIL'} ({self.seconds:.2f} s)")
        return "\n".join(lines + rows + verdict)

    def summary_row(self) -> str:
        b = self.figures["balanced"]
        o = self.figures["original"]
        worst = max(b.off_diagonal, b.variation, b.bias, b.gravity_variation)
        coupled = max(o.off_diagonal, o.variation, o.bias)
        return (
            f"{self.name:22s} {self.strategy:19s} decoupling {worst:9.2e} (original coupling "
            f"{coupled:9.2e})  {'PASS' if self.passed else 'FAIL'}"
        )

    def to_json(self) -> str:
        doc = {
            "name": self.name,
            "strategy": self.strategy,
            "claims": list(self.claims),
            "directory": self.directory,
            "samples": self.samples,
            "passed": self.passed,
            "figures": {m: self.figures[m].as_dict() for m in MODELS},
            "step": None
            if self.step is None
            else {
                "joint": self.step.joint,
                "step": self.step.step,
                "disturbance": self.step.disturbance,
                "excursions": self.step.excursions,
                "seconds": self.step.seconds,
            },
            "criteria": [c.as_dict() for c in self.criteria],
            "files": list(self.files),
            "seconds": self.seconds,
        }
        return json.dumps(doc, indent=2, default=finite) + "\n"


def arm_criteria(
    plan: ArmPlan, figs: dict[str, ModelFigures], step: StepFigures | None
) -> list[Criterion]:
    b = figs["balanced"]
    tol = plan.tolerance
    out = [
        criterion(
            "reduced_mass_off_diagonal",
            b.off_diagonal,
            tol,
            "balanced C^T M C: largest off-diagonal / smallest diagonal",
        ),
        criterion(
            "reduced_mass_variation",
            b.variation,
            tol,
            "balanced C^T M C: change of the diagonal over the random states",
        ),
        criterion(
            "reduced_bias",
            b.bias,
            tol,
            "balanced C^T x bias term: no Coriolis or centripetal coupling",
        ),
        criterion(
            "gravity_variation",
            b.gravity_variation,
            tol,
            "balanced gravity forces: configuration-dependent part / (m g reach)",
        ),
    ]
    k_err = max(
        abs(d - plan.k[j]) / abs(plan.k[j]) for j, d in zip(plan.joints, b.diagonal, strict=True)
    )
    out.append(
        criterion(
            "k_matches_design",
            k_err,
            CONSISTENCY,
            "Drake's C^T M C diagonal against design.json's k_i",
        )
    )
    scale = max(max((abs(x) for x in b.loads), default=0.0), 1e-300)
    load_err = max(
        abs(x - plan.loads.get(j, 0.0)) for j, x in zip(plan.joints, b.loads, strict=True)
    ) / max(scale, 1.0)
    out.append(
        criterion(
            "loads_match_design",
            load_err,
            CONSISTENCY,
            "Drake's constant gravity loads against design.json's",
        )
    )
    if step is not None:
        ratio = step.disturbance["balanced"] / abs(step.step)
        out.append(
            criterion(
                "step_disturbance",
                ratio,
                STEP_DISTURBANCE,
                f"plant.py: step in {step.joint}, other joints' excursion / step (balanced)",
            )
        )
    return out


def verify_arm_directory(
    directory: Path, out_dir: Path, doc: dict[str, Any], *, dynamic: bool = True
) -> ArmVerifyReport:
    from compiler.verify.momentum import import_pydrake

    t0 = time.perf_counter()
    plan = load_arm_plan(directory, doc)
    import_pydrake()
    figs = {}
    for m in MODELS:
        path = directory / plan.models[m]
        try:  # refused (exit 2): a link, a device, <include>; not UTF-8, empty, broken,
            # non-physical (a NaN mass): bad input, as a linkage's
            figs[m] = check_model(model_text(path), m, plan)
        except (OSError, RuntimeError, ValueError, SyntaxError) as e:
            reason = " ".join(str(e).split())[:400]
            raise VerifyInputError(path, "", f"cannot load the model: {reason}") from None
    step = check_step(directory) if dynamic else None
    criteria = arm_criteria(plan, figs, step)
    stem = "".join(ch if ch.isalnum() or ch in "_.-" else "_" for ch in plan.name) or "design"
    files = (f"verify_{stem}.json",)
    report = ArmVerifyReport(
        name=plan.name,
        strategy=plan.strategy,
        claims=plan.claims,
        directory=str(directory),
        samples=plan.samples,
        figures=figs,
        step=step,
        criteria=tuple(criteria),
        files=files,
        seconds=time.perf_counter() - t0,
    )
    write_report_file(Path(out_dir) / files[0], report.to_json())
    return report
