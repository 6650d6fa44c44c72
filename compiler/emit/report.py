"""What the derivation (LaTeX) and design (JSON) emitters read from a compile result, and
the one-turn sweep of the kinematic model that both report.

The emitters are written against `CompileResult` of `compiler.pipeline`; they depend only
on the four attributes below (a structural Protocol), so they neither import the pipeline
nor care whether the result is the pipeline's own dataclass or a test's stand-in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from compiler.ir.config import LoadedSpec
from compiler.ir.derivation import Derivation
from compiler.ir.mechanism import Mechanism
from compiler.ir.stages import Stage
from compiler.kinematics import drive, solve
from compiler.model.dynamics import inertial

R = NDArray[np.float64]

from compiler.version import TOOL as TOOL  # noqa: E402
from compiler.version import tool_version as tool_version  # noqa: E402

# A balanced figure below this fraction of the original's peak is round-off of the kinematic
# model (double precision, a handful of terms of size |f|: ~1e-15 relative), not a residual
# of the design; emitters report it as a bound, never as digits that change between machines.
ROUNDOFF_RELATIVE = 1e-9


class CompileResultLike(Protocol):
    """Structural view of `compiler.pipeline.CompileResult`."""

    @property
    def spec(self) -> LoadedSpec: ...

    @property
    def original(self) -> Mechanism: ...  # decomposed, no counterweights

    @property
    def balanced(self) -> Mechanism: ...  # the same plus the counterweights

    @property
    def derivation(self) -> Derivation: ...

    @property
    def stages(self) -> tuple[Stage, ...]: ...  # original, ..., balanced


@dataclass(frozen=True)
class Changes:
    """What the balancing changed besides adding counterweights: bodies and joints it added
    (an Assur group) and bodies whose own data it changed (a point to attach the group to,
    an inertia set by moment balancing)."""

    added_bodies: tuple[str, ...]
    modified_bodies: tuple[str, ...]
    added_joints: tuple[str, ...]


def changes(original: Mechanism, balanced: Mechanism) -> Changes:
    before = {b.name: b for b in original.bodies}
    joints = {j.name for j in original.joints}
    added = tuple(b.name for b in balanced.bodies if b.name not in before)
    modified = tuple(
        b.name
        for b in balanced.bodies
        if b.name in before
        and (b.mass, b.com, b.inertia, b.points)
        != (before[b.name].mass, before[b.name].com, before[b.name].inertia, before[b.name].points)
    )
    return Changes(added, modified, tuple(j.name for j in balanced.joints if j.name not in joints))


@dataclass(frozen=True)
class ShakingSweep:
    """Shaking force magnitude |f| (N) and shaking moment about the world origin (N m) of
    the original and the balanced mechanism over one input turn, at the spec's constant
    input speed, no gravity (`compiler.model.dynamics.inertial`)."""

    turn: R  # input angle travelled since angle0, rad, 0 .. 2 pi (sign of the speed ignored)
    force_original: R
    force_balanced: R
    moment_original: R
    moment_balanced: R


def one_turn(
    original: Mechanism, balanced: Mechanism, samples: int, endpoint: bool
) -> ShakingSweep:
    """`samples` input angles over one turn from angle0, in the direction of the input speed
    (several inputs: over their period, `turn` its phase 0..2 pi);
    `endpoint=True` closes the curve (plots), False samples the period uniformly (RMS)."""
    if samples < 2:
        raise ValueError("a sweep needs at least two samples")
    turn = np.linspace(0.0, 2.0 * math.pi, samples, endpoint=endpoint)
    if original.drive is not None:  # a pose drive: `turn` is the phase of its trajectory
        from compiler.kinematics.trajectory import follow

        d = original.drive
        t = d.start + turn / (2.0 * math.pi) * d.duration
        io, ib = (inertial(m, follow(m, t).motion) for m in (original, balanced))
    elif len(original.inputs) == 1:
        direction = -1.0 if original.input.speed < 0 else 1.0
        theta = original.input.angle0 + direction * turn
    else:  # several inputs: `turn` is the phase of their common period
        t = turn / (2.0 * math.pi) * drive.period(original).duration
        theta = drive.times_to_inputs(original, t)
    if original.drive is None:
        io = inertial(original, solve(original, theta))
        ib = inertial(balanced, solve(balanced, theta))
    return ShakingSweep(
        turn=turn,
        force_original=np.abs(io.force),
        force_balanced=np.abs(ib.force),
        moment_original=np.asarray(io.moment, dtype=np.float64),
        moment_balanced=np.asarray(ib.moment, dtype=np.float64),
    )


@dataclass(frozen=True)
class Figures:
    peak: float  # max |x| over the samples
    rms: float  # root mean square over the samples


def figures(values: R) -> Figures:
    v = np.asarray(values, dtype=np.float64)
    return Figures(peak=float(np.max(np.abs(v))), rms=float(np.sqrt(np.mean(v * v))))


def at_roundoff(value: float, reference: float) -> bool:
    """True when `value` is round-off relative to `reference` (see ROUNDOFF_RELATIVE)."""
    return abs(value) <= ROUNDOFF_RELATIVE * abs(reference)
