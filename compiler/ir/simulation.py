"""The physical choices of the simulation of a compiled linkage, made by the simulation
pass (`compiler.passes.simulation`) and only formatted by the emitters: the input
actuators' PD gains, each model's effort limits and initial joint state, the time step,
the warm-up and the recorded periods."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Actuator:
    """The PD-controlled actuator of one input joint (the same in every model)."""

    joint: str
    speed: float  # rad/s (the input's constant speed, or the law's nominal speed)
    angle0: float  # rad, the input at t = 0
    kp: float  # N m / rad
    kd: float  # N m s / rad


@dataclass(frozen=True)
class ModelSimulation:
    """One model (original or balanced): its actuators' effort limits and the state it
    starts from, (joint, position relative to the model's zero configuration, velocity)
    for every moving joint (tree joints, then disc axles)."""

    model: str
    effort_limits: tuple[tuple[str, float], ...]  # (input joint, N m or N)
    initial_state: tuple[tuple[str, float, float], ...]

    def efforts(self) -> dict[str, float]:
        return dict(self.effort_limits)


@dataclass(frozen=True)
class TabulatedDrive:
    """The actuated joints' motion along a prescribed output trajectory, tabulated at the
    trajectory's check samples for the plant's PD set points: per joint (in input order)
    its tree coordinate relative to the model's zero configuration (the trajectory's
    start), its rate and acceleration, 12 significant digits."""

    joints: tuple[str, ...]
    t: tuple[float, ...]  # s
    position: tuple[tuple[float, ...], ...]  # per sample, per joint (m or rad)
    rate: tuple[tuple[float, ...], ...]
    acceleration: tuple[tuple[float, ...], ...]


@dataclass(frozen=True)
class SimulationChoices:
    actuators: tuple[Actuator, ...]  # in input order
    models: tuple[ModelSimulation, ...]
    period: float  # s: the motion's period, or the ramp of a start-up / braking law
    law: tuple[object, ...] | None  # (kind, a0, harmonics, ramp time); None: constant speed
    warmup_turns: float  # fraction of the period simulated before t = 0
    time_step: float  # s, the discrete plant's step
    cycles: int  # recorded periods
    tabulated: TabulatedDrive | None = None  # a pose drive's actuated joints (else None)

    def model(self, name: str) -> ModelSimulation:
        for m in self.models:
            if m.model == name:
                return m
        raise KeyError(name)
