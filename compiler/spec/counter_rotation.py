"""Spec checks and lowering of strategy `counter-rotations` (the discs and the solutions
to compare with); the loader calls these."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from compiler.ir import names
from compiler.ir.config import BalanceConfig, CounterRotationConfig, DiscRequest
from compiler.spec.model import CounterRotationBalance
from compiler.spec.units import show


def check_counter_rotations(
    balance: CounterRotationBalance,
    mech: Any,
    bodies: dict[str, Any],
    err: Callable[[str, str], None],
) -> None:
    """Every disc's carrier, point and drive exist; disc names are new."""
    joints = mech.joints
    for name, d in balance.discs.items():
        at = f"balance.discs.{name}"
        generated = {names.counterweight_link(b) for b in balance.counterweights}
        generated |= {names.counterweight_weld(c) for c in generated} | {names.WELD_JOINT}
        axles = {names.disc_axle(d) for d in balance.discs}
        if name in bodies or name in joints:
            err(at, f"{show(name)} is already a body or joint: a disc needs a new name")
        elif names.is_reserved(name) or name in generated or name in axles:
            err(at, f"{show(name)} is a name the models reserve or generate: choose another")
        elif names.disc_axle(name) in bodies or names.disc_axle(name) in joints:
            err(at, f"the disc's axle joint {names.disc_axle(name)} would clash with a name")
        carrier = bodies.get(d.carrier)
        if carrier is None:
            err(f"{at}.carrier", f"unknown body {show(d.carrier)} (bodies: {', '.join(bodies)})")
        elif d.at not in carrier.points:
            err(
                f"{at}.at",
                f"body {show(d.carrier)} has no point {show(d.at)} "
                f"(points: {', '.join(carrier.points)})",
            )
        if d.drive.joint is not None and d.drive.joint not in joints:
            err(
                f"{at}.drive.joint",
                f"unknown joint {show(d.drive.joint)} (joints: {', '.join(joints)})",
            )
        if d.drive.disc is not None:
            if d.drive.disc not in balance.discs:
                err(
                    f"{at}.drive.disc",
                    f"unknown disc {show(d.drive.disc)} "
                    f"(discs: {', '.join(balance.discs) or 'none'})",
                )
            elif d.drive.disc == name or _cycle(balance, name):
                err(f"{at}.drive.disc", "the gear train drives itself (a cycle of discs)")


def _cycle(balance: CounterRotationBalance, start: str) -> bool:
    seen = {start}
    cur = balance.discs[start].drive.disc
    while cur is not None and cur in balance.discs:
        if cur in seen:
            return True
        seen.add(cur)
        cur = balance.discs[cur].drive.disc
    return False


def lower_counter_rotations(
    balance: Any, lower_balance: Callable[[Any], BalanceConfig]
) -> CounterRotationConfig | None:
    if not isinstance(balance, CounterRotationBalance):
        return None
    discs = tuple(
        DiscRequest(
            name=n,
            carrier=d.carrier,
            at=d.at,
            ratio=d.drive.ratio,
            drive_joint=d.drive.joint,
            drive_disc=d.drive.disc,
            mass=d.mass if d.mass is not None else balance.disc_mass,
        )
        for n, d in balance.discs.items()
    )
    compare = tuple((label, lower_balance(b)) for label, b in balance.compare.items())
    return CounterRotationConfig(discs, balance.disc_mass, compare)
