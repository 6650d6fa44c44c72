"""The Assur group kinds, one module each; `GROUPS` maps a Dyad.kind to its GroupKind.
A new kind is a new module here with its `KIND`, added to `GROUPS` (and to the IR's
DyadKind, the topology pass's recognition and its assembly hint)."""

from __future__ import annotations

from compiler.kinematics.groups import rpr, rrp, rrr
from compiler.kinematics.groups.base import GroupKind, GroupMotion, KnownPoint, joint_gap

GROUPS: dict[str, GroupKind] = {"RRR": rrr.KIND, "RRP": rrp.KIND, "RPR": rpr.KIND}

__all__ = ["GROUPS", "GroupKind", "GroupMotion", "KnownPoint", "joint_gap"]
