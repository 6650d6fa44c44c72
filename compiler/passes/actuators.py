"""The simulated input actuators' sizes, shared by the simulation choices of crank-driven
(compiler/passes/simulation.py) and pose-driven (compiler/passes/pose_simulation.py)
designs:

- PD gains of every input's actuator (the same for all the models): critically damped,
  natural frequency PD_BANDWIDTH x the input speed, on the largest generalised inertia
  the input sees over a period (of either model).
- Effort limit of every input's actuator, per model: EFFORT_MARGIN x its peak kinematic
  input torque over the period (SAP enforces effort limits on PD-controlled actuators),
  rounded up to two significant digits.
- A serial arm's step response (its plant.py): every joint's PD loop critically damped at
  ARM_PD_BANDWIDTH on the balanced arm's decoupled constant k_i.

Computed numbers are rounded (`rounded`) so that a last-bit difference of the
trigonometry between machines does not change the emitted files.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from compiler.errors import DesignError
from compiler.ir.mechanism import Mechanism
from compiler.kinematics import drive, solve
from compiler.model.dynamics import inertial, input_torque, input_torques

PD_BANDWIDTH = 50.0
ARM_PD_BANDWIDTH = 12.0  # rad/s of every serial-arm joint's PD loop (about 2 Hz)
PD_DAMPING_RATIO = 1.0
GAIN_SAMPLES = 360
EFFORT_MARGIN = 10.0
EFFORT_SAMPLES = 360


@dataclass(frozen=True)
class PdGains:
    p: float  # N m / rad
    d: float  # N m s / rad


def rounded(x: float, digits: int) -> float:
    """`x` to `digits` significant digits."""
    return float(f"{x:.{digits}g}")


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


def _round_up(limit: float) -> float:
    if not (limit > 0 and math.isfinite(limit)):
        return 1.0
    scale = 10.0 ** (math.floor(math.log10(limit)) - 1)
    return math.ceil(limit / scale - 1e-9) * scale


def input_effort_limit(mech: Mechanism) -> float:
    """EFFORT_MARGIN x the peak kinematic input torque over one turn, rounded up to two
    significant digits (a stable number in the emitted file)."""
    th = drive.cycle(mech, EFFORT_SAMPLES)
    peak = float(np.max(np.abs(input_torque(mech, solve(mech, th)))))
    return _round_up(EFFORT_MARGIN * peak)


def effort_limits(mech: Mechanism) -> dict[str, float]:
    """Effort limit of every input joint's actuator: EFFORT_MARGIN x its peak kinematic
    torque (virtual power, model.dynamics.input_torques) over the period of all inputs."""
    if len(mech.inputs) == 1:
        return {mech.input.joint: input_effort_limit(mech)}
    tau = input_torques(mech, solve(mech, drive.cycle(mech, EFFORT_SAMPLES)))
    return {
        im.joint: _round_up(EFFORT_MARGIN * float(np.max(np.abs(tau[:, k]))))
        for k, im in enumerate(mech.inputs)
    }
