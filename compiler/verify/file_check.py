"""The exact check from the file: shaking force and moment of an emitted model along the
drive, every joint state closed from the model's own numbers (compiler.verify.closure).

The shaking force and moment are the time derivative of the total momentum
`CalcSpatialMomentumInWorldAboutPoint(context, origin)` along the file-closed motion: the
plant is converted with `ToAutoDiffXd()` and seeded with (qdot, vdot), so the derivative
comes out exactly (to round-off), without differencing. The input torques come from the
tree's inverse dynamics (`CalcInverseDynamics`, no gravity or external force) projected
onto the inputs by virtual work: tau_in = N^T tau_ID with N = dq/dq_in, whose columns span
the motions the constraints allow, so the cut joints' constraint forces do no work on them.

Nothing here reads the compiler's IR: only the SDFormat text and the drive.
pydrake is imported lazily.
"""

from __future__ import annotations

import importlib
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.verify.closure import ClosedMotion, LoopClosure
from compiler.verify.plan import Drive

R = NDArray[np.float64]


def load_plant(sdf_text: str, time_step: float = 0.0) -> tuple[Any, Any]:
    """A finalised MultibodyPlant (no SceneGraph) of `sdf_text` under strict parsing, and
    its model instance. A continuous plant is enough for kinematics and momentum: Drake
    refuses ball constraints only when it computes dynamics."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(time_step)
    parser = Parser(plant)
    parser.SetStrictParsing()
    (instance,) = parser.AddModelsFromString(sdf_text, "sdf")
    plant.Finalize()
    return plant, instance


class FileModel:
    """One emitted model: its plant, AutoDiff plant and loop closure."""

    def __init__(self, sdf_text: str, inputs: tuple[str, ...]):
        self.plant, self.instance = load_plant(sdf_text)
        self.closure = LoopClosure(self.plant, self.instance, sdf_text, inputs)
        self.plant_ad = self.plant.ToAutoDiffXd()
        self.ctx = self.plant.CreateDefaultContext()
        self.ctx_ad = self.plant_ad.CreateDefaultContext()

    def momentum(self, q: R, v: R, vdot: R) -> tuple[R, R, R, R]:
        """Linear and angular momentum about the world origin and their time rates,
        each (n, 3), at the states (n, nq) given (qdot = v)."""
        ad: Any = importlib.import_module("pydrake.autodiffutils")  # stubs mistype arrays
        n = q.shape[0]
        lin, ang, dlin, dang = (np.zeros((n, 3)) for _ in range(4))
        origin = ad.InitializeAutoDiff(np.zeros(3), np.zeros((3, 1)))[:, 0]
        for k in range(n):
            self.plant_ad.SetPositions(
                self.ctx_ad, ad.InitializeAutoDiff(q[k], v[k][:, None])[:, 0]
            )
            self.plant_ad.SetVelocities(
                self.ctx_ad, ad.InitializeAutoDiff(v[k], vdot[k][:, None])[:, 0]
            )
            h = self.plant_ad.CalcSpatialMomentumInWorldAboutPoint(self.ctx_ad, origin)
            for arr, darr, vec in ((ang, dang, h.rotational()), (lin, dlin, h.translational())):
                arr[k] = ad.ExtractValue(vec)[:, 0]
                grad = ad.ExtractGradient(vec)
                darr[k] = grad[:, 0] if grad.shape[1] else 0.0
        return lin, ang, dlin, dang

    def input_torques(self, q: R, v: R, vdot: R, nmap: R) -> R:
        """tau_in = N^T tau_ID per sample, (n, inputs)."""
        from pydrake.multibody.tree import MultibodyForces

        no_forces = MultibodyForces(self.plant)  # zero: no gravity, no applied forces
        out = np.zeros((q.shape[0], nmap.shape[2]))
        for k in range(q.shape[0]):
            self.plant.SetPositions(self.ctx, q[k])
            self.plant.SetVelocities(self.ctx, v[k])
            tau = self.plant.CalcInverseDynamics(self.ctx, vdot[k], no_forces)
            out[k] = nmap[k].T @ tau
        return out

    def body_points(self, q: R, bodies: list[tuple[str, R]]) -> R:
        """World positions (n, points, 3) of body-frame points (3, m) of named bodies."""
        plant, world = self.plant, self.plant.world_frame()
        frames = [(plant.GetBodyByName(b, self.instance).body_frame(), p) for b, p in bodies]
        out = []
        for k in range(q.shape[0]):
            plant.SetPositions(self.ctx, q[k])
            row = [plant.CalcPointsPositions(self.ctx, f, p, world).T for f, p in frames]
            out.append(np.concatenate(row, axis=0) if row else np.zeros((0, 3)))
        return np.array(out)


@dataclass(frozen=True)
class FileCheck:
    """Shaking force and moment of one model along the drive, closed from its file."""

    model: str
    t: R  # (n,) s
    angle: R  # (n,) the first input's spec angle (rad)
    closed: ClosedMotion
    momentum: R  # (n, 3) kg m/s
    angular_momentum: R  # (n, 3) kg m^2/s, about the world origin
    force: R  # (n, 3) dL/dt: the force the frame applies to the mechanism
    moment: R  # (n, 3) dH/dt about the world origin
    input_torque: R  # (n, inputs) N m or N
    assembly_residual: float  # max constraint residual of the file at q = 0 (m)
    size: float  # the model's length scale (m)
    seconds: float  # parse, closure, momentum, inverse dynamics (pydrake import excluded)

    @property
    def force_norm(self) -> R:
        return np.asarray(np.linalg.norm(self.force, axis=1))

    @property
    def moment_norm(self) -> R:
        return np.asarray(np.linalg.norm(self.moment, axis=1))

    @property
    def peak_force(self) -> float:
        return float(np.max(self.force_norm))

    @property
    def rms_force(self) -> float:
        return float(np.sqrt(np.mean(self.force_norm**2)))

    @property
    def peak_moment(self) -> float:
        return float(np.max(self.moment_norm))

    @property
    def rms_moment(self) -> float:
        return float(np.sqrt(np.mean(self.moment_norm**2)))

    @property
    def peak_input_torque(self) -> float:
        return float(np.max(np.abs(self.input_torque)))

    def as_dict(self) -> dict[str, Any]:
        return {
            "model": self.model,
            "samples": int(self.t.shape[0]),
            "peak_force": self.peak_force,
            "rms_force": self.rms_force,
            "peak_moment": self.peak_moment,
            "rms_moment": self.rms_moment,
            "peak_input_torque": self.peak_input_torque,
            "closure_residual": self.closed.residual,
            "closure_newton_iterations": self.closed.iterations,
            "closure_conditioning": self.closed.conditioning,
            "assembly_residual": self.assembly_residual,
            "length_scale": self.size,
            "seconds": self.seconds,
        }


def check_file(fm: FileModel, model: str, drive: Drive) -> FileCheck:
    """The exact check of `fm` along `drive`."""
    q_in, v_in, a_in = drive.states()
    return check_states(fm, model, drive.times(), drive.input_angles(), q_in, v_in, a_in)


def check_states(fm: FileModel, model: str, t: R, angle: R, q_in: R, v_in: R, a_in: R) -> FileCheck:
    """The exact check of `fm` at input states (q_in, v_in, a_in), each (n, inputs), in
    order along a motion (t, and the first input's spec angle `angle`, for the record)."""
    t0 = time.perf_counter()
    closed = fm.closure.close(q_in, v_in, a_in)
    lin, ang, dlin, dang = fm.momentum(closed.q, closed.v, closed.vdot)
    torque = fm.input_torques(closed.q, closed.v, closed.vdot, closed.input_map)
    return FileCheck(
        model=model,
        t=t,
        angle=angle,
        closed=closed,
        momentum=lin,
        angular_momentum=ang,
        force=dlin,
        moment=dang,
        input_torque=torque,
        assembly_residual=fm.closure.assembly_residual(),
        size=fm.closure.size,
        seconds=time.perf_counter() - t0,
    )
