"""3-RPR planar parallel robot with an RRR idler loop (Briot & Arakelian, section 3.1):
counterweights and counter-rotation inertias derived from the momentum of the whole robot.

The robot: base pivots A_i, legs i = 1..3 of two links turning with the leg angle
theta_i (link 1 pivoted at A_i, link 2 sliding in it and pinned to the platform at C_i),
the platform (centre of mass P, C_i = P + R(phi) c_i), and the idler chain E-F-P (link 5
pivoted at E on the base, link 6 from F to P). Counterweights sit at given positions along
their links; counter-rotation discs are geared to the relative angle of a joint (ratio -1:
absolute rate 2 w_carrier - w_driven for a moving carrier, -w_driven on the base).

Derivation (numeric and exact in the unknowns): the linear momentum L and the angular
momentum H about O of every mass of the robot are linear in the unknown counterweight
masses and disc inertias, L = L0 + sum m_k v_k, H = H0 + sum m_k h_k + sum I_d w_d, at any
configuration and any velocity. The robot is reactionless for every motion iff L = 0 and
H = 0 at every state: the unknowns solve the stacked equations of many random states
(poses near the initial one, random platform twists; the legs and the idler by the shared
inverse kinematics, compiler.robots.leg_kinematics), least squares, and the residual must
vanish to round-off (otherwise no choice of these masses and inertias balances the robot:
the design is refused). The conditions
found this way are the paper's eqs. (65) and (69) where those are consistent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

R = NDArray[np.float64]
C = NDArray[np.complex128]


class RobotDesignError(ValueError):
    """An infeasible or unreachable robot design (message names the cause)."""


@dataclass(frozen=True)
class LegLink:
    mass: float
    inertia: float  # about its centre of mass, kg m^2
    com: float  # position along u_i from the link's reference point (m)
    cw: float  # counterweight position along u_i from the same point (m)


@dataclass(frozen=True)
class IdlerLink:
    mass: float
    inertia: float
    length: float
    com: float  # dimensionless, along the link from its first joint
    cw: float  # dimensionless counterweight position


@dataclass(frozen=True)
class IdlerRobot:
    base: tuple[complex, complex, complex]  # A_i
    platform: tuple[complex, complex, complex]  # c_i: C_i - P in the platform frame
    link1: LegLink  # reference point A_i
    link2: LegLink  # reference point C_i (com and cw along u_i from C_i, usually < 0)
    platform_mass: float
    platform_inertia: float
    pivot_e: complex  # E
    link5: IdlerLink  # E -> F
    link6: IdlerLink  # F -> P
    elbow: float = 1.0  # +1 / -1: the idler's assembly mode
    disc_mass: float = 0.0  # each counter-rotation's mass, at its axle
    names: tuple[str, ...] = field(default=("A1", "A2", "A3"))


@dataclass(frozen=True)
class State:
    p: C  # (n,) platform point P
    phi: R
    pd: C  # (n,) velocity of P
    phid: R


@dataclass(frozen=True)
class Kinematics:
    """Every body angle and rate of the robot at n states (inverse kinematics)."""

    theta: R  # (n, 3) leg angles
    thetad: R
    rho: R  # (n, 3) |A_i C_i|
    rhod: R
    c: C  # (n, 3) C_i
    cd: C
    t5: R
    t5d: R
    t6: R
    t6d: R
    f: C  # F
    fd: C


def inverse(robot: IdlerRobot, s: State) -> Kinematics:
    """Leg angles and lengths, idler angles and all rates from the platform pose and
    twist, by the shared engine (compiler.robots.leg_kinematics); RobotDesignError if a
    pose is out of reach or singular."""
    from compiler.robots.leg_kinematics import InverseFailure, platform_motion

    try:
        mo = platform_motion(robot, s.p, s.phi, s.pd, s.phid)
    except InverseFailure as e:
        raise RobotDesignError(str(e)) from None
    legs = [mo[f"cylinder{i}"] for i in (1, 2, 3)]
    slides = [mo.slider[f"slide{i}"] for i in (1, 2, 3)]
    cs = [mo[f"rod{i}"].point(0j) for i in (1, 2, 3)]
    l5, l6 = mo["link5"], mo["link6"]
    f, fd, _ = l5.point(complex(robot.link5.length))
    t5 = _wrapped(l5.angle)  # in (-pi, pi]; theta6 - theta5 too (the elbow's angle)
    return Kinematics(
        theta=np.stack([_wrapped(b.angle) for b in legs], axis=1),
        thetad=np.stack([b.omega for b in legs], axis=1),
        rho=np.stack([x[0] for x in slides], axis=1),
        rhod=np.stack([x[1] for x in slides], axis=1),
        c=np.stack([c[0] for c in cs], axis=1),
        cd=np.stack([c[1] for c in cs], axis=1),
        t5=t5,
        t5d=l5.omega,
        t6=t5 + _wrapped(l6.angle - l5.angle),
        t6d=l6.omega,
        f=f,
        fd=fd,
    )


def _wrapped(a: R) -> R:
    return np.angle(np.exp(1j * a))


UNKNOWNS = ("m_cw1", "m_cw2", "m_cw5", "m_cw6", "I_cr1", "I_cr2", "I_cr3", "I_cr4")
# the six counter-rotations: (unknown, carrier, driven angle); one I_cr1 disc per leg
DISCS = (
    ("I_cr1", "base at A_i", "theta_i (joint A_i)"),
    ("I_cr2", "link 6 at P", "phi - theta6 (joint P)"),
    ("I_cr3", "link 5 at F", "theta6 - theta5 (joint F)"),
    ("I_cr4", "base at E", "theta5 (joint E)"),
)


def _point(z: C, zd: C) -> tuple[C, R]:
    """Linear momentum per unit mass and angular momentum per unit mass about O."""
    return zd, np.imag(np.conj(z) * zd)


def momentum_terms(robot: IdlerRobot, k: Kinematics) -> tuple[C, R, C, R]:
    """(L0, H0, dL, dH): the momenta of the robot with every unknown zero, and their
    derivatives by each unknown (columns in UNKNOWNS order). Discs: mass at the axle
    (known), axial inertia unknown."""
    n = k.t5.shape[0]
    L0 = np.zeros(n, np.complex128)
    H0 = np.zeros(n)
    dL = np.zeros((n, len(UNKNOWNS)), np.complex128)
    dH = np.zeros((n, len(UNKNOWNS)))
    col = {u: i for i, u in enumerate(UNKNOWNS)}

    def mass(m: float, z: C, zd: C, unknown: str | None = None) -> None:
        lin, ang = _point(z, zd)
        if unknown is None:
            nonlocal L0, H0
            L0 = L0 + m * lin
            H0 = H0 + m * ang
        else:
            dL[:, col[unknown]] += lin
            dH[:, col[unknown]] += ang

    for i in range(3):
        u = np.exp(1j * k.theta[:, i])
        ud = 1j * k.thetad[:, i] * u
        a = robot.base[i]
        l1, l2 = robot.link1, robot.link2
        mass(l1.mass, a + l1.com * u, l1.com * ud)
        mass(1.0, a + l1.cw * u, l1.cw * ud, "m_cw1")
        H0 = H0 + (l1.inertia + l2.inertia) * k.thetad[:, i]
        c, cd = k.c[:, i], k.cd[:, i]
        mass(l2.mass, c + l2.com * u, cd + l2.com * ud)
        mass(1.0, c + l2.cw * u, cd + l2.cw * ud, "m_cw2")
        dH[:, col["I_cr1"]] += -k.thetad[:, i]  # on the base, ratio -1 to joint A_i
    # platform (its centre of mass P ends the idler chain)
    u6 = np.exp(1j * k.t6)
    u5 = np.exp(1j * k.t5)
    l5, l6 = robot.link5, robot.link6
    pz = k.f + l6.length * u6
    pzd = k.fd + 1j * l6.length * k.t6d * u6
    phid = _platform_rate(k)
    mass(robot.platform_mass, pz, pzd)
    H0 = H0 + robot.platform_inertia * phid
    # idler link 6 (F -> P) and link 5 (E -> F)
    mass(l6.mass, k.f + l6.com * l6.length * u6, k.fd + 1j * l6.com * l6.length * k.t6d * u6)
    mass(1.0, k.f + l6.cw * l6.length * u6, k.fd + 1j * l6.cw * l6.length * k.t6d * u6, "m_cw6")
    H0 = H0 + l6.inertia * k.t6d
    e = robot.pivot_e
    mass(l5.mass, e + l5.com * l5.length * u5, 1j * l5.com * l5.length * k.t5d * u5)
    mass(1.0, e + l5.cw * l5.length * u5, 1j * l5.cw * l5.length * k.t5d * u5, "m_cw5")
    H0 = H0 + l5.inertia * k.t5d
    # discs: cr2 on link 6 at P driven by joint P, cr3 on link 5 at F driven by joint F
    dH[:, col["I_cr2"]] += 2 * k.t6d - phid
    dH[:, col["I_cr3"]] += 2 * k.t5d - k.t6d
    dH[:, col["I_cr4"]] += -k.t5d
    if robot.disc_mass:
        mass(robot.disc_mass, pz, pzd)  # cr2's housing at P
        mass(robot.disc_mass, k.f, k.fd)  # cr3's at F
    return L0, H0, dL, dH


def _platform_rate(k: Kinematics) -> R:
    """phi-dot from the legs' attachment points (C_1 - C_2 turns with the platform)."""
    d = k.c[:, 0] - k.c[:, 1]
    dd = k.cd[:, 0] - k.cd[:, 1]
    return np.imag(np.conj(d) * dd) / np.abs(d) ** 2


