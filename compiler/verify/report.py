"""`verify`: the exact and the dynamic Drake checks of a compile result, judged against
the spec's tolerances, with a before/after table, JSON, a CSV of the exact series and a
figure in the layout of Briot and Arakelian's Fig. 5.

Criteria (all must pass):
- the Drake models reproduce the kinematics engine (momentum, body points, loop closure):
  otherwise the exact check would not be checking the emitted models;
- Drake's inverse dynamics of the tree, projected onto the motion, gives the Lagrangian
  input torque of the kinematics engine (the torque that picks alpha), to 1e-9 of its peak;
- exact peak shaking force, balanced / original < `tolerances.force_ratio`;
- exact peak shaking moment ratio < `tolerances.moment_ratio`, only for strategies that
  balance the moment (assur-*; not "counterweights" or "given");
- dynamic (SAP) peak shaking force ratio at the spec's time step < `dynamic_force_ratio`;
- the same extrapolated to dt -> 0 from the runs at dt and dt/2 (Richardson, sample by
  sample) < `extrapolated_force_ratio`: the SAP residual of a balanced design is first
  order in dt, a design error is not, so this separates the two;
- the simulated peak input torque within 5% of the Lagrangian one (both models).
The dt-convergence quotient of the dynamic residual and the extrapolated moment ratio are
reported as figures, not judged (the moment's extrapolation is less clean: 7e-3 to 1.5e-2
on the shipped Assur specs).
"""

from __future__ import annotations

import json
import math
import re
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from compiler.dynamics.discs import input_torque_with_discs as input_torque
from compiler.emit.plant import CompiledDesign, render_plant
from compiler.emit.sdf import render_sdf
from compiler.ir.claims import SHAKING_MOMENT, Claim
from compiler.kinematics import solve

if TYPE_CHECKING:
    from compiler.verify.dynamic import DynamicCheck
    from compiler.verify.momentum import MomentumCheck

MODELS = ("original", "balanced")
# Self-consistency of the emitted models against the kinematics engine, relative to the
# gross momentum (sum of |m v| over the masses; 12 significant digits in the SDFormat
# numbers leave ~1e-12).
CONSISTENCY = 1e-9
LOOP_GAP = 1e-9  # m, at every sample (q from the kinematics)
# SAP's PD-tracked input and regularised constraints vs the exact Lagrangian torque
TORQUE_AGREEMENT = 0.05
# strategies that balance the shaking force only ("given" designs are checked for force)


@dataclass(frozen=True)
class Criterion:
    name: str
    value: float
    limit: float
    passed: bool
    meaning: str

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "value": _finite(self.value),
            "limit": self.limit,
            "passed": self.passed,
            "meaning": self.meaning,
        }


def _criterion(name: str, value: float, limit: float, meaning: str) -> Criterion:
    return Criterion(name, value, limit, bool(value < limit), meaning)


def _finite(x: float) -> float | str:
    return x if math.isfinite(x) else str(x)


def _ratio(a: float, b: float) -> float:
    if b == 0:
        return 0.0 if a == 0 else math.inf
    return a / b


