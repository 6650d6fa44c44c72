"""Synthesis pass: momentum balancing, the one generic synthesis over the momentum model.

The spec's balancing elements (strategy `momentum`: counterweights at given points,
counter-rotating discs geared to joints or to other discs, bodies whose inertia is to be
chosen) give the design unknowns: every value written `solve`. The claims give linear
conditions on the momentum L = L0 + Y_L x, H = H0 + Y_H x (compiler/model/momentum.py) at
sampled states (compiler/passes/momentum_solve.py); the stacked system is solved by least
squares, and then, in this order:
1. the residual: when it does not vanish, no values of these elements meet the claims; the
   error names the momentum component that remains (L_x, L_y, H_z), its size relative to
   the original's, and the elements that would remove it, found by re-solving with each
   candidate element added alone (a counterweight on each moving body, its centre of
   mass moved, its inertia chosen, a disc geared to each joint);
2. the rank: unknowns the conditions leave free are named;
3. feasibility: a negative mass or inertia names its element and what to change.
The solved values are applied unrounded: counterweights (a mass of zero to round-off is
left out and said), disc inertias and masses, body inertias.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from compiler.errors import DesignError, Diagnostic
from compiler.ir import names
from compiler.ir.config import MomentumConfig, MomentumDisc
from compiler.ir.mechanism import CounterRotation, Counterweight, Mechanism
from compiler.model.momentum import (
    BodyInertia,
    CounterweightMass,
    DiscInertia,
    DiscMass,
    FirstMoment,
    Unknown,
)
from compiler.passes.base import PassOrderError, State
from compiler.passes.momentum_record import derivation
from compiler.passes.momentum_solve import (
    FORCE_FIRST,
    Candidate,
    Conditions,
    Element,
    Stacked,
    States,
    StateSource,
    Synthesis,
    feasible,
    removers,
    stack,
    states_of,
)


def placed(mech: Mechanism, cfg: MomentumConfig) -> tuple[Mechanism, tuple[Element, ...]]:
    """The mechanism with the spec's discs placed (values given or 0 until solved) and
    known counterweights added, and the elements whose values are unknown."""
    elements: list[Element] = []
    discs: list[CounterRotation] = []
    for d in cfg.discs:
        at = f"balance.discs.{d.name}"
        _check_disc(mech, d, at)
        discs.append(
            CounterRotation(
                d.name,
                d.carrier,
                mech.body(d.carrier).point(d.at),
                d.ratio,
                d.inertia or 0.0,
                d.mass or 0.0,
                d.drive_joint,
                d.drive_disc,
            )
        )
        if d.inertia is None:
            elements.append(
                Element(
                    Unknown(f"I_{d.name}", (DiscInertia(d.name),)),
                    f"{at}.inertia",
                    f"the axial inertia of disc {d.name}",
                )
            )
        if d.mass is None:
            elements.append(
                Element(
                    Unknown(f"m_{d.name}", (DiscMass(d.name),)),
                    f"{at}.mass",
                    f"the mass of disc {d.name}",
                )
            )
    known: list[Counterweight] = []
    for c in cfg.counterweights:
        at = f"balance.counterweights.{c.body}"
        if c.mass is None:
            elements.append(
                Element(
                    Unknown(f"m_cw_{c.body}", (CounterweightMass(c.body, c.position),)),
                    f"{at}.mass",
                    f"the mass of the counterweight on {c.body} at {_mm(c.position)}",
                )
            )
        else:
            known.append(_counterweight(mech, c.body, c.position, c.mass, len(known)))
    for b in cfg.inertias:
        elements.append(
            Element(
                Unknown(f"I_{b}", (BodyInertia(b),)),
                f"balance.inertias.{b}",
                f"the inertia of {b} about its centre of mass",
            )
        )
    out = replace(mech, counter_rotations=mech.counter_rotations + tuple(discs))
    out = out.with_counterweights(tuple(known), mech.name)
    return out, tuple(elements)


def _check_disc(mech: Mechanism, d: MomentumDisc, at: str) -> None:
    """A disc's references to what the structural rules added (the loader checked the
    others): a located DesignError."""
    bodies = {b.name: b for b in mech.bodies}
    joints = {j.name for j in mech.joints}
    if d.carrier not in bodies:
        msg = f"unknown body {d.carrier!r} (bodies: {', '.join(bodies)})"
        raise DesignError([mech.diagnostic(f"{at}.carrier", msg)])
    points = dict(bodies[d.carrier].points)
    if d.at not in points:
        msg = f"body {d.carrier!r} has no point {d.at!r} (points: {', '.join(points)})"
        raise DesignError([mech.diagnostic(f"{at}.at", msg)])
    if d.drive_joint is not None and d.drive_joint not in joints:
        msg = f"unknown joint {d.drive_joint!r} (joints: {', '.join(sorted(joints))})"
        raise DesignError([mech.diagnostic(f"{at}.drive.joint", msg)])


def _counterweight(
    mech: Mechanism, body: str, p: tuple[float, float], mass: float, index: int
) -> Counterweight:
    index += len(mech.body(body).counterweights)
    return Counterweight(
        names.counterweight_link(body, index), body, p, mass, radius=float(np.hypot(*p))
    )


def _mm(p: tuple[float, float]) -> str:
    """A point in mm, round-off below a nanometre shown as 0."""
    x, y = (0.0 if abs(v) < 1e-9 else v * 1e3 for v in p)
    return f"[{x:.6g} mm, {y:.6g} mm]"


def synthesize(
    mech: Mechanism,
    elements: Sequence[Element],
    claims: Sequence[str],
    states: States,
    claims_field: str = "balance.claims",
) -> Synthesis:
    """Solve the claims' conditions for the elements' unknowns on `mech` (elements
    placed), check residual, rank and signs (module docstring), apply the values."""
    cond = Conditions.of(claims)
    us = tuple(e.unknown for e in elements)
    st = stack(mech, states, us, cond)
    if st.failing:
        first = stack(mech, states, us, cond, FORCE_FIRST) if cond.force and cond.moment else st
        raise DesignError([_residual_message(mech, states, us, cond, first, claims_field)])
    if st.undetermined:
        raise DesignError([_rank_message(mech, elements, st, claims_field)])
    _signs(mech, elements, st, states, cond)
    design, unneeded = apply(mech, elements, st)
    return Synthesis(design, st, states, tuple(elements), unneeded)


def _residual_message(
    mech: Mechanism,
    states: States,
    us: tuple[Unknown, ...],
    cond: Conditions,
    st: Stacked,
    claims_field: str,
) -> Diagnostic:
    what = ", ".join(
        f"{c} {st.residual[c]:.3g} {'kg m/s' if c[0] == 'L' else 'kg m^2/s'} "
        f"({st.relative(c):.3g} of the original's peak)"
        for c in st.failing
    )
    claim = " and ".join(
        ["shaking_force"] * any(c.startswith("L") for c in st.failing)
        + ["the shaking moment claim"] * ("H_z" in st.failing)
    )
    found = removers(mech, states, us, cond)
    if found:
        fix = "; it vanishes with " + " or ".join(_detail(c, s) for c, s in found[:6])
        fld = found[0][0].field
    else:
        fix = "; no single added element (a counterweight, a moved centre of mass, a chosen "
        fix += "inertia, a disc geared to a joint) removes it: add several, or drop the claim"
        fld = claims_field
    return mech.diagnostic(
        fld,
        f"the balancing elements cannot meet {claim}: at the best values the momentum keeps "
        f"{what}{fix}",
    )


def _detail(cand: Candidate, st: Stacked) -> str:
    """The candidate with the values that remove the residual."""
    k = len(cand.unknowns)
    vals = [float(v) for v in st.x[len(st.x) - k - (st.c is not None) :][:k]]
    t = cand.unknowns[0].terms[0]
    if isinstance(t, FirstMoment):
        to = _mm((vals[0] / cand.mass, vals[1] / cand.mass))
        return f"{cand.label} ({'e.g. ' if st.undetermined else ''}to {to})"
    return f"{cand.label} ({vals[0]:.6g} {t.unit})"


def _rank_message(
    mech: Mechanism, elements: Sequence[Element], st: Stacked, claims_field: str
) -> Diagnostic:
    by = {e.unknown.name: e for e in elements}
    free = [by[n].label if n in by else "the constant c" for n in st.undetermined]
    fld = by[st.undetermined[0]].field if st.undetermined[0] in by else claims_field
    return mech.diagnostic(
        fld,
        f"the claims do not determine {', '.join(free)} (rank {st.rank} of {st.columns}): "
        "they do not change the momentum independently; give one of them a value or "
        "remove it",
    )


def _signs(
    mech: Mechanism,
    elements: Sequence[Element],
    st: Stacked,
    states: States,
    cond: Conditions,
) -> None:
    """A negative mass or inertia (beyond round-off of its own column) is an error at its
    element; a counterweight is tried on the other side of its body's frame origin."""
    problems = []
    for j, (e, v) in enumerate(zip(elements, st.x, strict=False)):
        if v >= 0 or st.negligible(j):
            continue
        t = e.unknown.terms[0]
        if isinstance(t, CounterweightMass):
            change = _other_side(mech, elements, j, states, cond)
        elif isinstance(t, DiscInertia):
            change = _reversed_ratio(mech, elements, j, states, cond)
        elif isinstance(t, BodyInertia):
            change = "no body has that: add a counter-rotating disc for it"
        else:
            change = "give it a value instead, and solve another element"
        problems.append(
            mech.diagnostic(e.field, f"{e.label} would be negative ({v:.6g} {t.unit}): {change}")
        )
    if problems:
        raise DesignError(problems)


