"""The Assur group kinds, one module each; `SOLVERS` maps a Dyad.kind to its solve."""

from __future__ import annotations

from compiler.kinematics.groups import rrp, rrr
from compiler.kinematics.groups.base import GroupMotion, KnownPoint

SOLVERS = {"RRR": rrr.solve, "RRP": rrp.solve}

__all__ = ["SOLVERS", "GroupMotion", "KnownPoint"]
