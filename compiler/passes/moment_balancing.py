"""Synthesis pass: the shaking moment of the four-bar with an added Assur group. The
radii of gyration of the added links come from the angular momentum built from the IR
(compiler/symbolic/group_moment.py on compiler/model/planar_symbolic.py); each must be
realisable (k^2 >= l^2/12, the bare link as a uniform slender bar, the rest a disc at its
centre of mass, both reported). The derivation record gains the moment steps, the alpha
study's admissible ranges and the comparison with the paper's printed equations
(compiler/references/)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import sympy as sp

from compiler.errors import DesignError
from compiler.ir.config import AssurGroupConfig
from compiler.ir.derivation import (
    Derivation,
    DesignValue,
    Step,
)
from compiler.ir.mechanism import Mechanism
from compiler.ir.study import AlphaStudy
from compiler.kinematics.four_bar import four_bar
from compiler.passes.base import PassOrderError, State
from compiler.references.briot_arakelian import assur_comparisons
from compiler.studies.alpha import bare_k_squared
from compiler.studies.alpha_report import fmt_ranges, inward
from compiler.symbolic.group_moment import MomentModel, moment_model
from compiler.symbolic.subs import floats as _floats


@dataclass(frozen=True)
class MomentBalancing:
    """Radii of gyration of the added links that make the angular momentum constant
    (the coupler already a physical pendulum), for strategy `strategy`."""

    group: AssurGroupConfig
    strategy: str
    name: str = "moment-balancing"

    def apply(self, state: State) -> State:
        if state.derivation is None or state.study is None or state.original is None:
            raise PassOrderError("moment balancing runs after the group and counterweights")
        cfg = self.group
        six = state.mechanism
        fb = four_bar(state.original, cfg.attach_to)
        mm = moment_model(six, fb, cfg)
        values = {i.symbol: i.value for i in mm.symbols.values() if i.value is not None}
        ksq = _solved_k_squared(six, mm, values, state.study)
        bodies = tuple(
            replace(b, inertia=b.mass * ksq[b.name]) if b.name in ksq else b for b in six.bodies
        )
        # the coupler's inertia as set (eq. 28) is already in the mechanism
        balanced = replace(six, bodies=bodies)
        deriv = state.derivation
        st = state.study
        i3 = float(mm.inertias["I3"].xreplace(_floats(values)))
        results = list(deriv.results) + _gyration_values(cfg, ksq, st.chosen, i3)
        if st.optimum is not None:
            results.append(_optimum_value(cfg, st))
        results.append(_coupler_value(fb.coupler, balanced, state.original))
        results += _admissible_values(st)
        steps = deriv.steps + tuple(mm.steps) + (_realisation_step(cfg, ksq), _band_step(cfg, st))
        symbols = {i.symbol.name: i for i in deriv.symbols}
        for name, info in mm.symbols.items():
            symbols.setdefault(name, info)
        derivation = Derivation(
            strategy=self.strategy,
            summary=(
                "Complete shaking force and shaking moment balancing by an added "
                f"{cfg.kind} Assur group (Briot & Arakelian 2016, section 2)."
            ),
            symbols=tuple(symbols[k] for k in sorted(symbols)),
            steps=steps,
            results=tuple(results),
            comparisons=deriv.comparisons
            + assur_comparisons(balanced, fb, cfg, st.chosen, mm, values),
        )
        return replace(state, mechanism=balanced, derivation=derivation)


def _solved_k_squared(
    six: Mechanism, mm: MomentModel, values: dict[sp.Symbol, float], study: AlphaStudy
) -> dict[str, float]:
    """The added links' k^2 at the design's numbers; a located error where one is not
    positive (no radius of gyration balances the moment at this alpha)."""
    ksq = {b: float(e.xreplace(_floats(values))) for b, e in mm.k_squared.items()}
    for b, v in ksq.items():
        if not (v > 0 and math.isfinite(v)):
            raise DesignError(
                [
                    six.diagnostic(
                        "balance.group.alpha",
                        (
                            f"k^2 = {v:.6g} m^2 <= 0 for {b}: no radius of gyration balances "
                            "the "
                            f"moment; admissible alpha: {fmt_ranges(study.ranges)}"
                        ),
                    )
                ]
            )
    return ksq


def _gyration_values(
    cfg: AssurGroupConfig, ksq: dict[str, float], alpha: float, i3: float
) -> list[DesignValue]:
    """The radii of gyration (and k^2) that balance the moment, how they are built, the
    chosen alpha and the rocker subsystem's inertia."""
    return (
        [
            DesignValue(
                f"radius_of_gyration.{b}",
                math.sqrt(v),
                "m",
                f"radius of gyration of {b} (moment balance)",
            )
            for b, v in ksq.items()
        ]
        + [
            DesignValue(f"radius_of_gyration_squared.{b}", v, "m^2", f"`k^2` of {b}")
            for b, v in ksq.items()
        ]
        + _realisation(cfg, ksq)
        + [
            DesignValue(
                "alpha",
                math.degrees(alpha),
                "deg",
                "free angle of the added group",
                paper=None,
            ),
            DesignValue(
                "inertia.I3",
                i3,
                "kg m^2",
                "equivalent inertia of the rocker subsystem about C",
            ),
        ]
    )