@dataclass(frozen=True)
class VerifyReport:
    name: str
    strategy: str
    claims: tuple[Claim, ...]
    samples: int
    exact: dict[str, MomentumCheck]  # by model
    kinematic_torque: dict[str, np.ndarray]  # input torque over the exact samples, by model
    dynamic: DynamicCheck | None
    # kinematic input torque peak over the simulated crank angles at dt, by model: what
    # the simulation's actuator effort peak is compared with
    kinematic_torque_simulated: dict[str, float]
    criteria: tuple[Criterion, ...]
    files: tuple[str, ...]  # written into out_dir
    pydrake_import_seconds: float
    seconds: float

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.criteria)

    @property
    def force_ratio(self) -> float:
        return _ratio(self.exact["balanced"].peak_force, self.exact["original"].peak_force)

    @property
    def moment_ratio(self) -> float:
        return _ratio(self.exact["balanced"].peak_moment, self.exact["original"].peak_moment)

    def torque_peak(self, model: str) -> float:
        return float(np.max(np.abs(self.kinematic_torque[model])))

    def simulated_torque_peak(self, model: str) -> float | None:
        return None if self.dynamic is None else self.dynamic.run(model).peak_torque

    def torque_difference(self, model: str) -> float | None:
        """Relative difference of the simulated input torque peak from the kinematic one
        over the same crank angles."""
        sim = self.simulated_torque_peak(model)
        if sim is None:
            return None
        kin = self.kinematic_torque_simulated[model]
        return _ratio(abs(sim - kin), kin)

    # ---- text -----------------------------------------------------------------------
    def table(self) -> str:
        o, b = self.exact["original"], self.exact["balanced"]
        lines = [
            f"{self.name}: Drake verification ({self.strategy})",
            f"exact: d/dt of Drake's momentum along the kinematic motion, {self.samples} "
            "crank positions (autodiff)",
        ]
        if self.dynamic is not None:
            d = self.dynamic
            lines.append(
                f"dynamic: plant.py, SAP, dt = {d.dt:g} s and {d.dt / 2:g} s, {d.cycles} "
                f"turn(s) after a {d.warmup:g}-turn warm-up"
            )
        head = f"{'':34}{'original':>14}{'balanced':>14}{'ratio':>12}"
        rows = [head, "-" * len(head)]

        def row(label: str, a: float, c: float, with_ratio: bool = True) -> None:
            r = f"{_ratio(c, a):12.3e}" if with_ratio else f"{'':12}"
            rows.append(f"{label:34}{a:14.6g}{c:14.6g}{r}")

        row("exact peak |F| (N)", o.peak_force, b.peak_force)
        row("exact RMS |F| (N)", o.rms_force, b.rms_force)
        row("exact peak |M| (N m)", o.peak_moment, b.peak_moment)
        row("exact RMS |M| (N m)", o.rms_moment, b.rms_moment)
        row(
            "input torque peak, kinematic (N m)",
            self.torque_peak("original"),
            self.torque_peak("balanced"),
        )
        row(
            "input torque peak, Drake ID (N m)",
            float(np.max(np.abs(o.input_torque))),
            float(np.max(np.abs(b.input_torque))),
        )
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
        for c in self.criteria:
            mark = "PASS" if c.passed else "FAIL"
            rel = "<" if c.passed else ">="
            lines.append(f"{mark}  {c.name}: {c.value:.3e} {rel} {c.limit:.1e}  ({c.meaning})")
        lines.append("")
        lines.append(
            "Drake vs kinematics: max |L| difference "
            f"{max(self.exact[m].momentum_difference for m in MODELS):.2e} kg m/s, max |H| "
            f"{max(self.exact[m].angular_momentum_difference for m in MODELS):.2e} kg m^2/s, "
            f"body points {max(self.exact[m].pose_difference for m in MODELS):.2e} m, "
            f"loop gap {max(self.exact[m].loop_gap for m in MODELS):.2e} m"
        )
        if self.dynamic is not None:
            d = self.dynamic
            lines.append(
                f"dt-convergence of the dynamic force ratio: {d.force_ratio:.3e} at dt, "
                f"{d.force_ratio_half:.3e} at dt/2, quotient {d.convergence:.2f} "
                "(2 = first order in dt)"
            )
            moment = (
                ""
                if SHAKING_MOMENT not in self.claims
                else f", peak |M| {d.extrapolated_moment_ratio:.3e}"
            )
            lines.append(
                "extrapolated to dt -> 0 (2 W(dt/2) - W(dt)): balanced / original peak |F| "
                f"{d.extrapolated_force_ratio:.3e}{moment}"
            )
            lines.append(
                "simulated vs kinematic input torque peak (same crank angles): "
                + ", ".join(f"{m} {self.torque_difference(m):.2%}" for m in MODELS)
            )
        timing = ", ".join(f"exact {m} {self.exact[m].seconds:.2f} s" for m in MODELS)
        if self.dynamic is not None:
            timing += f", dynamic {self.dynamic.seconds:.2f} s"
        lines.append(
            f"time: {timing}, total {self.seconds:.2f} s "
            f"(pydrake import {self.pydrake_import_seconds:.2f} s)"
        )
        lines.append(f"verdict: {'PASS' if self.passed else 'FAIL'}")
        return "\n".join(lines) + "\n"

    def as_dict(self) -> dict[str, Any]:
        torque: dict[str, Any] = {}
        for m in MODELS:
            torque[m] = {
                "kinematic_peak": self.torque_peak(m),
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
            "exact": {
                "samples": self.samples,
                "force_ratio": _finite(self.force_ratio),
                "moment_ratio": _finite(self.moment_ratio),
                "original": self.exact["original"].as_dict(),
                "balanced": self.exact["balanced"].as_dict(),
            },
            "dynamic": None if self.dynamic is None else _json_safe(self.dynamic.as_dict()),
            "input_torque": torque,
            "files": list(self.files),
            "seconds": {"total": self.seconds, "pydrake_import": self.pydrake_import_seconds},
        }

    def to_json(self) -> str:
        return json.dumps(_json_safe(self.as_dict()), indent=2) + "\n"


