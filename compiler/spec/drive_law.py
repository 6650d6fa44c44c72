"""The spec's input motion law (`mechanism.input.law`) -> the IR's DriveLaw, and its
checks: a law drives a mechanism of one input; a servo law's speed ratio stays positive
over the turn (the crank never stops or reverses within it)."""

from __future__ import annotations

from collections.abc import Callable

from compiler.ir.drive_law import CONSTANT, DriveLaw, from_harmonics, from_table
from compiler.spec.model import InputSpec, PlanarLinkage

MIN_RATIO = 1e-3  # least admissible speed ratio of a servo law over the turn


def drive_law(inp: InputSpec) -> DriveLaw:
    law = inp.law
    if law is None:
        return CONSTANT
    if law.servo is not None:
        if law.servo.table is not None:
            return from_table(tuple(law.servo.table))
        assert law.servo.harmonics is not None
        return from_harmonics(tuple((h.order, h.amplitude, h.phase) for h in law.servo.harmonics))
    if law.start_up is not None:
        return DriveLaw("start_up", ramp_time=law.start_up.duration)
    assert law.braking is not None
    return DriveLaw("braking", ramp_time=law.braking.duration)


def check_laws(mech: PlanarLinkage, err: Callable[[str, str], None]) -> None:
    drives = mech.drives
    for fld, inp in drives:
        if inp.law is None:
            continue
        if len(drives) > 1:
            err(f"{fld}.law", "a motion law drives a mechanism of one input (give `input`)")
            continue
        law = drive_law(inp)
        if law.kind == "servo":
            lo, _ = law.ratio_range()
            if lo < MIN_RATIO:
                err(
                    f"{fld}.law.servo",
                    f"the speed ratio falls to {lo:.4g} within the turn (must stay >= "
                    f"{MIN_RATIO:g}: the crank would stop or reverse); reduce the amplitudes",
                )
