"""The compiler's states on an emitted SDFormat model: shaking force and moment, from Drake.

`balance verify` closes every joint state from the file itself (compiler.verify.closure,
compiler.verify.file_check); this module is the other direction, kept for the tests and
the benchmarks: the model is loaded into a MultibodyPlant and set, for each sampled crank
position, to the joint positions and velocities the kinematics engine solves (the tree
coordinates of `compiler.passes.structure.joint_states`). The shaking force and moment are
the time derivative of the total momentum `CalcSpatialMomentumInWorldAboutPoint(context,
origin)`; the plant is converted with `ToAutoDiffXd()` and seeded with (qdot, vdot), so the
derivative along the motion comes out directly and exactly (to round-off).

The input torque comes from Drake too: the inverse dynamics of the spanning tree
(`CalcInverseDynamics`, M(q) vdot + C(q, v) v, no gravity or external force) at the same
states, projected onto the motion: the tree velocities per unit input rate, N = v / w_in,
span the null space of the loop-closure Jacobian, so the constraint forces of the cut
joints do no work along N and the input torque is N . tau (virtual work). It is compared
with the kinematics engine's Lagrangian torque (eq. 58), which never sees Drake.

Everything Drake sees comes from the SDFormat text (masses, centres of mass, inertias,
poses), so this checks the emitted artifact, not the IR. The kinematics engine's own
`inertial(...)` is an independent evaluation; the check reports how far the two differ.

pydrake is imported lazily: importing this module costs nothing until a check runs.
"""

from __future__ import annotations

import importlib
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.emit.sdf import render_sdf
from compiler.ir.mechanism import Mechanism
from compiler.kinematics import drive, solve
from compiler.model.dynamics import inertial
from compiler.model.momentum import gross_momentum
from compiler.passes.structure import joint_states
from compiler.verify.file_check import load_plant

R = NDArray[np.float64]

_IMPORT_SECONDS: list[float] = []


def import_pydrake() -> float:
    """Import pydrake once; return how long that first import took (s)."""
    if not _IMPORT_SECONDS:
        t0 = time.perf_counter()
        import pydrake.all  # noqa: F401

        _IMPORT_SECONDS.append(time.perf_counter() - t0)
    return _IMPORT_SECONDS[0]


@dataclass(frozen=True)
class MomentumCheck:
    """Shaking force (x, y) and moment about the world origin over one crank turn."""

    model: str
    theta: R  # crank angle samples (rad)
    force: R  # (n, 2): dL/dt, the force the frame applies to the mechanism
    moment: R  # (n,): dH/dt about the world origin
    peak_force: float
    rms_force: float
    peak_moment: float
    rms_moment: float
    # Cross-checks against the kinematics engine (absolute, SI units)
    force_difference: float  # max |f_drake - f_kinematics|
    moment_difference: float
    momentum_difference: float  # max |L_drake - L_kinematics| (linear, kg m/s)
    angular_momentum_difference: float  # max |H_drake - H_kinematics| (kg m^2/s)
    # Gross momentum, max over samples of sum |m v| (and sum |m r x v| + |I w| about the
    # origin): the size of the terms that cancel in a balanced design, so the scale that
    # round-off in the differences above is relative to.
    momentum_scale: float
    angular_momentum_scale: float
    pose_difference: float  # max distance between Drake's and the engine's body points (m)
    loop_gap: float  # max distance between the two points of a ball constraint (m)
    input_torque: R  # (n,): Drake inverse dynamics projected onto the motion (N m)
    seconds: float  # wall time: parse, plant construction, evaluation (pydrake import excluded)

    def as_dict(self) -> dict[str, Any]:
        return {
            "model": self.model,
            "samples": int(self.theta.shape[0]),
            "peak_force": self.peak_force,
            "rms_force": self.rms_force,
            "peak_moment": self.peak_moment,
            "rms_moment": self.rms_moment,
            "force_difference": self.force_difference,
            "moment_difference": self.moment_difference,
            "momentum_difference": self.momentum_difference,
            "angular_momentum_difference": self.angular_momentum_difference,
            "momentum_scale": self.momentum_scale,
            "angular_momentum_scale": self.angular_momentum_scale,
            "pose_difference": self.pose_difference,
            "loop_gap": self.loop_gap,
            "peak_input_torque": float(np.max(np.abs(self.input_torque))),
            "seconds": self.seconds,
        }


