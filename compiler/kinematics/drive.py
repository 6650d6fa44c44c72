"""Drive samples: the inputs' constant-speed motion over the period of all inputs.

Input k turns at speed w_k. If every speed ratio w_k / w_1 is a ratio p_k / q_k of small
integers (|q_k| <= MAX_DENOMINATOR, within RATIO_TOL), the motion repeats after
T = lcm(q_k) 2 pi / |w_1|, during which input k makes |w_k| T / (2 pi) whole turns: the
checks run over that period. Otherwise the motion never repeats and comes arbitrarily
close to every combination of input angles: the assembly check then covers the grid of all
combinations (each input over a full turn), and the drive samples span the slowest input's
turn (a stated choice, not a period).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from compiler.ir.mechanism import Mechanism
from compiler.kinematics.motion import R

MAX_DENOMINATOR = 12
RATIO_TOL = 1e-9  # relative


@dataclass(frozen=True)
class Period:
    duration: float  # s
    turns: tuple[float, ...]  # whole turns of each input over `duration`
    periodic: bool  # the speed ratios are ratios of small integers
    statement: str  # what period the checks cover, for messages and the design record


def period(mech: Mechanism) -> Period:
    w = [i.speed for i in mech.inputs]
    base = 2 * math.pi / abs(w[0])
    if len(w) == 1:
        return Period(base, (1.0,), True, "one turn of the input")
    fracs = []
    for wk in w[1:]:
        r = wk / w[0]
        f = Fraction(r).limit_denominator(MAX_DENOMINATOR)
        if abs(float(f) - r) > RATIO_TOL * abs(r):
            slow = min(range(len(w)), key=lambda k: abs(w[k]))
            duration = 2 * math.pi / abs(w[slow])
            names = ", ".join(i.joint for i in mech.inputs)
            return Period(
                duration,
                tuple(abs(x) * duration / (2 * math.pi) for x in w),
                False,
                f"the speed ratio {wk:.6g}/{w[0]:.6g} = {r:.9g} of inputs {names} is not a "
                f"ratio of integers up to {MAX_DENOMINATOR}: the motion never repeats; "
                "assembly is checked at every combination of input angles, the motion over "
                f"one turn of the slowest input {mech.inputs[slow].joint} ({duration:.6g} s)",
            )
        fracs.append(f)
    k = math.lcm(*(f.denominator for f in fracs))
    duration = k * base
    turns = tuple(abs(x) * duration / (2 * math.pi) for x in w)
    each = ", ".join(f"{i.joint} {round(t)}" for i, t in zip(mech.inputs, turns, strict=True))
    return Period(duration, turns, True, f"the common period {duration:.6g} s (turns: {each})")


def samples(mech: Mechanism, per_turn: int) -> tuple[R, R]:
    """(t, q): times over the period and the input values there, q of shape (n, m) (n
    from `per_turn` samples per turn of the fastest input), endpoint excluded."""
    p = period(mech)
    n = max(int(round(per_turn * max(p.turns))), per_turn)
    t = np.linspace(0.0, p.duration, n, endpoint=False)
    q = np.stack([i.angle0 + i.speed * t for i in mech.inputs], axis=1)
    return t, q


def grid(mech: Mechanism, per_turn: int) -> R:
    """Every combination of input angles, each input over a full turn from its initial
    angle: shape (per_turn ** m, m)."""
    axes = [i.angle0 + np.linspace(0.0, 2 * math.pi, per_turn, endpoint=False) for i in mech.inputs]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in mesh], axis=1)


def initial(mech: Mechanism) -> R | float:
    """The input values at t = 0, in the form `solve` takes (a float for one input)."""
    if len(mech.inputs) == 1:
        return mech.inputs[0].angle0
    return np.array([[i.angle0 for i in mech.inputs]])


def cycle(mech: Mechanism, n: int) -> R:
    """`n` input samples over one period of all inputs, endpoint excluded, in the form
    `solve` takes: for one input, its angles over one turn (angle0 + 2 pi k / n, as the
    passes always sampled it); for several, (n, m) values at t = T k / n."""
    if len(mech.inputs) == 1:
        return mech.inputs[0].angle0 + np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return times_to_inputs(mech, cycle_times(mech, n))


def cycle_times(mech: Mechanism, n: int) -> R:
    """The times of `cycle(mech, n)`: T k / n over the period T (one turn of a single
    input, at its speed)."""
    return np.linspace(0.0, period(mech).duration, n, endpoint=False)


def times_to_inputs(mech: Mechanism, t: R) -> R:
    """(n, m) input values at times t (constant speeds)."""
    return np.stack([i.angle0 + i.speed * np.asarray(t) for i in mech.inputs], axis=1)
