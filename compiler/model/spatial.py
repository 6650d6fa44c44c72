"""Spatial symbolic back end: the dynamics of a `MultibodySystem` tree in q and q-dot.

From the tree (reference poses, joint origins and axes) this builds, in sympy, each body's
pose and Jacobians, and from them the linear and angular momentum of the whole system, the
mass matrix M(q), the bias v(q, q') and gravity g(q) terms of
`M(q) q'' + v(q, q') + g(q) = u`, the coupling matrix C of the gears
(q_moving = C q_independent + c0) and the reduced M' = C^T M C, v' = C^T v, g' = C^T g.
Chosen inertial fields (a body's mass, centre-of-mass coordinates, inertia entries) are
sympy symbols, the design unknowns; every other number is the system's.

Method (for speed, no blind `simplify`): every quantity is a polynomial in cos q_i, sin q_i
(revolute), q_i (prismatic), the velocities and the design symbols, so it is computed as
one (`compiler.symbolic.trigpoly`: float coefficients, expanded, sin^2 -> 1 - cos^2 on the
fly, a canonical form in which sin^2 + cos^2 = 1 cancels by construction). Joint k's column
of body B's Jacobians is expressed in B's own frame, through the relative transforms
between joint k and B only, so a revolute joint nearer the root never enters what it cannot
change; then M = sum_B m_B Jv_B^T Jv_B + Jw_B^T I_B Jw_B. Coefficients below `CHOP` times
an entry's largest (round-off of the float geometry) are dropped when an entry becomes a
sympy expression, and reference rotations are cleaned (entries within 1e-15 of 0 or +-1
made exact), so cos(pi/2) = 6e-17 leaves no spurious terms.

Frames and signs follow `compiler.ir.multibody`: the gravity term g(q) is dV/dq (Drake's
`CalcGravityGeneralizedForces` returns -g); the angular momentum is about a world point.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import sympy as sp
from numpy.typing import NDArray

from compiler.ir.mechanism import IRError
from compiler.ir.multibody import WORLD, MbJoint, MultibodySystem, RigidBody
from compiler.symbolic.trigpoly import (
    Matrix,
    Ring,
    TrigPoly,
    Vector,
    add,
    cross,
    dot,
    matmul,
    matvec,
    scale,
    sub,
    transpose,
)

CHOP = 1e-13  # relative size of a coefficient taken as round-off
_INERTIA = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
FIELDS = ("mass", "com.x", "com.y", "com.z", *(f"inertia.{n}" for n in _INERTIA))


def parameter_paths(system: MultibodySystem) -> tuple[str, ...]:
    """Every field that can become a symbol: `<body>.<field>`, field in FIELDS."""
    return tuple(f"{b.name}.{f}" for b in system.bodies for f in FIELDS)


def _field(body: RigidBody, name: str) -> float:
    if name == "mass":
        return body.mass
    if name.startswith("com."):
        return body.com["xyz".index(name[-1])]
    return float(getattr(body.inertia, name.split(".")[1]))


def _clean(x: float) -> float:
    """Exact 0 and +-1 where the float is within 1e-15 of them (cos(pi/2) = 6e-17)."""
    for k in (0.0, 1.0, -1.0):
        if abs(x - k) < 1e-15:
            return k
    return float(x)


@dataclass(frozen=True)
class _Step:
    """Child pose in its parent's frame: R_PC(q), p_PC(q) (p: child origin)."""

    rotation: Matrix
    position: Vector


