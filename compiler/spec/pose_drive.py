"""The spec's pose drive (`mechanism.drive`) -> the IR's PoseDrive and actuated inputs, and
its reference checks: the output is a moving body, its point exists, the actuated joints
exist (three of them, distinct: a pose has three coordinates) and the waypoints' times
increase."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from compiler.ir.mechanism import GROUND, InputMotion
from compiler.ir.pose_drive import PoseDrive, Waypoint
from compiler.spec.model import PlanarLinkage
from compiler.spec.units import show

POSE_COORDINATES = 3  # x, y, phi


def _names(names: Any) -> str:
    return ", ".join(names) if names else "none"


def check_drive(
    mech: PlanarLinkage, bodies: dict[str, Any], err: Callable[[str, str], None]
) -> None:
    d = mech.drive
    if d is None:
        return
    at = "mechanism.drive"
    moving = [b for b in bodies if b != GROUND]
    if d.output not in moving:
        what = (
            "ground is fixed: its pose cannot be driven"
            if d.output == GROUND
            else (f"unknown moving body {show(d.output)} (moving bodies: {_names(moving)})")
        )
        err(f"{at}.output", what)
    elif d.point is not None and d.point not in bodies[d.output].points:
        err(
            f"{at}.point",
            f"body {show(d.output)} has no point {show(d.point)} "
            f"(its points: {_names(bodies[d.output].points)})",
        )
    seen: dict[str, int] = {}
    for k, jn in enumerate(d.actuated):
        if jn not in mech.joints:
            err(f"{at}.actuated.{k}", f"unknown joint {show(jn)} (joints: {_names(mech.joints)})")
        elif jn in seen:
            err(f"{at}.actuated.{k}", f"joint {jn} is already actuated (entry {seen[jn]})")
        seen.setdefault(jn, k)
    if len(d.actuated) != POSE_COORDINATES:
        err(
            f"{at}.actuated",
            f"a prescribed pose (x, y, phi) is reached by {POSE_COORDINATES} actuated joints, "
            f"got {len(d.actuated)}",
        )
    for k in range(1, len(d.waypoints)):
        t0, t1 = d.waypoints[k - 1].t, d.waypoints[k].t
        if not t1 > t0:
            err(
                f"{at}.waypoints.{k}.t",
                f"must be after waypoint {k - 1}'s time ({t0:g} s), got {t1:g} s",
            )


def lower_drive(mech: PlanarLinkage) -> tuple[tuple[InputMotion, ...], PoseDrive | None]:
    """The actuated joints as the mechanism's inputs (coordinate 0 until the assembly pass
    solves the start pose) and the trajectory; ((), None) without a pose drive."""
    d = mech.drive
    if d is None:
        return (), None
    inputs = []
    for jn in d.actuated:
        slider = mech.joints[jn].connects[1].partition(".")[0]
        inputs.append(InputMotion(jn, slider, 0.0, 0.0))
    waypoints = tuple(Waypoint(w.t, w.x, w.y, w.phi) for w in d.waypoints)
    return tuple(inputs), PoseDrive(d.output, d.point, waypoints, d.samples)
