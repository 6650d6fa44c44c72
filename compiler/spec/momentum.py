"""Spec checks and lowering of strategy `momentum` (the loader calls these): the discs'
references (as strategy counter-rotations), the bodies whose inertia is solved, the
claims, and at least one value to solve."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from compiler.ir.claims import SHAKING_MOMENT_ANY_MOTION, SHAKING_MOMENT_CONSTANT_SPEED
from compiler.ir.config import MomentumConfig, MomentumCounterweight, MomentumDisc
from compiler.ir.mechanism import GROUND
from compiler.spec.balance_model import MomentumBalance
from compiler.spec.counter_rotation import check_counter_rotations
from compiler.spec.model_base import SOLVE
from compiler.spec.rules import rule_links
from compiler.spec.units import show


def check_momentum(
    balance: MomentumBalance,
    mech: Any,
    bodies: dict[str, Any],
    err: Callable[[str, str], None],
) -> None:
    """The discs' references as strategy counter-rotations checks them, except those to
    bodies and joints the structural rules add (the pass checks these, located at the
    same fields: compiler/passes/momentum_balancing.placed)."""
    added = {name for name, _ in rule_links(balance)}

    def disc_err(fld: str, message: str) -> None:
        name = fld.split(".")[2] if fld.startswith("balance.discs.") else ""
        d = balance.discs.get(name)
        if d is not None and fld.endswith((".carrier", ".at")) and d.carrier in added:
            return
        if d is not None and fld.endswith(".drive.joint") and added:
            return
        err(fld, message)

    check_counter_rotations(balance, mech, bodies, disc_err)  # type: ignore[arg-type]
    for i, claim in enumerate(balance.claims):
        if claim in balance.claims[:i]:
            err(f"balance.claims.{i}", f"{claim} is listed twice")
    n_inputs = len(list(mech.drives))
    if SHAKING_MOMENT_CONSTANT_SPEED in balance.claims and n_inputs != 1:
        err(
            "balance.claims",
            f"{SHAKING_MOMENT_CONSTANT_SPEED} (H = c * input speed) needs one input, the "
            f"mechanism has {n_inputs}: claim {SHAKING_MOMENT_ANY_MOTION} (H = 0) instead",
        )
    for name in balance.inertias:
        fld = f"balance.inertias.{name}"
        if name == GROUND:
            err(fld, "ground is fixed: its inertia does not enter the momentum")
        elif name not in bodies and name not in added:
            err(fld, f"unknown body {show(name)} (bodies: {', '.join([*bodies, *added])})")
    given = [c.mass for c in balance.counterweights.values()]
    given += [x for d in balance.discs.values() for x in (d.inertia, d.mass)]
    if balance.inertias or SOLVE in given:
        return
    err(
        "balance",
        "nothing to solve: write solve for a counterweight's mass, a disc's inertia or mass, "
        "or list a body under inertias (strategy given checks a design as built)",
    )


def _value(v: float | str) -> float | None:
    """None for a value to solve."""
    return None if v == SOLVE else float(v)


def lower_momentum(balance: Any) -> MomentumConfig | None:
    if not isinstance(balance, MomentumBalance):
        return None
    cws = tuple(
        MomentumCounterweight(body, (float(c.at[0]), float(c.at[1])), _value(c.mass))
        for body, c in balance.counterweights.items()
    )
    discs = tuple(
        MomentumDisc(
            name=n,
            carrier=d.carrier,
            at=d.at,
            ratio=d.drive.ratio,
            drive_joint=d.drive.joint,
            drive_disc=d.drive.disc,
            inertia=_value(d.inertia),
            mass=_value(d.mass),
        )
        for n, d in balance.discs.items()
    )
    return MomentumConfig(tuple(balance.claims), cws, discs, tuple(balance.inertias))
