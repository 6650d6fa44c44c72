"""Pass: the physical choices of the simulation of both designs, recorded in the IR
(`compiler.ir.simulation.SimulationChoices`) for the plant and SDF emitters to format.

- PD gains and effort limits of every input's actuator (compiler/passes/actuators.py).
- Initial state, per model: every moving joint's position and velocity WARMUP_TURNS of the
  period before t = 0, from the kinematics engine (a warm-up: the start-up of the SAP
  constraint forces, about 30 deg of crank at the paper's speeds, has decayed before the
  recorded periods begin at angle0).
- Time step and recorded periods: the spec's verify settings.

Computed numbers are rounded (`rounded`) so that a last-bit difference of the
trigonometry between machines does not change the emitted files.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from compiler.ir.mechanism import Mechanism
from compiler.ir.simulation import Actuator, ModelSimulation, SimulationChoices
from compiler.ir.stages import ordered
from compiler.kinematics import drive, solve
from compiler.passes.actuators import (
    effort_limits,
    pd_gains,
    rounded,
)
from compiler.passes.base import PassOrderError, State
from compiler.passes.structure import joint_states

WARMUP_TURNS = 0.25


def warmup_angle(mech: Mechanism) -> float:
    """Input angle at the start of the simulation: WARMUP_TURNS before angle0 along the
    motion (the input turns at constant speed, either sign)."""
    return mech.input.angle0 - math.copysign(2.0 * math.pi * WARMUP_TURNS, mech.input.speed)


def law_period(mech: Mechanism) -> float:
    """The simulated period: the motion's period, or the ramp of a start-up / braking law."""
    if len(mech.inputs) == 1 and not mech.input.law.constant:
        return mech.input.law.duration(mech.input.speed)
    return drive.period(mech).duration


def law_record(mech: Mechanism) -> tuple[object, ...] | None:
    """(kind, a0, harmonics (order, cos, sin), ramp time); None: constant speed."""
    if len(mech.inputs) != 1 or mech.input.law.constant:
        return None
    law = mech.input.law
    return (law.kind, law.a0, tuple(law.harmonics), law.ramp_time)


def warmup_inputs(mech: Mechanism) -> float | np.ndarray:
    """The inputs at the start of the simulation, WARMUP_TURNS of the period before t = 0
    (for one input: WARMUP_TURNS of a turn before angle0)."""
    if len(mech.inputs) == 1:
        return warmup_angle(mech)
    lead = WARMUP_TURNS * drive.period(mech).duration
    return drive.times_to_inputs(mech, np.array([-lead]))


def initial_state(mech: Mechanism) -> tuple[tuple[str, float, float], ...]:
    """(joint, position, velocity) of every moving joint of the model (tree joints, then
    disc axles) at the start of the simulation (the inputs at `warmup_inputs`), from the
    kinematics engine: positions are relative to the model's zero configuration (angle0),
    12 significant digits (the SAP run does not resolve finer; the SDFormat numbers
    themselves are exact doubles)."""
    if len(mech.inputs) == 1 and not mech.input.law.constant:
        im = mech.input
        th, om, al = im.law.at_times(
            im.angle0, im.speed, np.array([-WARMUP_TURNS * law_period(mech)])
        )
        motion = solve(mech, th, om, al)
    else:
        motion = solve(mech, warmup_inputs(mech))
    states = joint_states(mech, motion)
    return tuple(
        (name, rounded(float(st.q[0]), 12), rounded(float(st.v[0]), 12))
        for name, st in states.items()
    )


def choose(models: dict[str, Mechanism], time_step: float, cycles: int) -> SimulationChoices:
    """The simulation choices for `models` (name -> design; the first is the reference
    for the input motion, which every model shares)."""
    mechs = tuple(models.values())
    first = mechs[0]
    if first.drive is not None:
        from compiler.passes.pose_simulation import choose_driven

        return choose_driven(models, time_step, cycles)
    if any(m.inputs != first.inputs for m in mechs):
        raise PassOrderError("the simulated designs must share their input motion")
    gains = pd_gains(*mechs)
    return SimulationChoices(
        actuators=tuple(
            Actuator(im.joint, float(im.speed), float(im.angle0), g.p, g.d)
            for im, g in zip(first.inputs, gains, strict=True)
        ),
        models=tuple(
            ModelSimulation(name, tuple(effort_limits(m).items()), initial_state(m))
            for name, m in models.items()
        ),
        period=float(law_period(first)),
        law=law_record(first),
        warmup_turns=WARMUP_TURNS,
        time_step=float(time_step),
        cycles=int(cycles),
    )


@dataclass(frozen=True)
class SimulationPass:
    """The simulation choices for every design stage (original, ..., balanced)."""

    time_step: float  # s
    cycles: int
    name: str = "simulation"

    def apply(self, state: State) -> State:
        if state.original is None or state.derivation is None:
            raise PassOrderError("the simulation is chosen for a balanced design")
        stages = ordered(state.original, state.stages, state.mechanism)
        sim = choose({s.name: s.mechanism for s in stages}, self.time_step, self.cycles)
        return replace(state, simulation=sim)
