"""`verify`: the Drake checks of a compiled directory as it is on disk, judged against the
tolerances and claims its design.json records (criteria: compiler.verify.criteria).

There is one verification path, `verify_directory`: it reads original.sdf, balanced.sdf,
plant.py and design.json from the directory and writes nothing there (a hand-edited
artifact is judged as it is). Every joint state is closed from each file's own numbers
(compiler.verify.closure); the compiler's kinematics engine is consulted only for the
separate file-vs-compiler criteria, with the compiled design given (`balance verify
SPEC`) or recompiled in memory from the spec that design.json records (`balance verify
DIR`). `verify` (a compile result) writes the artifacts into a directory of its own first
and then takes the same path.

The report (verify_<name>.{csv,png,json}) goes into the report directory, through
compiler.output.
"""

from __future__ import annotations

import re
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from compiler.emit.plant import CompiledDesign
from compiler.errors import CompilerError
from compiler.ir.claims import DECOUPLED_DYNAMICS, SHAKING_FORCE, SHAKING_MOMENT_ANY_MOTION
from compiler.output import write_report_file
from compiler.verify.criteria import compiler_criteria, dynamic_criteria, file_criteria
from compiler.verify.plan import VerificationError, VerifyInputError, VerifyPlan, load_plan
from compiler.verify.summary import VerifyReport

if TYPE_CHECKING:
    from compiler.verify.arm_report import ArmVerifyReport
    from compiler.verify.compare import CompilerComparison

# what `verify` writes for a compile result besides one SDFormat model per design stage;
# derivation.tex is not needed to verify
VERIFY_ARTIFACTS = ("plant.py", "design.json")


def _stem(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name) or "design"


def render_artifacts(result: CompiledDesign) -> dict[str, str]:
    """The artifacts verify reads, rendered by the emitters of the result's kind (a
    serial arm's result has its own)."""
    from compiler.emit import arm_artifacts
    from compiler.pipeline import ArmCompileResult

    if isinstance(result, ArmCompileResult):
        texts = arm_artifacts(result)
        # every model file (one per design stage) and what VERIFY_ARTIFACTS names
        return {n: t for n, t in texts.items() if n.endswith(".sdf") or n in VERIFY_ARTIFACTS}
    from compiler.emit.design_json import render_design
    from compiler.emit.plant import render_plant
    from compiler.emit.sdf import render_sdf

    out = {
        s.file: render_sdf(s.mechanism, s.name, result.simulation.model(s.name).efforts())
        for s in result.stages
    }
    return out | {
        "plant.py": render_plant(result),
        "design.json": render_design(result),  # type: ignore[arg-type]
    }


def ensure_artifacts(result: CompiledDesign, model_dir: Path) -> None:
    """Write the artifacts verify reads into `model_dir` where missing (existing files
    are what gets verified)."""
    texts = render_artifacts(result)
    for name in texts:
        path = Path(model_dir) / name
        if not path.is_file():
            write_report_file(path, texts[name])


def verify(
    result: CompiledDesign,
    out_dir: Path,
    *,
    dynamic: bool = True,
    model_dir: Path | None = None,
) -> VerifyReport | ArmVerifyReport:
    """Check a compile result: its artifacts in `model_dir` (default `out_dir/model`,
    written there if missing), then `verify_directory` of that directory."""
    out_dir = Path(out_dir)
    models_at = Path(model_dir) if model_dir is not None else out_dir / "model"
    ensure_artifacts(result, models_at)
    return verify_directory(models_at, out_dir, compiled=result, dynamic=dynamic)


def recompile(plan: VerifyPlan) -> tuple[CompiledDesign | None, str]:
    """The compiler's design of the spec design.json records, in memory; or None and why."""
    import yaml

    from compiler.pipeline import CompileResult, compile_spec
    from compiler.spec.loader import load_text
    from compiler.spec.units import si_record

    where = f"{plan.directory / 'design.json'} (spec.inputs)"
    try:
        text = yaml.safe_dump(plan.spec_inputs, sort_keys=False)
        with si_record():  # design.json records every value in SI, without units
            spec = load_text(text, where)
        design = compile_spec(spec)
        if not isinstance(design, CompileResult):
            return None, "design.json's spec is not a linkage"
        return design, "recompiled from design.json's spec"
    except CompilerError as e:
        return None, f"the spec design.json records does not compile: {e.diagnostics[0]}"


