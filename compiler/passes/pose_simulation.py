"""The simulation choices of a mechanism driven by a prescribed output pose (a planar
parallel robot): the actuated joints follow the trajectory, tabulated, by PD-controlled
actuators (compiler/ir/simulation.py records, the emitters format).

- PD gains of every actuated joint (the same for all the models): critically damped,
  natural frequency PD_BANDWIDTH x 2 pi / the trajectory's duration, on the largest
  diagonal entry of the mass matrix in the actuated coordinates over the trajectory (of
  any model).
- Effort limits, per model: EFFORT_MARGIN x the joint's peak kinematic force (torque)
  along the trajectory, rounded up to two significant digits.
- Initial state: the trajectory's start, at rest (the models' zero configuration); no
  warm-up. The recorded period is the trajectory, once.
- The tabulated drive: the actuated joints' tree coordinates and rates at the trajectory's
  check samples (12 significant digits).
"""

from __future__ import annotations

import math

import numpy as np

from compiler.ir.mechanism import Mechanism
from compiler.ir.simulation import Actuator, ModelSimulation, SimulationChoices, TabulatedDrive
from compiler.kinematics.trajectory import follow
from compiler.model.dynamics import actuated_dynamics
from compiler.passes.actuators import (
    EFFORT_MARGIN,
    _gains,
    _round_up,
    rounded,
)
from compiler.passes.base import PassOrderError
from compiler.passes.structure import joint_states


def _tabulated(mech: Mechanism) -> TabulatedDrive:
    assert mech.drive is not None
    t = mech.drive.times()
    states = joint_states(mech, follow(mech, t).motion)
    joints = mech.input_joints
    q = np.stack([states[j].q for j in joints], axis=1)
    v = np.stack([states[j].v for j in joints], axis=1)
    a = np.stack([states[j].vdot for j in joints], axis=1)

    def table(x: np.ndarray) -> tuple[tuple[float, ...], ...]:
        return tuple(tuple(rounded(float(y), 12) + 0.0 for y in row) for row in x)

    times = tuple(rounded(float(x), 12) + 0.0 for x in t)
    return TabulatedDrive(joints, times, table(q), table(v), table(a))


def _initial_state(mech: Mechanism) -> tuple[tuple[str, float, float], ...]:
    assert mech.drive is not None
    states = joint_states(mech, follow(mech, np.array([mech.drive.start])).motion)
    return tuple(
        (name, rounded(float(st.q[0]), 12) + 0.0, rounded(float(st.v[0]), 12) + 0.0)
        for name, st in states.items()
    )


def choose_driven(models: dict[str, Mechanism], time_step: float, cycles: int) -> SimulationChoices:
    mechs = tuple(models.values())
    first = mechs[0]
    if any(m.inputs != first.inputs or m.drive != first.drive for m in mechs):
        raise PassOrderError("the simulated designs must share their drive")
    assert first.drive is not None
    dyn = {name: actuated_dynamics(m) for name, m in models.items()}
    inertia = np.max(
        [np.max(np.diagonal(mq, axis1=1, axis2=2), axis=0) for mq, _ in dyn.values()], axis=0
    )
    speed = 2 * math.pi / first.drive.duration
    rates = {im.joint: q for im, q in zip(first.inputs, _peak_rates(first), strict=True)}
    actuators = []
    for k, im in enumerate(first.inputs):
        g = _gains(mechs, float(inertia[k]), speed)  # wn = PD_BANDWIDTH x speed
        actuators.append(Actuator(im.joint, rates[im.joint], float(im.angle0), g.p, g.d))
    return SimulationChoices(
        actuators=tuple(actuators),
        models=tuple(
            ModelSimulation(
                name,
                tuple(
                    (im.joint, _round_up(EFFORT_MARGIN * float(np.max(np.abs(tau[:, k])))))
                    for k, im in enumerate(m.inputs)
                ),
                _initial_state(m),
            )
            for (name, m), (_, tau) in zip(models.items(), dyn.values(), strict=True)
        ),
        period=float(first.drive.duration),
        law=None,
        warmup_turns=0.0,
        time_step=float(time_step),
        cycles=int(cycles),
        tabulated=_tabulated(first),
    )


def _peak_rates(mech: Mechanism) -> list[float]:
    """The largest |rate| of every actuated joint along the trajectory (rounded)."""
    sol = follow(mech)
    return [rounded(float(np.max(np.abs(sol.qd[:, k]))), 12) for k in range(sol.qd.shape[1])]