@dataclass
class SpatialModel:
    system: MultibodySystem
    q: tuple[sp.Symbol, ...]  # one per moving joint, `system.moving_joints` order
    qd: tuple[sp.Symbol, ...]
    params: dict[str, sp.Symbol]  # field path -> symbol
    ring: Ring
    _index: dict[str, int]  # generator of each design symbol, cos q / q, qd
    _steps: dict[str, _Step] = field(default_factory=dict, repr=False)

    # ---- numbers ----------------------------------------------------------------------
    def const(self, x: float) -> TrigPoly:
        return self.ring.const(_clean(x))

    def vector(self, a: Iterable[float]) -> Vector:
        return [self.const(float(v)) for v in a]

    def matrix(self, a: NDArray[np.float64]) -> Matrix:
        return [[self.const(float(v)) for v in row] for row in a]

    def identity(self) -> Matrix:
        return self.matrix(np.eye(3))

    def value(self, body: RigidBody, name: str) -> TrigPoly:
        path = f"{body.name}.{name}"
        if path in self.params:
            return self.ring.gen(self._index[path])
        return self.const(_field(body, name))

    def mass(self, body: RigidBody) -> TrigPoly:
        return self.value(body, "mass")

    def com(self, body: RigidBody) -> Vector:
        return [self.value(body, f"com.{c}") for c in "xyz"]

    def inertia(self, body: RigidBody) -> Matrix:
        v = {n: self.value(body, f"inertia.{n}") for n in _INERTIA}
        return [
            [v["ixx"], v["ixy"], v["ixz"]],
            [v["ixy"], v["iyy"], v["iyz"]],
            [v["ixz"], v["iyz"], v["izz"]],
        ]

    # ---- kinematics -------------------------------------------------------------------
    def _rotation(self, axis: NDArray[np.float64], j: MbJoint) -> Matrix:
        """Rodrigues, R = I + sin q K + (1 - cos q) K^2, K = [axis]x."""
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        k2 = k @ k
        c = self.ring.gen(self._index[f"cos:{j.name}"])
        s = self.ring.gen(self._index[f"sin:{j.name}"])
        one_c = 1.0 - c
        return [
            [
                self.const(float(np.eye(3)[r, col]))
                + s * _clean(k[r, col])
                + one_c * _clean(k2[r, col])
                for col in range(3)
            ]
            for r in range(3)
        ]

    def step(self, body: str) -> _Step:
        """The child's pose in its parent's frame as a function of its joint coordinate."""
        if body in self._steps:
            return self._steps[body]
        j = self.system.parent_joint(body)
        b = self.system.body(body)
        R_B0, p_B0 = b.pose.rotation(), np.array(b.pose.position)
        if j.parent == WORLD:
            R_P0, p_P0 = np.eye(3), np.zeros(3)
        else:
            pp = self.system.body(j.parent).pose
            R_P0, p_P0 = pp.rotation(), np.array(pp.position)
        o, a = np.array(j.origin), np.array(j.axis)
        rel = self.matrix(R_P0.T @ R_B0)
        p_pj = self.vector(R_P0.T @ (p_B0 + R_B0 @ o - p_P0))
        if j.kind == "revolute":
            R = matmul(rel, self._rotation(a, j))
            p = sub(p_pj, matvec(R, self.vector(o)))
        elif j.kind == "prismatic":
            R = rel
            q = self.ring.gen(self._index[f"q:{j.name}"])
            p = add(sub(p_pj, matvec(rel, self.vector(o))), scale(matvec(rel, self.vector(a)), q))
        else:
            R, p = rel, sub(p_pj, matvec(rel, self.vector(o)))
        self._steps[body] = _Step(R, p)
        return self._steps[body]

    @cached_property
    def world_poses(self) -> dict[str, tuple[Matrix, Vector]]:
        """Body name -> (R_WB, p_WB): rotation and frame origin in the world."""
        out: dict[str, tuple[Matrix, Vector]] = {}
        for b in self.system.bodies:
            j = self.system.parent_joint(b.name)
            s = self.step(b.name)
            if j.parent == WORLD:
                out[b.name] = (s.rotation, s.position)
                continue
            R, p = out[j.parent] if j.parent in out else self._world_of(j.parent)
            out[b.name] = (matmul(R, s.rotation), add(p, matvec(R, s.position)))
        return out

    def _world_of(self, body: str) -> tuple[Matrix, Vector]:
        R, p = self.identity(), self.vector((0.0, 0.0, 0.0))
        for j in self.system.ancestors(body):
            s = self.step(j.child)
            p = add(p, matvec(R, s.position))
            R = matmul(R, s.rotation)
        return R, p

    def body_jacobians(self, body: str) -> tuple[list[Vector], list[Vector]]:
        """(Jv, Jw) as columns (one 3-vector per moving joint, zero for non-ancestors) in
        the body's frame: velocity of its centre of mass and angular velocity per unit rate."""
        b = self.system.body(body)
        names = [j.name for j in self.system.moving_joints]
        zero = self.vector((0.0, 0.0, 0.0))
        Jv, Jw = [zero] * len(names), [zero] * len(names)
        c = self.com(b)
        R, p = self.identity(), zero  # X_{B <- C}: the current ancestor's child C in B
        for j in reversed(self.system.ancestors(body)):
            if j.dof:
                k = names.index(j.name)
                u = matvec(R, self.vector(j.axis))
                if j.kind == "revolute":
                    r = add(matvec(R, self.vector(j.origin)), p)
                    Jv[k] = cross(u, sub(c, r))
                    Jw[k] = u
                else:
                    Jv[k] = u
            s = self.step(j.child)  # X_{P <- C}; X_{B <- P} = X_{B <- C} X_{P <- C}^-1
            Rt = transpose(s.rotation)
            R_new = matmul(R, Rt)
            p = sub(p, matvec(R_new, s.position))
            R = R_new
        return Jv, Jw

    @cached_property
    def jacobians(self) -> dict[str, tuple[list[Vector], list[Vector]]]:
        return {b.name: self.body_jacobians(b.name) for b in self.system.bodies}

    def to_sympy(self, rows: list[list[TrigPoly]]) -> sp.Matrix:
        return sp.Matrix([[x.to_expr(CHOP) for x in row] for row in rows])

    # ---- dynamics ---------------------------------------------------------------------
    @cached_property
    def mass_matrix_poly(self) -> list[list[TrigPoly]]:
        n = len(self.q)
        M = [[self.const(0.0) for _ in range(n)] for _ in range(n)]
        for b in self.system.bodies:
            Jv, Jw = self.jacobians[b.name]
            live = [k for k in range(n) if any(x.terms for x in Jv[k] + Jw[k])]
            if not live:
                continue
            m, inertia = self.mass(b), self.inertia(b)
            IJw = {k: matvec(inertia, Jw[k]) for k in live}
            for r in live:
                for c in live:
                    if c >= r:
                        M[r][c] = M[r][c] + m * dot(Jv[r], Jv[c]) + dot(Jw[r], IJw[c])
        for r in range(n):
            for c in range(r):
                M[r][c] = M[c][r]
        return M

    @cached_property
    def mass_matrix(self) -> sp.Matrix:
        return self.to_sympy(self.mass_matrix_poly)

    @cached_property
    def gravity_poly(self) -> list[TrigPoly]:
        """g(q) = dV/dq = -sum_B m_B Jv_B^T (R_WB^T gravity)."""
        g_w = self.vector(self.system.gravity)
        g = [self.const(0.0) for _ in self.q]
        for b in self.system.bodies:
            Jv, _ = self.jacobians[b.name]
            live = [k for k in range(len(self.q)) if any(x.terms for x in Jv[k])]
            if not live:
                continue
            g_b = matvec(transpose(self.world_poses[b.name][0]), g_w)
            m = self.mass(b)
            for k in live:
                g[k] = g[k] - m * dot(Jv[k], g_b)
        return g

    @cached_property
    def gravity(self) -> sp.Matrix:
        """g(q), the gravity term of M q'' + v + g = u (Drake's gravity forces are -g)."""
        return self.to_sympy([[x] for x in self.gravity_poly])

    def diff_q(self, e: TrigPoly, k: int) -> TrigPoly:
        """d e / d q_k: cos' = -sin, sin' = cos for a revolute coordinate."""
        j = self.system.moving_joints[k]
        if j.kind != "revolute":
            return e.partial(self._index[f"q:{j.name}"])
        ci, si = self._index[f"cos:{j.name}"], self._index[f"sin:{j.name}"]
        return e.partial(si) * self.ring.gen(ci) - e.partial(ci) * self.ring.gen(si)

    @cached_property
    def bias_poly(self) -> list[TrigPoly]:
        """v(q, qd) = Mdot qd - 1/2 d(qd^T M qd)/dq: Coriolis and centripetal terms."""
        n = len(self.q)
        M = self.mass_matrix_poly
        qd = [self.ring.gen(self._index[f"qd:{k}"]) for k in range(n)]
        dM = [[[self.diff_q(M[r][c], k) for c in range(n)] for r in range(n)] for k in range(n)]
        v = []
        for i in range(n):
            vi = self.const(0.0)
            for j in range(n):
                for k in range(n):
                    coeff = dM[k][i][j] - 0.5 * dM[i][j][k]
                    if coeff.terms:
                        vi = vi + coeff * qd[j] * qd[k]
            v.append(vi)
        return v

    @cached_property
    def bias(self) -> sp.Matrix:
        """v(q, qd) of M q'' + v + g = u (Drake's `CalcBiasTerm`)."""
        return self.to_sympy([[x] for x in self.bias_poly])

    def _rate(self, cols: list[Vector]) -> Vector:
        out = self.vector((0.0, 0.0, 0.0))
        for k, col in enumerate(cols):
            if any(x.terms for x in col):
                out = add(out, scale(col, self.ring.gen(self._index[f"qd:{k}"])))
        return out

    def com_velocity(self, body: str) -> Vector:
        """World velocity of the body's centre of mass (polynomial in q and qd)."""
        return matvec(self.world_poses[body][0], self._rate(self.jacobians[body][0]))

    def linear_momentum(self) -> sp.Matrix:
        total = self.vector((0.0, 0.0, 0.0))
        for b in self.system.bodies:
            total = add(total, scale(self.com_velocity(b.name), self.mass(b)))
        return self.to_sympy([[x] for x in total])

    def angular_momentum(self, about: Iterable[float] = (0.0, 0.0, 0.0)) -> sp.Matrix:
        """About the world point `about`, world components."""
        point = self.vector(about)
        h = self.vector((0.0, 0.0, 0.0))
        for b in self.system.bodies:
            R_wb, p_wb = self.world_poses[b.name]
            r = sub(add(p_wb, matvec(R_wb, self.com(b))), point)
            h = add(h, cross(scale(r, self.mass(b)), self.com_velocity(b.name)))
            w_b = self._rate(self.jacobians[b.name][1])
            h = add(h, matvec(R_wb, matvec(self.inertia(b), w_b)))
        return self.to_sympy([[x] for x in h])

    # ---- couplings --------------------------------------------------------------------
    @cached_property
    def coupling(self) -> tuple[sp.Matrix, sp.Matrix]:
        """(C, c0): q_moving = C q_independent + c0."""
        C, c0 = self.system.coupling_matrix()
        return sp.Matrix(C.tolist()).applyfunc(_exact), sp.Matrix(c0.tolist()).applyfunc(_exact)

    @cached_property
    def independent(self) -> tuple[sp.Symbol, ...]:
        names = [j.name for j in self.system.moving_joints]
        return tuple(self.q[names.index(j.name)] for j in self.system.independent_joints)

    def substitute_couplings(self, e: sp.Matrix) -> sp.Matrix:
        """`e` with every coordinate replaced by its row of C q_independent + c0."""
        C, c0 = self.coupling
        full = C * sp.Matrix(self.independent) + c0
        return e.xreplace(dict(zip(self.q, full, strict=True)))

    @cached_property
    def reduced_mass_matrix(self) -> sp.Matrix:
        """M' = C^T M(C q_independent + c0) C, in the independent coordinates."""
        C, _ = self.coupling
        return C.T * self.substitute_couplings(self.mass_matrix) * C

    @cached_property
    def reduced_bias(self) -> sp.Matrix:
        """v' = C^T v(C q_i + c0, C qd_i) (C is constant, so C' = 0), in the independent
        coordinates and their rates (`independent`, `independent_rates`)."""
        C, _ = self.coupling
        rates = C * sp.Matrix(self.independent_rates)
        v = self.substitute_couplings(self.bias).xreplace(dict(zip(self.qd, rates, strict=True)))
        return C.T * v

    @cached_property
    def reduced_gravity(self) -> sp.Matrix:
        """g' = C^T g(C q_i + c0)."""
        C, _ = self.coupling
        return C.T * self.substitute_couplings(self.gravity)

    @cached_property
    def independent_rates(self) -> tuple[sp.Symbol, ...]:
        names = [j.name for j in self.system.moving_joints]
        return tuple(self.qd[names.index(j.name)] for j in self.system.independent_joints)


