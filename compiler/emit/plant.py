"""Plant-script emitter: `plant.py`, a standalone pydrake simulation of both designs.

The script (depends on pydrake, numpy and matplotlib only) sits next to `original.sdf` and
`balanced.sdf`, builds a discrete SAP MultibodyPlant of each (gravity off), drives every
input joint at the spec's constant speed through its own PD-controlled actuator, starts a
quarter period before the initial configuration from the kinematically consistent joint
positions and velocities there (a warm-up), and records, over whole periods from the
initial configuration on, the wrench at the ground weld (the shaking force and moment) and
the input torques.
`compiler.verify.dynamic` imports the very same file and calls its `simulate`, so the
artifact users run is the one verified.

Every constant reaches the script through the `py` filter (repr); the block that holds
them is fenced with `# fmt: off` / `# fmt: on` so the formatter keeps repr's quoting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from compiler.emit.templates import render
from compiler.errors import DesignError
from compiler.ir.config import LoadedSpec
from compiler.ir.derivation import Derivation
from compiler.ir.mechanism import Mechanism
from compiler.kinematics import drive, inertial, solve
from compiler.passes.lowering import WELD_JOINT
from compiler.passes.structure import joint_states

MODELS = ("original", "balanced")
# PD gains of the input actuator: critically damped, natural frequency this multiple of
# the input speed, on the largest generalised inertia the input sees over a turn.
PD_BANDWIDTH = 50.0
PD_DAMPING_RATIO = 1.0
GAIN_SAMPLES = 360
# The simulation starts this fraction of a turn before angle0, from the kinematic state
# there, so that the start-up of the SAP constraint forces (about 30 deg of crank at the
# paper's speeds) has decayed before the recorded turns begin at angle0.
WARMUP_TURNS = 0.25


class CompiledDesign(Protocol):
    """What the plant emitter and the verifier read from `compiler.pipeline.CompileResult`."""

    @property
    def spec(self) -> LoadedSpec: ...

    @property
    def original(self) -> Mechanism: ...

    @property
    def balanced(self) -> Mechanism: ...

    @property
    def derivation(self) -> Derivation: ...


@dataclass(frozen=True)
class PdGains:
    p: float  # N m / rad
    d: float  # N m s / rad


def input_inertia(mech: Mechanism, samples: int = GAIN_SAMPLES) -> float:
    """Largest generalised inertia about the input over a turn: max 2 T / omega^2."""
    th = drive.cycle(mech, samples)
    ke = inertial(mech, solve(mech, th)).kinetic_energy
    return float(np.max(2.0 * ke / mech.input.speed**2))


def input_inertias(mech: Mechanism, samples: int = GAIN_SAMPLES) -> list[float]:
    """Largest diagonal entry of the mass matrix in the input coordinates over the period,
    per input: M_kk = 2 T of the motion with input k at unit speed and the others still."""
    if len(mech.inputs) == 1:
        return [input_inertia(mech, samples)]
    q = drive.cycle(mech, samples)
    out = []
    for k in range(len(mech.inputs)):
        unit = np.zeros(len(mech.inputs))
        unit[k] = 1.0
        ke = inertial(mech, solve(mech, q, omega=unit)).kinetic_energy
        out.append(float(np.max(2.0 * ke)))
    return out


def rounded(x: float, digits: int) -> float:
    """`x` to `digits` significant digits. Computed constants are rounded before `repr`
    prints them, so a last-bit difference of the trigonometry between machines does not
    change the emitted file (`balance compile --check` compares bytes)."""
    return float(f"{x:.{digits}g}")


def pd_gains(*mechs: Mechanism) -> tuple[PdGains, ...]:
    """PD gains of every input's actuator (the same for all the models), in input order."""
    inertias = [max(col) for col in zip(*(input_inertias(m) for m in mechs), strict=True)]
    return tuple(
        _gains(mechs, inertia, abs(im.speed))
        for inertia, im in zip(inertias, mechs[0].inputs, strict=True)
    )


def _gains(mechs: tuple[Mechanism, ...], inertia: float, speed: float) -> PdGains:
    wn = PD_BANDWIDTH * speed
    p = inertia * wn**2
    d = 2.0 * PD_DAMPING_RATIO * math.sqrt(p * inertia)
    if not (math.isfinite(p) and math.isfinite(d)):
        cws = [c for m in mechs for c in m.counterweights]
        heavy = max(cws, key=lambda c: c.mass, default=None)
        culprit = f"; heaviest counterweight: {heavy.mass:.6g} kg on {heavy.body}" if heavy else ""
        raise DesignError(
            [
                mechs[-1].diagnostic(
                    "balance",
                    f"the design is out of range for simulation: the input sees a generalised "
                    f"inertia of {inertia:.6g} kg m^2 at {speed:.6g} rad/s, "
                    f"so the input actuator's PD gains are not finite numbers{culprit}; "
                    "check the masses, lengths and counterweight radii",
                )
            ]
        )
    return PdGains(rounded(p, 3), rounded(d, 3))


def warmup_angle(mech: Mechanism) -> float:
    """Input angle at the start of the simulation: WARMUP_TURNS before angle0 along the
    motion (the input turns at constant speed, either sign)."""
    return mech.input.angle0 - math.copysign(2.0 * math.pi * WARMUP_TURNS, mech.input.speed)


def law_period(mech: Mechanism) -> float:
    """plant.py's PERIOD: the motion's period, or the ramp of a start-up / braking law."""
    if len(mech.inputs) == 1 and not mech.input.law.constant:
        return mech.input.law.duration(mech.input.speed)
    return drive.period(mech).duration


def law_record(mech: Mechanism) -> tuple[object, ...] | None:
    """plant.py's LAW: (kind, a0, harmonics (order, cos, sin), ramp time); None: constant
    speed."""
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


def render_plant(result: CompiledDesign) -> str:
    """The text of `plant.py` for a compile result."""
    orig, bal = result.original, result.balanced
    if orig.inputs != bal.inputs:
        raise ValueError("original and balanced designs must share their input motion")
    # Per model: a balancing strategy may add bodies and joints (an Assur group).
    x0 = (("original", initial_state(orig)), ("balanced", initial_state(bal)))
    gains = pd_gains(orig, bal)
    verify = result.spec.verify
    inputs = tuple(
        (im.joint, float(im.speed), float(im.angle0), g.p, g.d)
        for im, g in zip(orig.inputs, gains, strict=True)
    )
    return render(
        "plant.py.j2",
        mechanism=result.spec.name,
        models=MODELS,
        inputs=inputs,
        period=float(law_period(orig)),
        law=law_record(orig),
        weld_joint=WELD_JOINT,
        cycles=int(verify.cycles),
        time_step=float(verify.tolerances.dynamic_time_step),
        warmup=WARMUP_TURNS,
        initial_state=x0,
    )
