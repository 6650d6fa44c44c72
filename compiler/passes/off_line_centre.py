"""Why a force-balanced mechanism's angular momentum keeps a configuration-dependent part
that no geared disc cancels, when the cause is a body's centre of mass: the located error
of the counter-rotations pass (issue 16 item 8: the coefficient shows on the body the
offset couples to, the rocker, while the cause is the coupler)."""

from __future__ import annotations

from compiler.errors import DesignError
from compiler.ir.mechanism import GROUND, Mechanism


def raise_off_line_centre(mech: Mechanism, varying: float) -> None:
    """The cause of a configuration-dependent coefficient of H, when it is a floating link
    (no joint to the ground) whose centre of mass is off the line of its two revolute
    joints, or a slider whose centre of mass is off its pin: a located error at that body's
    centre of mass (the coefficient shows on the body it couples to, not on the cause)."""
    for body in mech.moving_bodies:
        joints = [j for j in mech.joints if body.name in (j.body_a, j.body_b)]
        if any(GROUND in (j.body_a, j.body_b) for j in joints):
            continue
        pins = [complex(*body.point(j.point_on(body.name))) for j in joints]
        com = complex(*body.com)
        revolute = [p for j, p in zip(joints, pins, strict=True) if j.kind == "revolute"]
        if len(joints) == 2 and len(revolute) == 2:
            a, b = revolute
            if abs(b - a) == 0.0:
                continue
            off = abs(((com - a) * (b - a).conjugate()).imag) / abs(b - a)
            what = "off the line of its joints"
        elif any(j.kind == "prismatic" and j.body_b == body.name for j in joints):
            pin = next(p for j, p in zip(joints, pins, strict=True) if j.kind == "prismatic")
            off = abs(com - pin)
            what = "off its pin"
        else:
            continue
        size = max((abs(p - q) for p in pins for q in pins), default=0.0)
        if off > 1e-9 * max(size, 1e-300):
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.bodies.{body.name}.com",
                        f"the centre of mass of {body.name} is {off * 1e3:.4g} mm {what}: "
                        "after force balancing the angular momentum keeps a "
                        f"configuration-dependent part ({varying:.3g} kg m^2), which no "
                        "geared disc cancels; put the centre of mass on that line",
                    )
                ]
            )