def verify_directory(
    directory: Path,
    out_dir: Path,
    *,
    compiled: CompiledDesign | None = None,
    dynamic: bool = True,
) -> VerifyReport | ArmVerifyReport:
    """Check the compiled directory `directory` as it is; the report goes to `out_dir`.
    The criteria follow the claims: a design claiming decoupled_dynamics (a serial arm)
    is checked by that claim's criterion set (compiler.verify.arm_report)."""
    from compiler.verify.arm_check import read_design
    from compiler.verify.plan import claims_of

    doc = read_design(Path(directory))
    if doc is not None and DECOUPLED_DYNAMICS in claims_of(doc):
        from compiler.verify.arm_report import verify_arm_directory

        assert doc is not None
        return verify_arm_directory(Path(directory), Path(out_dir), doc, dynamic=dynamic)
    from compiler.verify.closure import ClosureError
    from compiler.verify.law_check import check_law, law_criteria
    from compiler.verify.momentum import import_pydrake
    from compiler.verify.random_states import check_random

    t0 = time.perf_counter()
    directory, out_dir = Path(directory), Path(out_dir)
    plan = load_plan(directory)
    import_seconds = import_pydrake()
    models, exact = _exact_checks(directory, plan)
    try:
        law = check_law(models, plan.drive)
    except ClosureError as e:
        raise VerificationError(f"{directory}: under the drive's law: {e}") from None
    note = "the compiled design"
    if compiled is None:
        compiled, note = recompile(plan)
    compared, note = _compared(compiled, plan, models, exact, note)
    random = None
    if SHAKING_FORCE in plan.claims or SHAKING_MOMENT_ANY_MOTION in plan.claims:
        random = check_random(models, exact, plan.drive, plan.random)
    dyn, torque_sim = _dynamic(directory, plan, compiled, exact) if dynamic else (None, {})
    criteria = compiler_criteria(compared, exact, note)
    criteria += file_criteria(plan.claims, exact, random, plan.tolerances)
    criteria += law_criteria(plan.claims, law, plan.tolerances)
    if dyn is not None:
        criteria += dynamic_criteria(dyn, plan.tolerances, torque_sim)
    stem = _stem(plan.name)
    files = (f"verify_{stem}.csv", f"verify_{stem}.png", f"verify_{stem}.json")
    report = VerifyReport(
        name=plan.name,
        strategy=plan.strategy,
        claims=plan.claims,
        samples=plan.drive.samples,
        directory=str(directory),
        exact=exact,
        compared=compared,
        compiler_note=note,
        random=random,
        dynamic=dyn,
        kinematic_torque_simulated=torque_sim,
        criteria=tuple(criteria),
        files=files,
        pydrake_import_seconds=import_seconds,
        seconds=0.0,
        law=law,
        first_input=plan.drive.inputs[0].kind if plan.drive.inputs else "revolute",
    )
    _write_figures(out_dir, plan, report)
    report = _finished(report, time.perf_counter() - t0)
    write_report_file(out_dir / files[2], report.to_json())
    return report


def _exact_checks(directory: Path, plan: VerifyPlan) -> tuple[dict[str, Any], dict[str, Any]]:
    """Every design stage's model loaded from its file and checked exactly along the drive."""
    from compiler.verify.closure import ClosureError
    from compiler.verify.file_check import FileModel, check_file

    models = {}
    exact = {}
    for m in plan.models:  # every design stage, in order
        path = directory / plan.models[m]
        try:
            t_model = time.perf_counter()
            models[m] = FileModel(plan.sdf_text(m), plan.drive.joints)
            load_seconds = time.perf_counter() - t_model
        except (RuntimeError, ValueError) as e:
            raise VerifyInputError(path, "", f"cannot load the model: {_one_line(e)}") from None
        try:
            chk = check_file(models[m], m, plan.drive)
        except ClosureError as e:
            raise VerificationError(f"{path}: along the drive: {e}") from None
        exact[m] = _with_seconds(chk, chk.seconds + load_seconds)
    return models, exact


