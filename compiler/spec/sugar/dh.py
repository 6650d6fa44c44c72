"""A serial arm's DH table as sugar: each `dh:` row becomes the body and joint it means.

Standard Denavit-Hartenberg: frame i is fixed to link i and T_{i-1,i} = Rz(theta_i) Tz(d_i)
Tx(a_i) Rx(alpha_i); joint i moves link i about (revolute) or along (prismatic) the z axis
of frame i-1; frame 0 is the base frame. A row expands into

- `pose`: frame i at the reference configuration, T_{0,i} = T_{0,i-1} T_{i-1,i}, as a
  position and SDFormat roll-pitch-yaw;
- `joint.at`: the origin of frame i-1, `joint.axis`: its z axis, both in the base frame;
  `joint.parent`: link i-1 (`world` for the first link).

Centres of mass, inertias and discs stay in the link frames, which are the DH frames. A
link given by `pose` may precede a DH row: the row is then relative to that link's frame.
The expansion is the whole of what a DH row means: the loader sees bodies and joints only
(the rows are kept beside them for the derivation's DH table).
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.ir.multibody import WORLD, rotation_rpy, rpy_of
from compiler.spec.arm_model import ArmLinkSpec, DHSpec, PoseSpec, SerialArmSpec

R3 = NDArray[np.float64]


def dh_transform(row: DHSpec) -> tuple[R3, R3]:
    """(R, p) of T_{i-1,i} at the reference configuration."""
    ct, st = math.cos(row.theta), math.sin(row.theta)
    ca, sa = math.cos(row.alpha), math.sin(row.alpha)
    R = np.array([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]])
    p = np.array([row.a * ct, row.a * st, row.d])
    return R, p


def _list(v: R3) -> list[float]:
    return [float(v[0]), float(v[1]), float(v[2])]


def expand_dh(arm: SerialArmSpec) -> tuple[SerialArmSpec, dict[str, DHSpec]]:
    """The arm with every DH row replaced by its body pose and joint (axis, point, parent),
    and the rows by link name."""
    R0, o0 = np.eye(3), np.zeros(3)
    parent = WORLD
    links: dict[str, ArmLinkSpec] = {}
    rows: dict[str, DHSpec] = {}
    for name, lk in arm.links.items():
        if lk.dh is not None:
            R, p = dh_transform(lk.dh)
            Ri, oi = R0 @ R, o0 + R0 @ p
            joint = lk.joint.model_copy(
                update={"parent": parent, "at": _list(o0), "axis": _list(R0[:, 2])}
            )
            pose = PoseSpec.model_construct(position=_list(oi), rpy=list(rpy_of(Ri)))
            links[name] = lk.model_copy(update={"dh": None, "pose": pose, "joint": joint})
            rows[name] = lk.dh
            R0, o0 = Ri, oi
        else:
            assert lk.pose is not None
            links[name] = lk
            R0 = rotation_rpy(_v3(lk.pose.rpy))
            o0 = np.array(lk.pose.position, dtype=float)
        parent = name
    return arm.model_copy(update={"links": links}), rows


def _v3(v: list[float]) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _metres(v: list[float]) -> list[str]:
    return [f"{x!r} m" for x in v]


def expanded_data(raw: dict[str, Any], arm: SerialArmSpec) -> dict[str, Any]:
    """The spec's YAML data with every DH row written out as the body and joint it means
    (`balance check --expanded`): values the expansion computes are exact (repr) in m and
    rad, so the printed spec loads to the same IR; everything else is as written."""
    expanded, rows = expand_dh(arm)
    out = copy.deepcopy(raw)
    links = out["mechanism"]["links"]
    for name in rows:
        lk = expanded.links[name]
        assert lk.pose is not None and lk.joint.at is not None and lk.joint.axis is not None
        entry = links[name]
        del entry["dh"]
        joint = dict(entry["joint"])
        joint.update(
            parent=lk.joint.parent, at=_metres(lk.joint.at), axis=[float(x) for x in lk.joint.axis]
        )
        new = {"joint": joint}
        new["pose"] = {
            "position": _metres(lk.pose.position),
            "rpy": [f"{x!r} rad" for x in lk.pose.rpy],
        }
        new.update((k, v) for k, v in entry.items() if k != "joint")
        links[name] = new
    return out
