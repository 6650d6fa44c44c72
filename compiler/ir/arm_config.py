"""What the loader hands on for a `serial-arm` spec: the arm IR and its settings (SI)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from compiler.ir.arm import SerialArm


@dataclass(frozen=True)
class ArmVerifyConfig:
    samples: int = 200  # random configurations and velocities in Drake
    seed: int = 0
    # decoupling: off-diagonal / diagonal of C^T M C, its variation, bias and gravity
    # variation, relative (the acceptance bound)
    tolerance: float = 1e-9
    # plant.py: PD loops per joint, a step of `step` (rad or m) in `step_joint`
    step_joint: int = 0  # index into the arm's joints
    step: float = 0.2
    duration: float = 2.0  # s
    time_step: float = 1e-3  # s


@dataclass(frozen=True)
class LoadedArmSpec:
    path: str
    name: str
    description: str
    arm: SerialArm
    strategy: str  # "decoupled-dynamics"
    verify: ArmVerifyConfig
    source_map: Mapping[str, tuple[int, int]] = field(default_factory=dict, compare=False)
    inputs: Mapping[str, Any] = field(default_factory=dict, compare=False)
    # the spec's YAML data with its sugar expanded (a DH table as bodies and joints)
    expanded: Mapping[str, Any] = field(default_factory=dict, compare=False)