def _compared(
    compiled: CompiledDesign | None,
    plan: VerifyPlan,
    models: dict[str, Any],
    exact: dict[str, Any],
    note: str,
) -> tuple[dict[str, CompilerComparison] | None, str]:
    """The files against the compiler's own kinematics, stage by stage (None when there is
    no compiled design or its stages are not the files')."""
    if compiled is None:
        return None, note
    from compiler.verify.compare import compare

    mechs = {s.name: s.mechanism for s in compiled.stages}
    compared = {m: compare(models[m], exact[m], mechs[m]) for m in plan.models if m in mechs}
    if set(compared) != set(plan.models):
        return None, "the design stages of the files differ from the compiler's"
    return compared, note


def _dynamic(
    directory: Path, plan: VerifyPlan, compiled: CompiledDesign | None, exact: dict[str, Any]
) -> tuple[Any, dict[str, float]]:
    """The emitted plant.py's SAP runs, and the kinematic input torque at their angles."""
    from compiler.verify.dynamic import check_dynamic

    dyn = check_dynamic(
        directory, plan.tolerances.get("dynamic_time_step"), plan.cycles, tuple(plan.models)
    )
    torque_sim: dict[str, float] = {}
    for m in plan.models:
        run = dyn.series[m]
        torque_sim[m] = _torque_at(compiled, m, run["crank_angle"], exact[m], run)
    return dyn, torque_sim


def _write_figures(out_dir: Path, plan: VerifyPlan, report: VerifyReport) -> None:
    """The report's CSV of the exact series and its figure."""
    from compiler.verify.figures import write_csv, write_plot

    compared, exact = report.compared, report.exact
    torque = None if compared is None else {m: compared[m].kinematic_torque for m in compared}
    kinds = tuple(i.kind for i in plan.drive.inputs)
    write_csv(out_dir / report.files[0], exact, torque, kinds)
    write_plot(
        out_dir / report.files[1],
        plan.name,
        exact,
        report.dynamic,
        report.moment_claimed,
        report.law,
        kinds,
    )


def _torque_at(
    compiled: CompiledDesign | None, model: str, angles: Any, chk: Any, run: Any
) -> float:
    """Peak input torque at the simulated input angles: the engine's Lagrangian there, or
    (no compiled design) the file's own peak along the drive."""
    import numpy as np

    mechs = {} if compiled is None else {s.name: s.mechanism for s in compiled.stages}
    if model not in mechs:
        return float(chk.peak_input_torque)
    from compiler.kinematics import solve
    from compiler.model.dynamics import input_torque, input_torques

    mech = mechs[model]
    if mech.drive is not None:  # along the trajectory at the simulated times
        from compiler.model.dynamics import actuated_dynamics

        t = mech.drive.start + np.clip(np.asarray(run["t"]), 0.0, mech.drive.duration)
        return float(np.max(np.abs(actuated_dynamics(mech, t)[1][:, 0])))
    if len(mech.inputs) > 1 and any(f"angle_{im.joint}" not in run for im in mech.inputs):
        return float(chk.peak_input_torque)  # a plant.py without these series (edited)
    if len(mech.inputs) > 1:  # plant.py's `torque` is the first input's
        q = np.stack([run[f"angle_{im.joint}"] for im in mech.inputs], axis=1)
        return float(np.max(np.abs(input_torques(mech, solve(mech, q))[:, 0])))
    im = mech.input
    if im.law.kind == "servo":  # speed and acceleration are functions of the angle
        _, th, om, al = im.law.at_angles(im.angle0, im.speed, np.asarray(angles))
        return float(np.max(np.abs(input_torque(mech, solve(mech, th, om, al)))))
    if not im.law.constant:  # a ramp: functions of time
        _, om, al = im.law.at_times(im.angle0, im.speed, np.asarray(run["t"]))
        return float(np.max(np.abs(input_torque(mech, solve(mech, angles, om, al)))))
    return float(np.max(np.abs(input_torque(mech, solve(mech, angles)))))


def _with_seconds(chk: Any, seconds: float) -> Any:
    from dataclasses import replace

    return replace(chk, seconds=seconds)


def _finished(report: VerifyReport, seconds: float) -> VerifyReport:
    from dataclasses import replace

    return replace(report, seconds=seconds)


def _one_line(e: Exception) -> str:
    return " ".join(str(e).split())[:400]