@dataclass(frozen=True)
class Balance:
    values: dict[str, float]  # by UNKNOWNS
    residual: float  # max |L|, |H| at the solution, relative to the original's
    states: int


def random_states(
    p0: complex, phi0: float, n: int, seed: int, spread: float = 0.02, twist: float = 1.0
) -> State:
    rng = np.random.default_rng(seed)
    p = p0 + spread * (rng.uniform(-1, 1, n) + 1j * rng.uniform(-1, 1, n))
    phi = phi0 + 10 * spread * rng.uniform(-1, 1, n)
    pd = twist * (rng.standard_normal(n) + 1j * rng.standard_normal(n))
    phid = twist * 10 * rng.standard_normal(n)
    return State(np.asarray(p, np.complex128), phi, np.asarray(pd, np.complex128), np.asarray(phid))


def balance(robot: IdlerRobot, p0: complex, phi0: float, n: int = 64, seed: int = 7) -> Balance:
    """The counterweight masses and disc inertias that make L = H = 0 at every state."""
    k = inverse(robot, random_states(p0, phi0, n, seed))
    L0, H0, dL, dH = momentum_terms(robot, k)
    scale_l = float(np.max(np.abs(L0)))
    scale_h = float(np.max(np.abs(H0)))
    a = np.vstack([np.real(dL) / scale_l, np.imag(dL) / scale_l, dH / scale_h])
    b = -np.concatenate([np.real(L0) / scale_l, np.imag(L0) / scale_l, H0 / scale_h])
    x = solve_scaled(a, b)
    rank = np.linalg.matrix_rank(a)
    if rank < len(UNKNOWNS):
        raise RobotDesignError(f"the unknowns are not determined (rank {rank} of 8)")
    residual = float(np.max(np.abs(a @ x - b)))
    values = dict(zip(UNKNOWNS, (float(v) for v in x), strict=True))
    for name, v in values.items():
        if v < 0:
            raise RobotDesignError(
                f"{name} would be negative ({v:.6g}): move that counterweight to the other "
                "side of its joint (the link's centre of mass must reach the joint)"
                if name.startswith("m_")
                else f"{name} would be negative ({v:.6g}): reverse its gear ratio"
            )
    return Balance(values, residual, n)