def _reversed_ratio(
    mech: Mechanism, elements: Sequence[Element], j: int, states: States, cond: Conditions
) -> str:
    """What to do with the disc of negative inertia `j`: its ratio reversed, if the design
    solves so with every value >= 0."""
    names = {t.disc for t in elements[j].unknown.terms if isinstance(t, DiscInertia)}
    discs = tuple(
        replace(d, ratio=-d.ratio) if d.name in names else d for d in mech.counter_rotations
    )
    flipped = replace(mech, counter_rotations=discs)
    st = stack(flipped, states, [e.unknown for e in elements], cond)
    ratio = -next(d.ratio for d in mech.counter_rotations if d.name in names)
    if not st.failing and not st.undetermined and feasible(flipped, st):
        return f"reverse its gear ratio: with ratio {ratio:g} it solves to {st.x[j]:.6g} kg m^2"
    return (
        f"with ratio {ratio:g} the design does not balance with every value >= 0 either: "
        "drive it from another joint"
    )


def _other_side(
    mech: Mechanism, elements: Sequence[Element], j: int, states: States, cond: Conditions
) -> str:
    """What to do with the negative counterweight `j`: its point mirrored through the
    body's frame origin, if the design solves there with every value >= 0."""
    us = [e.unknown for e in elements]
    terms = tuple(
        CounterweightMass(t.body, (-t.position[0], -t.position[1]))
        for t in us[j].terms
        if isinstance(t, CounterweightMass)
    )
    us[j] = Unknown(us[j].name, terms)
    st = stack(mech, states, us, cond)
    where = _mm(terms[0].position)
    if not st.failing and not st.undetermined and feasible(mech, st):
        return f"place it on the other side of the body: at {where} it solves to {st.x[j]:.6g} kg"
    return (
        "no mass at this point or at " + where + " balances with the other values >= 0: "
        "move it to where the mass moment it must give points"
    )