def crank_samples(mech: Mechanism, samples: int) -> R:
    return drive.cycle(mech, samples)


def check_momentum(
    mech: Mechanism, sdf_text: str | None = None, samples: int = 360, model: str = ""
) -> MomentumCheck:
    """Exact shaking force and moment of the SDFormat model of `mech` (rendered if not
    given) over one crank turn of `samples` positions at the spec's constant speed."""
    import_pydrake()
    # Held as Any: the pydrake stubs type these array arguments wrongly.
    autodiff: Any = importlib.import_module("pydrake.autodiffutils")

    t0 = time.perf_counter()
    text = render_sdf(mech, model or mech.name) if sdf_text is None else sdf_text
    plant, instance = load_plant(text)
    plant_ad = plant.ToAutoDiffXd()
    ctx = plant.CreateDefaultContext()
    ctx_ad = plant_ad.CreateDefaultContext()

    theta = crank_samples(mech, samples)
    motion = solve(mech, theta)
    states = joint_states(mech, motion)
    nq, nv = plant.num_positions(), plant.num_velocities()
    q = np.zeros((samples, nq))
    v = np.zeros((samples, nv))
    vdot = np.zeros((samples, nv))
    for name, st in states.items():
        joint = plant.GetJointByName(name, instance)
        q[:, joint.position_start()] = st.q
        v[:, joint.velocity_start()] = st.v
        vdot[:, joint.velocity_start()] = st.vdot
    if nq != nv or len(states) != nv:
        raise ValueError("the model must have exactly one coordinate per tree joint")
    # Revolute and prismatic joints only, so qdot = v: seed q with v and v with vdot.
    origin = autodiff.InitializeAutoDiff(np.zeros(3), np.zeros((3, 1)))[:, 0]
    lin = np.zeros((samples, 3))
    ang = np.zeros((samples, 3))
    dlin = np.zeros((samples, 3))
    dang = np.zeros((samples, 3))
    for k in range(samples):
        plant_ad.SetPositions(ctx_ad, autodiff.InitializeAutoDiff(q[k], v[k][:, None])[:, 0])
        plant_ad.SetVelocities(ctx_ad, autodiff.InitializeAutoDiff(v[k], vdot[k][:, None])[:, 0])
        h = plant_ad.CalcSpatialMomentumInWorldAboutPoint(ctx_ad, origin)
        for arr, darr, vec in ((ang, dang, h.rotational()), (lin, dlin, h.translational())):
            arr[k] = autodiff.ExtractValue(vec)[:, 0]
            grad = autodiff.ExtractGradient(vec)
            darr[k] = grad[:, 0] if grad.shape[1] else 0.0

    pose_diff, loop_gap = _geometry_residuals(plant, instance, mech, motion, q, ctx)
    if len(mech.inputs) == 1:
        torque = _input_torque(plant, ctx, q, v, vdot, float(mech.input.speed))
    else:
        torque = _input_torques(plant, ctx, q, v, vdot, _partials(mech, plant, instance, theta))

    ref = inertial(mech, motion)
    lin_scale, ang_scale = gross_momentum(mech, motion)
    f = dlin[:, :2]
    m = dang[:, 2]
    f_abs = np.hypot(f[:, 0], f[:, 1])
    seconds = time.perf_counter() - t0
    return MomentumCheck(
        model=model or mech.name,
        theta=theta,
        force=f,
        moment=m,
        peak_force=float(np.max(f_abs)),
        rms_force=float(np.sqrt(np.mean(f_abs**2))),
        peak_moment=float(np.max(np.abs(m))),
        rms_moment=float(np.sqrt(np.mean(m**2))),
        force_difference=float(np.max(np.abs(f[:, 0] + 1j * f[:, 1] - ref.force))),
        moment_difference=float(np.max(np.abs(m - ref.moment))),
        momentum_difference=float(np.max(np.abs(lin[:, 0] + 1j * lin[:, 1] - ref.momentum))),
        angular_momentum_difference=float(np.max(np.abs(ang[:, 2] - ref.angular_momentum))),
        momentum_scale=lin_scale,
        angular_momentum_scale=ang_scale,
        pose_difference=pose_diff,
        loop_gap=loop_gap,
        input_torque=torque,
        seconds=seconds,
    )


