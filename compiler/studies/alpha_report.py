"""The admissible alpha in words: ranges printed inside the admissible set (rounded
inwards), the design error naming the condition an alpha violates, and the summary of a
sweep of alpha (`balance sweep`, its CSV and figures)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from compiler.errors import DesignError
from compiler.ir.mechanism import Mechanism
from compiler.studies.alpha import Study, admissible_ranges


@dataclass(frozen=True)
class SweepSummary:
    kind: str
    optimum_deg: float
    optimum_torque: float
    worst_deg: float
    worst_torque: float
    ranges: str
    intervals: tuple[tuple[float, float], ...] = ()  # admissible (rad); through 0: hi > 2 pi

    @property
    def ratio(self) -> float:
        return self.worst_torque / self.optimum_torque


def inward(lo: float, hi: float, digits: int) -> tuple[float, float]:
    """An interval's ends rounded to `digits` decimals towards its inside, so that the
    printed interval lies within the true one."""
    f = 10.0**digits
    return math.ceil(lo * f) / f, math.floor(hi * f) / f


def fmt_ranges(ranges: tuple[tuple[float, float], ...]) -> str:
    if not ranges:
        return "none"

    def one(a: float, b: float) -> str:
        lo, hi = inward(math.degrees(a), math.degrees(b), 1)
        if hi > 360.0:
            return f"{lo:.1f} deg to {hi - 360.0:.1f} deg (through 0 deg)"
        return f"{lo:.1f} deg to {hi:.1f} deg"

    return " or ".join(one(a, b) for a, b in ranges)


def check_alpha(
    mech: Mechanism,
    study: Study,
    ranges: tuple[tuple[float, float], ...] | None,
    alpha: float,
) -> None:
    """DesignError naming the violated condition and the admissible range (computed here
    when `ranges` is None and alpha is not admissible)."""
    a = np.array([alpha])
    deg = math.degrees(alpha)
    where = "balance.group.alpha"
    conds = study.conditions(a)
    if all(bool(v[0]) for v in conds.values()):
        return
    admissible = (
        f"admissible alpha: {fmt_ranges(admissible_ranges(study) if ranges is None else ranges)}"
    )
    if not conds["band"][0]:
        margin = math.degrees(study.cfg.singularity_margin)
        what = (
            f"C, P2 and P3 come within {margin:g} deg of collinear (the change point of the "
            f"anti-parallelogram: the group's transmission angle at {study.names.middle} "
            f"falls below {margin:g} deg)"
            if study.cfg.kind == "RRR"
            else f"C-D comes within {margin:g} deg of perpendicular to the slider guide (the "
            "singular configuration of the Scott-Russell mechanism: the transmission angle "
            f"at {study.names.middle} falls below {margin:g} deg)"
        )
        raise DesignError(
            [
                mech.diagnostic(
                    where,
                    f"alpha = {deg:.2f} deg: during the motion {what}; {admissible}, or lower "
                    "balance.group.singularity_margin",
                )
            ]
        )
    eqn = {
        study.cfg.link.name: "eq. (33)" if study.cfg.kind == "RRR" else "eq. (57)",
        study.cfg.other.name: "eq. (34)",
    }
    least = study.least_k_squared()
    for body, v in study.k_squared(a).items():
        if not conds[f"k2:{body}"][0]:
            why = (
                "no radius of gyration balances the moment"
                if v[0] <= 0
                else f"below the {least[body]:.6g} m^2 (l^2/12) of a uniform slender bar of "
                "its length, the least a real link has"
            )
            raise DesignError(
                [
                    mech.diagnostic(
                        where,
                        f"alpha = {deg:.2f} deg gives k^2 = {v[0]:.6g} m^2 for {body} "
                        f"({eqn.get(body, '')}): {why}; {admissible}, or change the mass or "
                        f"length of {body}",
                    )
                ]
            )
    for body in study.masses(a):
        if not conds[f"mass:{body}"][0]:
            raise DesignError(
                [
                    mech.diagnostic(
                        where,
                        (f"alpha = {deg:.2f} deg needs no counterweight on {body}; {admissible}"),
                    )
                ]
            )