def _optimum_value(cfg: AssurGroupConfig, st: AlphaStudy) -> DesignValue:
    """The alpha of lowest peak input torque, and why it lies at the band's edge if it does."""
    assert st.optimum is not None
    at_edge = any(
        min(abs(st.optimum - e) % (2 * math.pi), -abs(st.optimum - e) % (2 * math.pi))
        < math.radians(0.01)  # the band's ends are printed to 0.001 deg
        for band in st.ranges
        for e in band
    )
    margin = math.degrees(cfg.singularity_margin)
    return DesignValue(
        "alpha.optimum",
        math.degrees(st.optimum),
        "deg",
        "alpha of lowest peak input torque"
        + (
            ": the edge of the admissible band, as the peak torque falls towards "
            "the singular configuration; the band keeps a transmission angle of "
            f"`{margin:g} deg`, so its edge, and the optimum, lie that far from the "
            "singular configuration; the paper's optimum is the edge of its band "
            "without that margin"
            if at_edge
            else ""
        ),
    )


def _coupler_value(name: str, balanced: Mechanism, original: Mechanism) -> DesignValue:
    coupler = balanced.body(name)
    given = original.body(name)
    return DesignValue(
        f"radius_of_gyration.{name}",
        coupler.radius_of_gyration,
        "m",
        f"radius of gyration of the coupler {name}: physical pendulum, eq. (28)"
        + (
            f" (set; the spec gave {given.radius_of_gyration:.6g} m)"
            if not math.isclose(coupler.inertia, given.inertia, rel_tol=1e-12)
            else " (as given)"
        ),
    )


def _admissible_values(st: AlphaStudy) -> list[DesignValue]:
    """The admissible alpha intervals, their ends rounded inwards."""
    out = []
    for n, (lo_rad, hi_rad) in enumerate(st.ranges):
        lo, hi = inward(math.degrees(lo_rad), math.degrees(hi_rad), 3)
        out.append(
            DesignValue(f"alpha.admissible.{n}.from", lo, "deg", "admissible alpha interval: start")
        )
        out.append(
            DesignValue(
                f"alpha.admissible.{n}.to",
                hi,
                "deg",
                "admissible alpha interval: end (> 360: through 0)",
            )
        )
    return out


def _band_step(cfg: AssurGroupConfig, st: AlphaStudy) -> Step:
    return Step(
        "Admissible free angle",
        "The added group keeps a transmission angle (at its middle joint; the "
        "group's Jacobian is singular where it vanishes and its velocity gain is "
        "`1/sin` of it) of at least "
        f"`{math.degrees(cfg.singularity_margin):g} deg` over the motion for "
        f"`alpha` in {fmt_ranges(st.band)}; with every radius of "
        "gyration realisable (`k^2 >= l^2/12`) and every counterweight mass positive "
        f"as well, the admissible `alpha` is {fmt_ranges(st.ranges)}.",
    )


def _realisation(cfg: AssurGroupConfig, ksq: dict[str, float]) -> list[DesignValue]:
    """How each solved inertia is built: the bare link (a uniform slender bar of its mass
    and length) plus an added disc at its centre of mass with the rest."""
    links = {cfg.link.name: cfg.link, cfg.other.name: cfg.other}
    out = []
    for b, k2 in ksq.items():
        link = links[b]
        bare = link.mass * bare_k_squared(link)
        out += [
            DesignValue(
                f"inertia.{b}.bare_link",
                bare,
                "kg m^2",
                f"inertia of {b} as a uniform slender bar (`m l^2/12`) about its centre of mass",
            ),
            DesignValue(
                f"inertia.{b}.added_disc",
                link.mass * k2 - bare,
                "kg m^2",
                f"axial inertia to add to {b} at its centre of mass (a disc, its mass part "
                "of the link's) to reach `m k^2`",
            ),
        ]
    return out


def _realisation_step(cfg: AssurGroupConfig, ksq: dict[str, float]) -> Step:
    links = {cfg.link.name: cfg.link, cfg.other.name: cfg.other}
    parts = []
    for b, k2 in ksq.items():
        link = links[b]
        parts.append(
            f"{b}: `m k^2 = {link.mass * k2:.6g} kg m^2` against `m l^2/12 = "
            f"{link.mass * bare_k_squared(link):.6g} kg m^2`, a disc of "
            f"`{link.mass * (k2 - bare_k_squared(link)):.6g} kg m^2` added"
        )
    return Step(
        "Realisable inertias",
        "A link that spans its two joints is taken to have at least the inertia of a uniform "
        "slender bar of its mass and length about its centre of mass, `m l^2/12` (`k^2 >= "
        "l^2/12`): the inertia the moment balance asks for is that of the bare bar plus a disc "
        "at the centre of mass, which a design can add but not remove. Alpha is admissible only "
        "where every `k^2` meets the bound. Here: " + "; ".join(parts) + ".",
    )