def _json_safe(x: Any) -> Any:
    if isinstance(x, float):
        return _finite(x)
    if isinstance(x, dict):
        return {k: _json_safe(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_json_safe(v) for v in x]
    return x


def _stem(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name) or "design"


def ensure_artifacts(result: CompiledDesign, model_dir: Path) -> None:
    """Write original.sdf, balanced.sdf and plant.py into `model_dir` where missing
    (`balance verify` writes them first; existing files are what gets verified)."""
    model_dir.mkdir(parents=True, exist_ok=True)
    wanted = {
        "original.sdf": lambda: render_sdf(result.original, "original"),
        "balanced.sdf": lambda: render_sdf(result.balanced, "balanced"),
        "plant.py": lambda: render_plant(result),
    }
    for name, text in wanted.items():
        path = model_dir / name
        if not path.is_file():
            path.write_text(text(), encoding="utf-8")


def verify(
    result: CompiledDesign,
    out_dir: Path,
    *,
    dynamic: bool = True,
    model_dir: Path | None = None,
) -> VerifyReport:
    """Check `result` in Drake; write verify_<name>.{png,csv,json} into `out_dir`.

    The checked models are the files in `model_dir` (default `out_dir/model`, written
    there if missing): original.sdf, balanced.sdf and plant.py."""
    from compiler.verify.momentum import check_momentum, import_pydrake

    t0 = time.perf_counter()
    out_dir = Path(out_dir)
    models_at = Path(model_dir) if model_dir is not None else out_dir / "model"
    ensure_artifacts(result, models_at)
    import_seconds = import_pydrake()
    spec = result.spec
    tol = spec.verify.tolerances
    samples = int(spec.verify.samples)
    mechs = {"original": result.original, "balanced": result.balanced}
    exact = {
        m: check_momentum(
            mechs[m], (models_at / f"{m}.sdf").read_text(encoding="utf-8"), samples, model=m
        )
        for m in MODELS
    }
    torque = {m: input_torque(mechs[m], solve(mechs[m], exact[m].theta)) for m in MODELS}
    dyn = None
    torque_sim: dict[str, float] = {}
    if dynamic:
        from compiler.verify.dynamic import check_dynamic

        dyn = check_dynamic(models_at, tol.dynamic_time_step, spec.verify.cycles)
        for m in MODELS:
            angles = dyn.series[m]["crank_angle"]
            tau = input_torque(mechs[m], solve(mechs[m], angles))
            torque_sim[m] = float(np.max(np.abs(tau)))

    strategy = result.derivation.strategy
    claims = result.derivation.claims
    if not claims:
        raise ValueError(f"{spec.name}: the design claims nothing to verify")
    o, b = exact["original"], exact["balanced"]
    criteria = [
        _criterion(
            "drake_matches_kinematics",
            max(
                max(
                    _ratio(exact[m].momentum_difference, exact[m].momentum_scale),
                    _ratio(exact[m].angular_momentum_difference, exact[m].angular_momentum_scale),
                )
                for m in MODELS
            ),
            CONSISTENCY,
            "max momentum difference Drake - kinematics engine, relative to the gross momentum",
        ),
        _criterion(
            "input_torque_matches_drake",
            max(
                _ratio(
                    float(np.max(np.abs(exact[m].input_torque - torque[m]))),
                    float(np.max(np.abs(torque[m]))),
                )
                for m in MODELS
            ),
            CONSISTENCY,
            "max |Drake inverse dynamics - Lagrangian| input torque, relative to its peak",
        ),
        _criterion(
            "loop_closure",
            max(exact[m].loop_gap for m in MODELS),
            LOOP_GAP,
            "max gap (m) of the ball constraints at the kinematic joint positions",
        ),
        _criterion(
            "exact_force_ratio",
            _ratio(b.peak_force, o.peak_force),
            tol.force_ratio,
            "peak shaking force, balanced / original, exact",
        ),
    ]
    if SHAKING_MOMENT in claims:
        criteria.append(
            _criterion(
                "exact_moment_ratio",
                _ratio(b.peak_moment, o.peak_moment),
                tol.moment_ratio,
                "peak shaking moment, balanced / original, exact",
            )
        )
    if dyn is not None:
        criteria.append(
            _criterion(
                "dynamic_force_ratio",
                dyn.force_ratio,
                tol.dynamic_force_ratio,
                f"peak shaking force, balanced / original, SAP at dt = {dyn.dt:g} s",
            )
        )
        criteria.append(
            _criterion(
                "extrapolated_force_ratio",
                dyn.extrapolated_force_ratio,
                tol.extrapolated_force_ratio,
                "peak shaking force, balanced / original, SAP extrapolated to dt -> 0 "
                "(2 F(dt/2) - F(dt))",
            )
        )
        # The input torque (the criterion that picks alpha) from the Lagrangian along the
        # kinematic motion, against the simulated actuator effort at the same crank angles.
        diffs = []
        for m in MODELS:
            sim = dyn.run(m).peak_torque
            kin = torque_sim[m]
            diffs.append(_ratio(abs(sim - kin), kin))
        criteria.append(
            _criterion(
                "input_torque_matches_simulation",
                max(diffs),
                TORQUE_AGREEMENT,
                "peak input torque, |simulated - Lagrangian| / Lagrangian, worse model",
            )
        )

    stem = _stem(spec.name)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = [f"verify_{stem}.csv", f"verify_{stem}.png", f"verify_{stem}.json"]
    _write_csv(out_dir / files[0], exact, torque)
    _plot(out_dir / files[1], spec.name, exact, torque, dyn, SHAKING_MOMENT in claims)
    report = VerifyReport(
        name=spec.name,
        strategy=strategy,
        claims=claims,
        samples=samples,
        exact=exact,
        kinematic_torque=torque,
        dynamic=dyn,
        kinematic_torque_simulated=torque_sim,
        criteria=tuple(criteria),
        files=tuple(files),
        pydrake_import_seconds=import_seconds,
        seconds=time.perf_counter() - t0,
    )
    (out_dir / files[2]).write_text(report.to_json(), encoding="utf-8")
    return report


def _write_csv(path: Path, exact: dict[str, MomentumCheck], torque: dict[str, np.ndarray]) -> None:
    o, b = exact["original"], exact["balanced"]
    cols = {
        "theta": o.theta,
        "fx_original": o.force[:, 0],
        "fy_original": o.force[:, 1],
        "m_original": o.moment,
        "torque_original": torque["original"],
        "torque_drake_original": o.input_torque,
        "fx_balanced": b.force[:, 0],
        "fy_balanced": b.force[:, 1],
        "m_balanced": b.moment,
        "torque_balanced": torque["balanced"],
        "torque_drake_balanced": b.input_torque,
    }
    table = np.column_stack(list(cols.values()))
    np.savetxt(path, table, fmt="%.12g", delimiter=",", header=",".join(cols), comments="")


def _plot(
    path: Path,
    name: str,
    exact: dict[str, MomentumCheck],
    torque: dict[str, np.ndarray],
    dyn: DynamicCheck | None,
    moment_balanced: bool,
) -> None:
    """Shaking force, shaking moment and input torque over one crank turn, original
    against balanced (Fig. 5 layout), and the balanced residuals on a log scale (the
    moment too where the strategy balances it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    o, b = exact["original"], exact["balanced"]
    deg = np.degrees(o.theta - o.theta[0])
    fig, axes = plt.subplots(2, 2, figsize=(11.0, 7.5), sharex=True)
    (ax_f, ax_m), (ax_t, ax_r) = axes
    style = {"original": dict(color="tab:red", ls="--"), "balanced": dict(color="tab:blue")}
    for m, chk in exact.items():
        ax_f.plot(deg, np.hypot(chk.force[:, 0], chk.force[:, 1]), label=m, **style[m])
        ax_m.plot(deg, chk.moment, label=m, **style[m])
        ax_t.plot(deg, torque[m], label=m, **style[m])
    ax_f.set_ylabel("shaking force |F| (N)")
    ax_m.set_ylabel("shaking moment M (N m)")
    ax_t.set_ylabel("input torque (N m)")
    floor = 1e-300
    residuals = [("|F| (N)", "tab:blue", lambda fx, fy, mz: np.hypot(fx, fy))]
    if moment_balanced:
        residuals.append(("|M| (N m)", "tab:purple", lambda fx, fy, mz: np.abs(mz)))
    for label, colour, size in residuals:
        ax_r.semilogy(
            deg,
            np.maximum(size(b.force[:, 0], b.force[:, 1], b.moment), floor),
            color=colour,
            label=f"{label}, exact",
        )
        if dyn is None:
            continue
        for series, h, ls in ((dyn.series, dyn.dt, "-"), (dyn.series_half, dyn.dt / 2, ":")):
            run = series["balanced"]
            ang = np.degrees(run["crank_angle"] - o.theta[0]) % 360.0
            order = np.argsort(ang, kind="stable")
            values = size(run["fx"], run["fy"], run["mz"])
            ax_r.semilogy(
                ang[order],
                np.maximum(values[order], floor),
                color=colour,
                alpha=0.6,
                ls=ls,
                lw=0.8,
                label=f"{label}, SAP dt = {h:g} s",
            )
    ax_r.set_ylabel("balanced residual")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("crank angle from start (deg)")
    fig.suptitle(f"{name}: shaking force, moment and input torque, original vs balanced")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