def apply(
    mech: Mechanism, elements: Sequence[Element], st: Stacked
) -> tuple[Mechanism, tuple[str, ...]]:
    """`mech` with the solved values (a value that changes the momentum by round-off
    only is zero)."""
    values = {
        e.unknown.name: 0.0 if st.negligible(j) else max(float(v), 0.0)
        for j, (e, v) in enumerate(zip(elements, st.x, strict=False))
    }
    cws: list[Counterweight] = []
    unneeded: list[str] = []
    discs = {d.name: d for d in mech.counter_rotations}
    bodies = {b.name: b for b in mech.bodies}
    for e in elements:
        v = values[e.unknown.name]
        for t in e.unknown.terms:
            if isinstance(t, CounterweightMass):
                if v > 0:
                    count = sum(c.body == t.body for c in cws)
                    cws.append(_counterweight(mech, t.body, t.position, v, count))
                else:
                    unneeded.append(t.body)
            elif isinstance(t, DiscInertia):
                discs[t.disc] = replace(discs[t.disc], inertia=v)
            elif isinstance(t, DiscMass):
                discs[t.disc] = replace(discs[t.disc], mass=v)
            elif isinstance(t, BodyInertia):
                bodies[t.body] = replace(bodies[t.body], inertia=v)
    out = replace(
        mech,
        bodies=tuple(bodies[b.name] for b in mech.bodies),
        counter_rotations=tuple(discs[d.name] for d in mech.counter_rotations),
    )
    return out.with_counterweights(tuple(cws), f"{mech.name}_balanced"), tuple(unneeded)


@dataclass(frozen=True)
class MomentumBalancing:
    """Strategy momentum: the spec's elements, solved for the spec's claims."""

    settings: MomentumConfig
    states: StateSource = states_of
    name: str = "momentum-balancing"

    def apply(self, state: State) -> State:
        if not state.mechanism.dyads or not state.assembled:
            raise PassOrderError("momentum balancing needs the topology and assembly passes")
        if state.derivation is not None:
            raise PassOrderError("the mechanism is already balanced")
        mech, elements = placed(state.mechanism, self.settings)
        mech.verify()
        syn = synthesize(mech, elements, self.settings.claims, self.states(mech))
        return replace(
            state,
            mechanism=syn.design,
            original=state.original or state.mechanism,
            derivation=derivation(syn, self.settings.claims),
        )