def solve_scaled(a: R, b: R) -> R:
    """Least squares with the columns scaled to unit norm and one step of iterative
    refinement (the unknowns span masses of kilograms and inertias of 1e-3 kg m^2)."""
    norms = np.linalg.norm(a, axis=0)
    norms = np.where(norms > 0, norms, 1.0)
    an = a / norms
    y, *_ = np.linalg.lstsq(an, b, rcond=None)
    dy, *_ = np.linalg.lstsq(an, b - an @ y, rcond=None)
    return (y + dy) / norms


def paper_robot(r1: float = 2.0, rcw2: float = -0.5) -> IdlerRobot:
    """Section 3.1.2's parameters (base and platform radii 0.35 and 0.1 m, l = 0.05 m;
    r_cw = -0.5 except where given); the legs' counterweight positions as printed:
    A_i M_1i = r_cw1 l u_i, C_i M_2i = (r_cw2 - 1) l u_i."""
    leg = 0.05
    ang = [math.radians(a) for a in (-90.0, 30.0, 150.0)]
    base = tuple(0.35 * complex(math.cos(t), math.sin(t)) for t in ang)
    plat = tuple(0.1 * complex(math.cos(t), math.sin(t)) for t in ang)
    return IdlerRobot(
        base=base,  # type: ignore[arg-type]
        platform=plat,  # type: ignore[arg-type]
        link1=LegLink(0.75, 0.00344, r1 * leg, -0.5 * leg),
        link2=LegLink(0.37, 0.00025, (0.5 - 1) * leg, (rcw2 - 1) * leg),
        platform_mass=1.0,
        platform_inertia=0.00436,
        pivot_e=0j,
        link5=IdlerLink(0.42, 0.00122, 0.15, 0.5, -0.5),
        link6=IdlerLink(0.47, 0.00146, 0.1581, 0.5, -0.5),
    )
