"""What the loader hands to the rest of the compiler: the IR plus the typed settings of
the spec's `balance:` and `verify:` sections (all values in SI)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from compiler.ir.mechanism import Mechanism


@dataclass(frozen=True)
class CounterweightRequest:
    """A counterweight the designer asks for on `body`: give its distance from the body's
    frame origin (`radius`, the pass solves mass and direction) or its mass (`mass`, the
    pass solves radius and direction)."""

    body: str
    radius: float | None = None
    mass: float | None = None
    radius_of_gyration: float = 0.0  # of the counterweight about its own centre


@dataclass(frozen=True)
class BalanceConfig:
    strategy: str  # "counterweights" (force balancing); later "assur-rrr", "assur-rrp"
    counterweights: tuple[CounterweightRequest, ...]


@dataclass(frozen=True)
class Tolerances:
    # exact check (Drake momentum along the kinematic motion): balanced / original peak
    force_ratio: float = 1e-9
    moment_ratio: float = 1e-9  # applied only by strategies that balance the moment
    # dynamic check (SAP simulation, regularised constraints: first order in time_step)
    dynamic_force_ratio: float = 2e-2
    dynamic_time_step: float = 1e-4


@dataclass(frozen=True)
class VerifyConfig:
    cycles: int = 1  # crank turns simulated in the dynamic check
    samples: int = 360  # crank positions per turn in the exact check
    tolerances: Tolerances = Tolerances()


@dataclass(frozen=True)
class LoadedSpec:
    path: str  # as given on the command line (used in diagnostics)
    name: str
    description: str
    mechanism: Mechanism  # not yet decomposed (dyads empty)
    balance: BalanceConfig
    verify: VerifyConfig
    source_map: Mapping[str, tuple[int, int]] = field(default_factory=dict, compare=False)
    # the spec as plain data, values normalised to SI floats (design.json echoes it)
    inputs: Mapping[str, Any] = field(default_factory=dict, compare=False)
