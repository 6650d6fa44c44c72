"""One batch of study points: each point's values written into the spec, the spec compiled
(the whole pipeline: schema, references, topology, assembly, synthesis), and the design
checked exactly and its figures recorded.

The exact check of a point is the kinematics engine's (compiler/kinematics), vectorised
over the spec's `verify.samples` input positions: the peak shaking force and moment of the
balanced design over one period, relative to the original's (the same quantities Drake's
momentum gives in `balance verify`; tests/test_studies.py compares a subset of study points
with Drake's check from the emitted files). A point that does not compile is recorded as
infeasible with the compiler's own diagnostic (the violated condition and the parameter to
change), not dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from compiler.errors import CompilerError

# column -> (unit, description); figure columns follow the parameters' in the table
FIGURE_COLUMNS: dict[str, tuple[str, str]] = {
    "added_mass": ("kg", "counterweights, added links and discs"),
    "added_inertia": ("kg m^2", "own inertias of the added parts about their centres"),
    "peak_input_torque": ("N m", "balanced design, max |input torque| over one period"),
    "peak_input_torque_original": ("N m", "the original mechanism, the same"),
    "force_ratio": ("1", "peak |shaking force|, balanced / original (kinematics engine)"),
    "moment_ratio": ("1", "peak |shaking moment|, balanced / original (kinematics engine)"),
    "peak_joint_reaction": ("N", "largest joint force of the balanced design"),
}


@dataclass(frozen=True)
class PointResult:
    index: int
    values: tuple[float, ...]
    figures: dict[str, float]
    feasible: bool
    balanced: bool  # the exact check passed (the strategy's claims within tolerance)
    reason: str  # why infeasible or unbalanced; "" otherwise


def _peaks(mech: Any, per_turn: int) -> tuple[float, float, float]:
    from compiler.kinematics import solve
    from compiler.kinematics.drive import samples
    from compiler.model.dynamics import inertial, input_torques

    _, q = samples(mech, per_turn)
    motion = solve(mech, q[:, 0] if q.shape[1] == 1 else q)
    ine = inertial(mech, motion)
    torque = float(np.max(np.abs(input_torques(mech, motion))))
    return float(np.max(np.abs(ine.force))), float(np.max(np.abs(ine.moment))), torque


def _ratio(a: float, b: float) -> float:
    return a / b if b > 0 else (0.0 if a == 0 else math.inf)


def evaluate_point(spec_data: Any, spec_path: str, smap: dict[str, Any], values: dict[str, float]):  # type: ignore[no-untyped-def]
    """(figures, feasible, balanced, reason) of one point."""
    from compiler.design_space.overrides import apply
    from compiler.ir.claims import SHAKING_FORCE, SHAKING_MOMENT
    from compiler.passes.comparison import figures
    from compiler.pipeline import compile_spec
    from compiler.spec.loader import load_data
    from compiler.spec.units import si_record

    try:
        # the point's values are SI numbers (overrides.apply): read as SI, without the
        # bare-number warning a spec author gets (the spec's own were warned at its load)
        with si_record():
            spec = load_data(apply(spec_data, values), spec_path, smap)
        result = compile_spec(spec)
    except CompilerError as e:
        reason = "; ".join(
            f"{d.field}: {d.message}" if d.field else d.message for d in e.diagnostics
        )
        return {}, False, False, reason
    orig, bal = result.original, result.balanced
    per_turn = spec.verify.samples
    f0, m0, t0 = _peaks(orig, per_turn)
    f1, m1, t1 = _peaks(bal, per_turn)
    out = {
        "peak_input_torque": t1,
        "peak_input_torque_original": t0,
        "force_ratio": _ratio(f1, f0),
        "moment_ratio": _ratio(m1, m0),
    }
    if len(bal.inputs) == 1:
        fig = figures("", spec.balance.strategy, orig, bal)
        out.update(
            added_mass=fig.added_mass,
            added_inertia=fig.added_inertia,
            peak_joint_reaction=fig.peak_joint_reaction,
        )
    else:
        before = {b.name for b in orig.bodies}
        out["added_mass"] = math.fsum(
            [c.mass for c in bal.counterweights]
            + [b.mass for b in bal.moving_bodies if b.name not in before]
            + [d.mass for d in bal.counter_rotations]
        )
        out["added_inertia"] = math.nan
        out["peak_joint_reaction"] = math.nan
    tol = spec.verify.tolerances
    failed = []
    claims = result.derivation.claims
    if SHAKING_FORCE in claims and not out["force_ratio"] <= tol.force_ratio:
        failed.append(f"force ratio {out['force_ratio']:.3g} > {tol.force_ratio:g}")
    if SHAKING_MOMENT in claims and not out["moment_ratio"] <= tol.moment_ratio:
        failed.append(f"moment ratio {out['moment_ratio']:.3g} > {tol.moment_ratio:g}")
    return out, True, not failed, "; ".join(failed)


def evaluate_batch(
    spec_text: str,
    spec_path: str,
    names: tuple[str, ...],
    paths: tuple[str, ...],
    indices: list[int],
    values: list[tuple[float, ...]],
) -> list[PointResult]:
    """The points `indices` (their values, one tuple per point, in `paths` order). Runs on a
    Dask worker: everything it needs is in its arguments (the spec's text, not a path)."""
    from compiler.spec.loader import parse_document

    data, smap = parse_document(spec_text, spec_path)
    out = []
    for i, vals in zip(indices, values, strict=True):
        figs, feasible, balanced, reason = evaluate_point(
            data, spec_path, smap, dict(zip(paths, vals, strict=True))
        )
        out.append(PointResult(i, tuple(vals), figs, feasible, balanced, reason))
    del names
    return out