def _input_torque(plant: Any, ctx: Any, q: R, v: R, vdot: R, speed: float) -> R:
    """N . tau_ID per sample, N = v / speed (see the module docstring)."""
    from pydrake.multibody.tree import MultibodyForces

    no_forces = MultibodyForces(plant)  # zero: no gravity, no applied forces
    out = np.zeros(q.shape[0])
    for k in range(q.shape[0]):
        plant.SetPositions(ctx, q[k])
        plant.SetVelocities(ctx, v[k])
        tau = plant.CalcInverseDynamics(ctx, vdot[k], no_forces)
        out[k] = float(np.dot(v[k], tau)) / speed
    return out


def _partials(mech: Mechanism, plant: Any, instance: Any, theta: R) -> list[R]:
    """Tree velocities with input k at unit speed and the others still, per input: the
    columns of the map from input speeds to tree velocities (the velocity is linear in
    them), from the kinematics engine."""
    out = []
    m = len(mech.inputs)
    for k in range(m):
        unit = np.zeros(m)
        unit[k] = 1.0
        states = joint_states(mech, solve(mech, theta, omega=unit))
        nk = np.zeros((theta.shape[0], plant.num_velocities()))
        for name, st in states.items():
            nk[:, plant.GetJointByName(name, instance).velocity_start()] = st.v
        out.append(nk)
    return out


def _input_torques(plant: Any, ctx: Any, q: R, v: R, vdot: R, partials: list[R]) -> R:
    """N_k . tau_ID per sample and input, shape (n, m): virtual power with the partial
    velocities N_k (several inputs; the module docstring's N = v / speed for one)."""
    from pydrake.multibody.tree import MultibodyForces

    no_forces = MultibodyForces(plant)
    out = np.zeros((q.shape[0], len(partials)))
    for k in range(q.shape[0]):
        plant.SetPositions(ctx, q[k])
        plant.SetVelocities(ctx, v[k])
        tau = plant.CalcInverseDynamics(ctx, vdot[k], no_forces)
        for i, nk in enumerate(partials):
            out[k, i] = float(np.dot(nk[k], tau))
    return out


def _geometry_residuals(
    plant: Any, instance: Any, mech: Mechanism, motion: Any, q: R, ctx: Any
) -> tuple[float, float]:
    """Max distance between Drake's and the engine's world positions of every body point,
    and the max gap of the ball constraints, over the samples."""
    world = plant.world_frame()
    pose_diff = 0.0
    gap = 0.0
    bodies = [(b, plant.GetBodyByName(b.name, instance).body_frame()) for b in mech.moving_bodies]
    cuts = [mech.joint(n) for n in mech.cut_joints]
    cut_frames = [
        (
            plant.GetBodyByName(j.body_a, instance).body_frame(),
            mech.body(j.body_a).point(j.point_a),
            plant.GetBodyByName(j.body_b, instance).body_frame(),
            mech.body(j.body_b).point(j.point_b),
        )
        for j in cuts
    ]
    for k in range(q.shape[0]):
        plant.SetPositions(ctx, q[k])
        for b, frame in bodies:
            pts = [p for _, p in b.points] or [b.com]
            p_b = np.array([[x for x, _ in pts], [y for _, y in pts], [0.0] * len(pts)])
            p_w = plant.CalcPointsPositions(ctx, frame, p_b, world)
            bm = motion[b.name]
            ref = bm.origin[k] + np.array([complex(x, y) for x, y in pts]) * np.exp(
                1j * bm.angle[k]
            )
            pose_diff = max(pose_diff, float(np.max(np.abs(p_w[0] + 1j * p_w[1] - ref))))
        for fa, pa, fb, pb in cut_frames:
            wa = plant.CalcPointsPositions(ctx, fa, np.array([[pa[0]], [pa[1]], [0.0]]), world)
            wb = plant.CalcPointsPositions(ctx, fb, np.array([[pb[0]], [pb[1]], [0.0]]), world)
            gap = max(gap, float(np.linalg.norm(wa - wb)))
    return pose_diff, gap
