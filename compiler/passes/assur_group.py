"""Synthesis pass: add a class-two Assur group to the rocker of an in-line four-bar
(Briot & Arakelian 2016, section 2), for complete shaking force and moment balancing
without counter-rotations.

The strategy `assur-rrr` / `assur-rrp` runs three passes (passes/registry.py):
`AssurGroupInsertion` (here) adds the group at the free angle alpha, given (and checked
admissible) or chosen by the alpha study (compiler/studies/alpha.py): an RRR group forming
with the rocker the anti-parallelogram C-P2-P2'-P3 (l3' = l5, e = l4, eqs. 12-13, crossed
assembly), or an RRP group forming the Scott-Russell mechanism C-D-E (l3' = l4, eq. 38);
the generic counterweight pass then cancels the shaking force (eqs. 21-26, 45-50); and
`MomentBalancing` (passes/moment_balancing.py) solves the radii of gyration of the added
links so that the angular momentum is constant (eqs. 29-37, 52-57)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from compiler.errors import DesignError
from compiler.ir.config import AssurGroupConfig, CounterweightRequest
from compiler.passes.assembly import check_motion
from compiler.passes.assur_geometry import insert_group, prepare_four_bar
from compiler.passes.base import PassOrderError, State
from compiler.studies.alpha import alpha_study, build_study
from compiler.studies.alpha_report import check_alpha


@dataclass(frozen=True)
class AssurGroupInsertion:
    """Adds the group at the spec's alpha (checked admissible) or at the alpha the study
    picks; `samples` crank positions per alpha in the study."""

    group: AssurGroupConfig
    counterweights: tuple[CounterweightRequest, ...]
    samples: int = 360
    name: str = "assur-group"

    def apply(self, state: State) -> State:
        if not state.assembled or state.original is not None:
            raise PassOrderError("the Assur group is added to the assembled original four-bar")
        cfg = self.group
        mech = prepare_four_bar(state.mechanism, cfg)
        study_obj = build_study(mech, cfg, self.counterweights)
        # a fixed alpha needs no torque sweep: only its admissible ranges are reported
        st = alpha_study(study_obj, self.samples, sweep=cfg.alpha is None)
        if cfg.alpha is None and st.optimum is None:
            raise DesignError(
                [
                    mech.diagnostic(
                        "balance.group.alpha",
                        "no admissible alpha: every alpha brings the group's transmission "
                        f"angle below {math.degrees(cfg.singularity_margin):g} deg "
                        "(singularity_margin), or needs a radius of gyration below that of "
                        "a uniform bar of the link's length (k^2 < l^2/12) or a counterweight "
                        "of mass <= 0; change the group's masses or lengths",
                    )
                ]
            )
        check_alpha(mech, study_obj, st.ranges, st.chosen)
        # The six-bar with the added group, inertias of the added links still unknown.
        six, _ = insert_group(mech, study_obj.fb, cfg, st.chosen)
        check_motion(six)
        return replace(state, mechanism=six, original=state.mechanism, study=st)
