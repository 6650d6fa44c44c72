"""Loop closure from the file: every joint state of an emitted model, solved from its own
numbers given the input joints' motion.

The constraints are read from the SDFormat text (pydrake 1.51 parses them into the plant
but does not expose their specifications to Python): each `drake:ball_constraint` (a point
P of body A coincides with a point Q of body B) and each `drake:mimic` gear coupling
between single-dof joints (q_follower = k q_leader + offset). Their residuals

    g(q) = [p_WP(q) - p_WQ(q), ..., q_f - k q_l - offset, ...] = 0

are solved for the joint positions that are not inputs by Newton's method (least squares
steps, so the identically zero out-of-plane rows of a planar model do no harm), by
continuation along the motion from q = 0, the assembled configuration of the emitted
models, with a second-order predictor from the previous sample's velocity and
acceleration. Velocities and accelerations follow from the constraint Jacobian
J = dg/dq (`CalcJacobianTranslationalVelocity`, rows e_f - k e_l for a mimic) and the
bias accelerations (`CalcBiasTranslationalAcceleration`):

    J_dep v_dep = -J_in v_in,        J_dep vdot_dep = -(J_in vdot_in + b(q, v)).

Also the map N = dq/dq_in (columns: the velocities for a unit rate of each input), which
projects the tree's inverse dynamics onto the inputs.

Every joint of the model must be revolute, prismatic or fixed (qdot = v).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

R = NDArray[np.float64]
DRAKE_NS = "{http://drake.mit.edu}"
MAX_NEWTON = 30
# Newton stops at this residual relative to the model's size (round-off of the gaps);
# a sample whose residual stays above ACCEPT x size does not assemble.
CONVERGED = 1e-15
ACCEPT = 1e-9
# Rank test of J_dep: a singular value below this fraction of the largest is zero.
RANK_RTOL = 1e-10


class ClosureError(ValueError):
    """The model does not close at a sample (no assembly, or a singular configuration)."""


@dataclass(frozen=True)
class BallSpec:
    body_a: str
    p_ap: tuple[float, float, float]
    body_b: str
    p_bq: tuple[float, float, float]


@dataclass(frozen=True)
class MimicSpec:
    joint: str  # follower
    leader: str
    multiplier: float
    offset: float


def _vec3(text: str | None, where: str) -> tuple[float, float, float]:
    parts = (text or "").split()
    if len(parts) != 3:
        raise ValueError(f"{where}: expected three numbers, got {text!r}")
    x, y, z = (float(p) for p in parts)
    return (x, y, z)


def read_constraints(sdf_text: str) -> tuple[tuple[BallSpec, ...], tuple[MimicSpec, ...]]:
    """The ball constraints and mimic couplings of the SDFormat text, in file order."""
    root = ET.fromstring(sdf_text)
    balls = []
    for el in root.iter(f"{DRAKE_NS}ball_constraint"):

        def child(tag: str, el: ET.Element = el) -> str:
            c = el.find(f"{DRAKE_NS}ball_constraint_{tag}")
            if c is None or c.text is None:
                raise ValueError(f"drake:ball_constraint without drake:ball_constraint_{tag}")
            return c.text.strip()

        balls.append(
            BallSpec(
                child("body_A"),
                _vec3(child("p_AP"), "drake:ball_constraint_p_AP"),
                child("body_B"),
                _vec3(child("p_BQ"), "drake:ball_constraint_p_BQ"),
            )
        )
    mimics = []
    for joint in root.iter("joint"):
        for el in joint.findall(f"{DRAKE_NS}mimic"):
            mimics.append(
                MimicSpec(
                    joint.get("name", ""),
                    el.get("joint", ""),
                    float(el.get("multiplier", "1")),
                    float(el.get("offset", "0")),
                )
            )
    return tuple(balls), tuple(mimics)


@dataclass(frozen=True)
class ClosedMotion:
    """Joint states of the whole tree along a motion, closed from the file."""

    q: R  # (n, nq)
    v: R  # (n, nv)
    vdot: R  # (n, nv)
    input_map: R  # (n, nv, n_inputs): N = dq/dq_in
    residual: float  # max constraint residual after Newton (m; rad for couplings)
    iterations: int  # max Newton iterations at one sample
    conditioning: float  # min over samples of s_min / s_max of J_dep


class LoopClosure:
    """The constraint system of one model, with the input joints named by `inputs`."""

    def __init__(self, plant: Any, instance: Any, sdf_text: str, inputs: Sequence[str]):
        from pydrake.multibody.tree import JacobianWrtVariable

        self.plant = plant
        self.ctx = plant.CreateDefaultContext()
        self._wrt = JacobianWrtVariable.kV
        self.nq = plant.num_positions()
        if self.nq != plant.num_velocities():
            raise ValueError("every joint must be revolute, prismatic or fixed (qdot = v)")
        for index in plant.GetJointIndices():
            j = plant.get_joint(index)
            if j.num_positions() not in (0, 1) or j.num_positions() != j.num_velocities():
                raise ValueError(f"joint {j.name()}: only single-dof and fixed joints")
        self.input_names = tuple(inputs)
        self.inputs = np.array(
            [self._coordinate(instance, n, "input joint") for n in inputs], dtype=int
        )
        if len(set(self.inputs.tolist())) != len(self.inputs):
            raise ValueError("the input joints must be distinct")
        self.dep = np.array([i for i in range(self.nq) if i not in set(self.inputs)], dtype=int)
        balls, mimics = read_constraints(sdf_text)
        world = plant.world_frame()
        self.world = world
        self.balls = [
            (
                plant.GetBodyByName(b.body_a, instance).body_frame(),
                np.array(b.p_ap, dtype=float).reshape(3, 1),
                plant.GetBodyByName(b.body_b, instance).body_frame(),
                np.array(b.p_bq, dtype=float).reshape(3, 1),
            )
            for b in balls
        ]
        self.mimics = [
            (
                self._coordinate(instance, m.joint, "mimic joint"),
                self._coordinate(instance, m.leader, "mimic leader"),
                m.multiplier,
                m.offset,
            )
            for m in mimics
        ]
        self.rows = 3 * len(self.balls) + len(self.mimics)
        self.size = self._size()

    def _coordinate(self, instance: Any, name: str, what: str) -> int:
        joint = self.plant.GetJointByName(name, instance)
        if joint.num_positions() != 1:
            raise ValueError(f"{what} {name} must have one coordinate")
        return int(joint.position_start())

    def _size(self) -> float:
        """The model's length scale: the largest distance of a constraint point from the
        world origin at q = 0 (at least 1 mm)."""
        self.plant.SetPositions(self.ctx, np.zeros(self.nq))
        size = 1e-3
        for fa, pa, fb, pb in self.balls:
            for f, p in ((fa, pa), (fb, pb)):
                w = self.plant.CalcPointsPositions(self.ctx, f, p, self.world)
                size = max(size, float(np.linalg.norm(w)))
        return size

    # ---- residuals and derivatives at one configuration ------------------------------
    def residual_jacobian(self, q: R) -> tuple[R, R]:
        plant, ctx, world = self.plant, self.ctx, self.world
        plant.SetPositions(ctx, q)
        r = np.zeros(self.rows)
        jac = np.zeros((self.rows, self.nq))
        for i, (fa, pa, fb, pb) in enumerate(self.balls):
            wa = plant.CalcPointsPositions(ctx, fa, pa, world)[:, 0]
            wb = plant.CalcPointsPositions(ctx, fb, pb, world)[:, 0]
            ja = plant.CalcJacobianTranslationalVelocity(ctx, self._wrt, fa, pa, world, world)
            jb = plant.CalcJacobianTranslationalVelocity(ctx, self._wrt, fb, pb, world, world)
            r[3 * i : 3 * i + 3] = wa - wb
            jac[3 * i : 3 * i + 3] = ja - jb
        k0 = 3 * len(self.balls)
        for i, (f, lead, k, off) in enumerate(self.mimics):
            r[k0 + i] = q[f] - k * q[lead] - off
            jac[k0 + i, f] += 1.0
            jac[k0 + i, lead] -= k
        return r, jac

    def bias(self, q: R, v: R) -> R:
        """d/dt(J) v: the constraint rows' acceleration at vdot = 0."""
        plant, ctx, world = self.plant, self.ctx, self.world
        plant.SetPositions(ctx, q)
        plant.SetVelocities(ctx, v)
        b = np.zeros(self.rows)
        for i, (fa, pa, fb, pb) in enumerate(self.balls):
            ba = plant.CalcBiasTranslationalAcceleration(ctx, self._wrt, fa, pa, world, world)
            bb = plant.CalcBiasTranslationalAcceleration(ctx, self._wrt, fb, pb, world, world)
            b[3 * i : 3 * i + 3] = (ba - bb)[:, 0]
        return b

    def newton(self, q_guess: R) -> tuple[R, R, float, int]:
        """Close the loops from `q_guess` with the inputs held: (q, J at q, residual,
        iterations). Raises ClosureError if it does not converge."""
        q = np.array(q_guess, dtype=float)
        tol = CONVERGED * self.size * max(1.0, math.sqrt(self.rows))
        best = math.inf
        for it in range(MAX_NEWTON + 1):
            r, jac = self.residual_jacobian(q)
            res = float(np.max(np.abs(r))) if self.rows else 0.0
            if res <= tol or (it > 0 and res >= best and res <= ACCEPT * self.size):
                return q, jac, res, it
            if not math.isfinite(res) or it == MAX_NEWTON:
                break
            best = min(best, res)
            step = np.linalg.lstsq(jac[:, self.dep], -r, rcond=None)[0]
            q[self.dep] += step
        raise ClosureError(
            f"the loops do not close (residual {res:.3g} after {MAX_NEWTON} Newton steps)"
        )

    def _solve_dep(self, jac: R) -> tuple[R, float]:
        """Pseudo-inverse of J_dep and its conditioning s_min / s_max; ClosureError when
        J_dep loses rank (a singular configuration: the inputs do not fix the motion)."""
        jd = jac[:, self.dep]
        if jd.shape[1] == 0:
            return np.zeros((0, self.rows)), 1.0
        u, s, vt = np.linalg.svd(jd, full_matrices=False)
        smax = float(s[0]) if s.size else 0.0
        if s.size < jd.shape[1] or smax == 0.0 or s[-1] <= RANK_RTOL * smax:
            raise ClosureError("singular configuration: the inputs do not determine the motion")
        return (vt.T / s) @ u.T, float(s[-1] / smax)

    def state(self, q_guess: R, q_in: R, v_in: R, a_in: R) -> tuple[R, R, R, R, float, int, float]:
        """(q, v, vdot, N, residual, iterations, conditioning) at the input state."""
        q0 = np.array(q_guess, dtype=float)
        q0[self.inputs] = q_in
        q, jac, res, its = self.newton(q0)
        pinv, cond = self._solve_dep(jac)
        n_in = len(self.inputs)
        nmap = np.zeros((self.nq, n_in))
        nmap[self.inputs, np.arange(n_in)] = 1.0
        nmap[self.dep] = -pinv @ (jac[:, self.inputs])
        v = nmap @ v_in
        vdot = nmap @ a_in
        vdot[self.dep] -= pinv @ self.bias(q, v)
        return q, v, vdot, nmap, res, its, cond

    def close(self, q_in: R, v_in: R, a_in: R, start: R | None = None) -> ClosedMotion:
        """Joint states along the input samples (n, n_inputs), by continuation from
        `start` (default q = 0, the assembled configuration); consecutive samples are
        taken as time samples for the predictor only when `a_in` makes them smooth."""
        n = q_in.shape[0]
        q = np.zeros((n, self.nq))
        v = np.zeros((n, self.nq))
        vd = np.zeros((n, self.nq))
        nmap = np.zeros((n, self.nq, len(self.inputs)))
        res_max, its_max, cond_min = 0.0, 0, math.inf
        guess = self.walk(np.zeros(self.nq) if start is None else start, q_in[0])
        for k in range(n):
            if k > 0:
                dq_in = q_in[k] - q_in[k - 1]
                guess = q[k - 1] + nmap[k - 1] @ dq_in
                if np.any(v_in[k - 1] != 0):
                    dt = _time_step(dq_in, v_in[k - 1])
                    if dt is not None:
                        guess = q[k - 1] + v[k - 1] * dt + 0.5 * vd[k - 1] * dt * dt
            qk, vk, ak, nk, res, its, cond = self.state(guess, q_in[k], v_in[k], a_in[k])
            q[k], v[k], vd[k], nmap[k] = qk, vk, ak, nk
            res_max, its_max, cond_min = max(res_max, res), max(its_max, its), min(cond_min, cond)
        return ClosedMotion(q, v, vd, nmap, res_max, its_max, cond_min)

    def walk(self, q_start: R, q_in_target: R, max_step: float = 0.1) -> R:
        """Continue the closed configuration `q_start` (inputs as in it) to the inputs
        `q_in_target` in steps of at most `max_step` (rad or m) along a straight line in
        input space, tangent predictor and Newton at each step."""
        q = np.array(q_start, dtype=float)
        q, jac, _, _ = self.newton(q)
        delta = np.asarray(q_in_target, dtype=float) - q[self.inputs]
        steps = max(1, int(math.ceil(float(np.max(np.abs(delta), initial=0.0)) / max_step)))
        for _ in range(steps):
            pinv, _ = self._solve_dep(jac)
            dq = delta / steps
            guess = q.copy()
            guess[self.inputs] += dq
            guess[self.dep] -= pinv @ (jac[:, self.inputs] @ dq)
            q, jac, _, _ = self.newton(guess)
        return q

    def assembly_residual(self) -> float:
        """max |g(0)|: how far q = 0 (the emitted assembled configuration) is from closing."""
        r, _ = self.residual_jacobian(np.zeros(self.nq))
        return float(np.max(np.abs(r))) if self.rows else 0.0


def _time_step(dq_in: R, v_in: R) -> float | None:
    """The time between two samples whose inputs moved by dq_in at rate v_in, if the
    inputs agree on it (a drive sampled in time); None otherwise."""
    moving = np.abs(v_in) > 0
    dts = dq_in[moving] / v_in[moving]
    if dts.size == 0 or not np.all(np.isfinite(dts)):
        return None
    dt = float(dts[0])
    if dt <= 0 or np.max(np.abs(dts - dt)) > 1e-9 * dt:
        return None
    return dt
