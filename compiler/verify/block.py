"""`balance verify DIR` of a compiled Scott-Russell block: checked in Drake from its files alone.

design.json's verification block names the models (one per design stage, original first,
balanced last), the crank and its tabulated drive (positions, rates and
accelerations as exact doubles). Every state is closed from each SDFormat's own numbers
(compiler.verify.closure); the shaking force and moment are the time derivatives of
Drake's momentum (autodiff) along the drive, and the linear and angular momentum are
checked at random configurations near the drive and random crank velocities (a
reactionless design is reactionless for every motion). Criteria: balanced / original below
the design's tolerance (1e-9 by default). The dynamic check (compiler.verify.block_dynamic)
simulates the emitted plant.py, as the linkages' does; `--no-dynamic` skips it.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from compiler.verify.files import model_text
from compiler.verify.plan import RandomStates, VerifyInputError, read_record

R = np.ndarray


@dataclass(frozen=True)
class _Input:
    joint: str
    rate: float  # the scale of random velocities: the largest |rate| along the drive


@dataclass(frozen=True)
class TabulatedDrive:
    """The `Drive` interface (compiler.verify.plan) for tabulated input states."""

    inputs: tuple[_Input, ...]
    t: R
    q: R
    v: R
    a: R

    @property
    def joints(self) -> tuple[str, ...]:
        return tuple(i.joint for i in self.inputs)

    @property
    def samples(self) -> int:
        return int(self.t.size)

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def times(self) -> R:
        return self.t

    def states(self) -> tuple[R, R, R]:
        return self.q, self.v, self.a

    def input_angles(self) -> R:
        return self.t  # the report's x axis: time


@dataclass(frozen=True)
class BlockReport:
    name: str
    stages: tuple[str, ...]
    peaks: dict[str, dict[str, float]]  # stage -> force, moment, momentum, angular
    criteria: tuple[tuple[str, float, float, bool], ...]  # name, value, limit, passed
    accepted: int
    draws: int
    seconds: dict[str, float]
    files: tuple[str, ...] = ()
    strategy: str = ""
    dynamic: dict[str, Any] | None = None  # BlockDynamic.as_dict()
    claims: tuple[str, ...] = ()

    @property
    def passed(self) -> bool:
        return all(c[3] for c in self.criteria)

    def ratio(self, key: str) -> float:
        return self.peaks["balanced"][key] / self.peaks["original"][key]

    @property
    def failed(self) -> list[str]:
        return [c[0] for c in self.criteria if not c[3]]

    def figures_line(self) -> str:
        """The figures of `balance verify`'s one line: exact ratios along the trajectory and
        at random states, and the dynamic check's at dt and extrapolated to dt -> 0."""
        line = (
            f"force ratio {self.ratio('force'):.2e}, moment ratio {self.ratio('moment'):.2e}, "
            f"random states L {self.ratio('momentum'):.2e}, H {self.ratio('angular'):.2e}"
        )
        if self.dynamic is not None:
            line += (
                f", SAP force {self.dynamic['force_ratio']:.2e} "
                f"(dt->0 {self.dynamic['extrapolated_force_ratio']:.2e})"
            )
        return line

    def summary_row(self) -> str:
        """One row of `balance verify`'s summary of several designs."""
        if self.dynamic is not None:
            dyn = (
                f"{self.dynamic['force_ratio']:11.2e} "
                f"{self.dynamic['extrapolated_force_ratio']:9.2e}"
            )
        else:
            dyn = f"{'-':>11s} {'-':>9s}"
        return (
            f"{self.name:22s} {self.strategy:15s} {self.ratio('force'):12.2e} "
            f"{self.ratio('moment'):13.2e} {dyn} {'-':>12s} {'-':>11s}  "
            f"{'PASS' if self.passed else 'FAIL'}"
        )

    def to_json(self) -> str:
        doc = {
            "name": self.name,
            "kind": "block",
            "strategy": self.strategy,
            "claims": list(self.claims),
            "stages": list(self.stages),
            "peaks": self.peaks,
            "criteria": [
                {"name": n, "value": v, "limit": lim, "passed": ok}
                for n, v, lim, ok in self.criteria
            ],
            "random_states": {"accepted": self.accepted, "draws": self.draws},
            "dynamic": self.dynamic,
            "seconds": self.seconds,
            "files": list(self.files),
            "passed": self.passed,
        }
        return json.dumps(doc, indent=2, sort_keys=True) + "\n"

    def table(self) -> str:
        w = max(14, *(len(s) + 2 for s in self.stages))
        head = f"{'':36}" + "".join(f"{s:>{w}}" for s in self.stages) + f"{'ratio':>12}"
        lines = [f"{self.name}: Drake verification from the files (block)", head]
        lines.append("-" * len(head))
        labels = {
            "force": "trajectory peak |F| (N)",
            "moment": "trajectory peak |M| (N m)",
            "momentum": "random states peak |L| (kg m/s)",
            "angular": "random states peak |H| (kg m^2/s)",
        }
        for key, label in labels.items():
            cells = "".join(f"{self.peaks[s][key]:{w}.6g}" for s in self.stages)
            ratio = self.peaks["balanced"][key] / self.peaks["original"][key]
            lines.append(f"{label:36}{cells}{ratio:12.3e}")
        lines.append("")
        for name, value, limit, ok in self.criteria:
            lines.append(f"{'PASS' if ok else 'FAIL'}  {name}: {value:.3e} (limit {limit:.1e})")
        lines.append(f"random states: {self.accepted} of {self.draws} assembled in every model")
        lines.append(", ".join(f"{k} {v:.2f} s" for k, v in self.seconds.items()))
        if self.files:
            lines.append(f"report: {', '.join(self.files)}")
        lines.append(f"verdict: {'PASS' if self.passed else 'FAIL'}")
        return "\n".join(lines) + "\n"


