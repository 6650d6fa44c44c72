"""Assembly of a mechanism driven by a prescribed output pose (Mechanism.drive), pose by
pose along the trajectory's check samples: every group closes (the pose is reachable), no
group and no pose is singular (kinematics/trajectory.py: the actuated joints fix the
output's pose), and every joint stays in its `range` (a leg's stroke). Each failure is a
design error naming the time and the pose, located at the nearest waypoint (or, for a
range, at the joint's range). The inputs (the actuated joints) get their coordinate and
rate at the trajectory's start."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from compiler.errors import DesignError
from compiler.ir.mechanism import Mechanism
from compiler.kinematics.inverse import InverseFailure
from compiler.kinematics.motion import Motion
from compiler.kinematics.trajectory import (
    SINGULAR_POSE,
    follow,
    joint_coordinate,
    pose_conditioning,
    range_violation,
    singular_sample,
)


def _waypoint_field(mech: Mechanism, t: float) -> str:
    assert mech.drive is not None
    times = np.array([w.t for w in mech.drive.waypoints])
    return f"mechanism.drive.waypoints.{int(np.argmin(np.abs(times - t)))}"


def _fail(mech: Mechanism, fld: str, message: str) -> DesignError:
    return DesignError([mech.diagnostic(fld, message)])


def joint_value(mech: Mechanism, joint: str, q: float) -> str:
    if mech.joint(joint).kind == "prismatic":
        return f"{q:.6g} m"
    return f"{math.degrees(q):.6g} deg"


def check_ranges(mech: Mechanism, motion: Motion, where: Callable[[int], str]) -> None:
    """DesignError at the first sample where a joint leaves its range; `where(i)` says
    when sample i is (a time and pose, or the input angles)."""
    bad = range_violation(mech, motion)
    if bad is None:
        return
    i, jn, q = bad
    j = mech.joint(jn)
    assert j.range is not None
    lo, hi = (joint_value(mech, jn, v) for v in j.range)
    kind = "travel" if j.kind == "prismatic" else "relative angle"
    raise _fail(
        mech,
        f"mechanism.joints.{jn}.range",
        f"at {where(i)}: joint {jn} would be at {joint_value(mech, jn, q)} ({kind}), outside "
        f"its range {lo} .. {hi}; widen the range or change the motion",
    )


def check_driven(mech: Mechanism) -> Mechanism:
    """The checks above; the mechanism with its inputs' start coordinates."""
    d = mech.drive
    assert d is not None
    t = d.times()
    try:
        sol = follow(mech, t)
    except InverseFailure as e:
        raise _fail(
            mech, _waypoint_field(mech, e.time), f"{e} ({d.describe_pose(e.time)})"
        ) from None
    det = pose_conditioning(mech, t)
    found = singular_sample(det)
    if found is not None:
        i, k = found
        names = ", ".join(mech.input_joints)
        why = (
            f"|det| {abs(det[i]):.3g} < {SINGULAR_POSE:g}"
            if k is None
            else f"det changes sign between t = {t[k]:.6g} s and {t[k + 1]:.6g} s"
        )
        raise _fail(
            mech,
            _waypoint_field(mech, float(t[i])),
            f"singular pose at {d.describe_pose(float(t[i]))}: the actuated joints {names} "
            f"do not fix the pose of {d.body} there (their normalised actuation matrix: "
            f"{why}); move the trajectory away from this pose or change the geometry",
        )
    check_ranges(mech, sol.motion, lambda i: d.describe_pose(float(t[i])))
    inputs = tuple(
        replace(im, angle0=float(q[0]), speed=float(qd[0]) + 0.0)
        for im, (q, qd, _) in (
            (im, joint_coordinate(mech, sol.motion, im.joint)) for im in mech.inputs
        )
    )
    return replace(mech, inputs=inputs)