def _exact(x: float) -> sp.Expr:
    return sp.Integer(int(x)) if x == int(x) else sp.Float(x)


def spatial_model(
    system: MultibodySystem, unknowns: Mapping[str, sp.Symbol] | Iterable[str] = ()
) -> SpatialModel:
    """The symbolic model of `system`; `unknowns` are field paths (`parameter_paths`)
    that become symbols: a mapping path -> symbol, or paths (symbols named after them)."""
    system.verify()
    known = set(parameter_paths(system))
    params = (
        dict(unknowns)
        if isinstance(unknowns, Mapping)
        else {p: sp.Symbol(p.replace(".", "_"), real=True) for p in unknowns}
    )
    for path in params:
        if path not in known:
            raise IRError(f"{system.name}: no parameter {path!r} (see parameter_paths)")
    moving = system.moving_joints
    n = len(moving)
    q = tuple(sp.symbols(f"q1:{n + 1}", real=True)) if n else ()
    qd = tuple(sp.symbols(f"qd1:{n + 1}", real=True)) if n else ()
    gens: list[sp.Expr] = []
    pairs: list[tuple[int, int]] = []
    index: dict[str, int] = {}
    for qi, j in zip(q, moving, strict=True):
        if j.kind == "revolute":
            index[f"cos:{j.name}"], index[f"sin:{j.name}"] = len(gens), len(gens) + 1
            pairs.append((len(gens), len(gens) + 1))
            gens += [sp.cos(qi), sp.sin(qi)]
        else:
            index[f"q:{j.name}"] = len(gens)
            gens.append(qi)
    for path, sym in params.items():
        index[path] = len(gens)
        gens.append(sym)
    for k, qdi in enumerate(qd):
        index[f"qd:{k}"] = len(gens)
        gens.append(qdi)
    ring = Ring(tuple(gens), tuple(pairs))
    return SpatialModel(system, q, qd, params, ring, index)