def robot_record(directory: Path) -> dict[str, Any]:
    path = directory / "design.json"
    doc = read_record(directory)
    if doc.get("kind") != "scott-russell-block":
        raise VerifyInputError(path, "kind", "not a compiled Scott-Russell block")
    from compiler.verify.record import RobotRecord, validated

    validated(RobotRecord, doc, path)  # bounded as the block spec's fields are
    return doc


def verify_block_directory(
    directory: Path, out_dir: Path | None = None, *, dynamic: bool = True
) -> BlockReport:
    """Check the compiled block in `directory` (read only); the CSV, the figure of every
    stage and the JSON report go to `out_dir` when given."""
    from compiler.verify.closure import ClosureError
    from compiler.verify.file_check import FileModel, check_file
    from compiler.verify.random_states import check_random

    t0 = time.perf_counter()
    directory = Path(directory)
    doc = robot_record(directory)
    try:  # the record's shape: a hand-edited or foreign design.json is bad input, located
        ver = doc["verification"]
        d = ver["drive"]
        q, v, a = (np.array(d[k], dtype=float) for k in ("position", "rate", "acceleration"))
        joints = tuple(str(j) for j in ver["inputs"])
        drive = TabulatedDrive(
            tuple(_Input(j, float(np.max(np.abs(v[:, i]))) or 1.0) for i, j in enumerate(joints)),
            np.array(d["t"], dtype=float),
            q,
            v,
            a,
        )
        rs = ver["random_states"]
        states = (int(rs["seed"]), int(rs["draws"]), float(rs["spread"]))
        tol = float(ver["tolerance"])
        name = str(doc["spec"]["name"])
        stage_files = {str(k): str(f) for k, f in ver["models"].items()}
        if q.ndim != 2 or q.shape != v.shape or q.shape != a.shape or q.shape[1] != len(joints):
            raise ValueError("drive arrays of different shapes")
        if list(stage_files)[:1] != ["original"] or list(stage_files)[-1:] != ["balanced"]:
            raise ValueError("the models must run from original to balanced")
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as e:
        raise VerifyInputError(
            directory / "design.json", "verification", f"not a block's record: {e!r}"
        ) from None
    models, exact = {}, {}
    t_load = time.perf_counter()
    for stage, file in stage_files.items():
        path = directory / file
        try:
            models[stage] = FileModel(model_text(path), joints)
        except (OSError, RuntimeError, ValueError) as e:
            raise VerifyInputError(path, "", f"cannot load the model: {e}") from None
    load = time.perf_counter() - t_load
    t_exact = time.perf_counter()
    for stage, fm in models.items():
        try:
            exact[stage] = check_file(fm, stage, drive)  # type: ignore[arg-type]
        except ClosureError as e:
            raise VerifyInputError(directory / stage_files[stage], "", str(e)) from None
    exact_s = time.perf_counter() - t_exact
    span = float(np.max(np.ptp(q, axis=0))) or 1.0
    t_rand = time.perf_counter()
    rnd = check_random(
        models,
        exact,
        drive,  # type: ignore[arg-type]
        RandomStates(states[0], states[1], states[1] // 2, states[2] / span),
    )
    rand_s = time.perf_counter() - t_rand
    peaks = {
        s: {
            "force": float(exact[s].peak_force),
            "moment": float(exact[s].peak_moment),
            "momentum": rnd.peaks[s]["momentum"],
            "angular": rnd.peaks[s]["angular"],
        }
        for s in models
    }
    o, b = peaks["original"], peaks["balanced"]
    crit = [
        (f"{k}_ratio", b[k] / o[k], tol, bool(b[k] / o[k] < tol))
        for k in ("force", "moment", "momentum", "angular")
    ]
    crit.append(("random_states_accepted", float(rnd.accepted), rnd.min_accepted, True))
    crit[-1] = (crit[-1][0], crit[-1][1], crit[-1][2], rnd.accepted >= rnd.min_accepted)
    seconds = {"load": load, "exact along the trajectory": exact_s, "random states": rand_s}
    seconds["exact total"] = time.perf_counter() - t0
    dyn = None
    if dynamic:
        from compiler.verify.block_dynamic import check_block_dynamic

        try:
            dyn = check_block_dynamic(directory)
        except (OSError, RuntimeError, ValueError, KeyError) as e:
            raise VerifyInputError(directory / "plant.py", "", f"cannot simulate: {e}") from None
        crit += dyn.criteria()
        seconds["dynamic (SAP)"] = dyn.seconds
    files: tuple[str, ...] = ()
    if out_dir is not None:
        from compiler.output import write_report_file
        from compiler.verify.block_figures import write_block_report

        files = (*write_block_report(Path(out_dir), name, exact), f"verify_{name}.json")
    seconds["total"] = time.perf_counter() - t0
    report = BlockReport(
        name,
        tuple(models),
        peaks,
        tuple(crit),
        rnd.accepted,
        rnd.draws,
        seconds,
        files,
        str(doc.get("design", {}).get("strategy", doc.get("kind", ""))),
        None if dyn is None else dyn.as_dict(),
        tuple(str(c) for c in doc.get("design", {}).get("claims", ())),
    )
    if out_dir is not None:
        write_report_file(Path(out_dir) / files[-1], report.to_json())
    return report
