"""3-RPR with each leg modified into a Scott-Russell linkage (Briot & Arakelian, sections
3.2.2-3.2.4): counterweights, the inertia condition and one counter-rotation per leg,
derived from the momentum of the whole robot.

Leg i: base pivot A_i, cylinder (link 4, turning with the leg angle theta_03, centre of
mass A_i + l3 r4 u_i), piston (link 3, sliding in it, pinned to the platform at C_i,
centre of mass C_i + l3 r3 u_i), u_i the unit vector A_i -> C_i; the added Scott-Russell
links A_i -> B_i (link 1) and B_i -> C_i (link 2), |A_iB_i| = |B_iC_i| = l, so that the
slider C_i moves on the line through A_i (a = 0): link 1 at theta_03 + beta, link 2 at
theta_03 - beta, |A_iC_i| = 2 l cos(beta). Counterweights: A M1 = r_cw1 AB, B M2 =
r_cw2 BC, C M3 = r_cw3 l3 u, A M4 = r_cw4 l3 u. One disc per leg on the base at A_i,
geared to joint A_i with ratio -1.

Unknowns: the four counterweight masses, link 2's inertia I_S2 (the inertia condition,
eq. 79/88) and the disc inertia I_cr; L = H = 0 at random states (see idler_loop).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from compiler.robots.idler_loop import C, R, RobotDesignError, State, random_states, solve_scaled

UNKNOWNS = ("m_cw1", "m_cw2", "m_cw3", "m_cw4", "I_S2", "I_cr")


@dataclass(frozen=True)
class ScottRusselRobot:
    base: tuple[complex, complex, complex]
    platform: tuple[complex, complex, complex]
    link: float  # |AB| = |BC|
    l3: float
    m: tuple[float, float, float, float]  # m1..m4
    inertia: tuple[float, float, float]  # I_S1, I_S3, I_S4 (I_S2 is solved)
    r: tuple[float, float, float, float]  # r1..r4
    rcw: tuple[float, float, float, float]  # r_cw1..r_cw4
    platform_mass: float
    platform_inertia: float
    elbow: float = 1.0  # sign of beta


@dataclass(frozen=True)
class LegMotion:
    a: C  # (3,)
    c: C  # (n, 3)
    cd: C
    theta: R  # theta_03
    thetad: R
    beta: R
    betad: R


def legs(robot: ScottRusselRobot, s: State) -> LegMotion:
    """The legs' motion from the platform pose and twist, by the shared engine
    (compiler.robots.leg_kinematics); RobotDesignError where a Scott-Russell linkage cannot
    close (|AC| >= 2 l, or 0) or is singular there (|AC| -> 2 l)."""
    from compiler.robots.leg_kinematics import InverseFailure, platform_motion

    try:
        mo = platform_motion(robot, s.p, s.phi, s.pd, s.phid)
    except InverseFailure as e:
        raise RobotDesignError(
            f"{e} (a Scott-Russell leg needs 0 < |AC| < 2 l = {2 * robot.link:.6g} m)"
        ) from None
    cyl = [mo[f"cylinder{i}"] for i in (1, 2, 3)]
    link1 = [mo[f"link1_{i}"] for i in (1, 2, 3)]
    cs = [mo[f"rod{i}"].point(0j) for i in (1, 2, 3)]
    theta = np.stack([np.angle(np.exp(1j * b.angle)) for b in cyl], axis=1)
    thetad = np.stack([b.omega for b in cyl], axis=1)
    beta = np.stack(
        [np.angle(np.exp(1j * (b.angle - c.angle))) for b, c in zip(link1, cyl, strict=True)],
        axis=1,
    )
    betad = np.stack([b.omega for b in link1], axis=1) - thetad
    return LegMotion(
        np.array(robot.base),
        np.stack([c[0] for c in cs], axis=1),
        np.stack([c[1] for c in cs], axis=1),
        theta,
        thetad,
        beta,
        betad,
    )


def momentum_terms(robot: ScottRusselRobot, s: State) -> tuple[C, R, C, R]:
    k = legs(robot, s)
    n = s.p.shape[0]
    col = {u: i for i, u in enumerate(UNKNOWNS)}
    L0 = np.zeros(n, np.complex128)
    H0 = np.zeros(n)
    dL = np.zeros((n, len(UNKNOWNS)), np.complex128)
    dH = np.zeros((n, len(UNKNOWNS)))
    m1, m2, m3, m4 = robot.m
    i1, i3, i4 = robot.inertia
    r1, r2, r3, r4 = robot.r
    c1, c2, c3, c4 = robot.rcw

    def add(m: float, z: C, zd: C, unknown: str | None = None) -> None:
        nonlocal L0, H0
        ang = np.imag(np.conj(z) * zd)
        if unknown is None:
            L0 = L0 + m * zd
            H0 = H0 + m * ang
        else:
            dL[:, col[unknown]] += zd
            dH[:, col[unknown]] += ang

    for i in range(3):
        a = k.a[i]
        th, thd = k.theta[:, i], k.thetad[:, i]
        w1, w2 = thd + k.betad[:, i], thd - k.betad[:, i]
        e1 = robot.link * np.exp(1j * (th + k.beta[:, i]))
        e2 = robot.link * np.exp(1j * (th - k.beta[:, i]))
        b, bd = a + e1, 1j * w1 * e1
        u = np.exp(1j * th)
        ud = 1j * thd * u
        c, cd = k.c[:, i], k.cd[:, i]
        add(m1, a + r1 * e1, r1 * bd)
        add(1.0, a + c1 * e1, c1 * bd, "m_cw1")
        add(m2, b + r2 * e2, bd + r2 * 1j * w2 * e2)
        add(1.0, b + c2 * e2, bd + c2 * 1j * w2 * e2, "m_cw2")
        add(m3, c + r3 * robot.l3 * u, cd + r3 * robot.l3 * ud)
        add(1.0, c + c3 * robot.l3 * u, cd + c3 * robot.l3 * ud, "m_cw3")
        add(m4, a + r4 * robot.l3 * u, r4 * robot.l3 * ud)
        add(1.0, a + c4 * robot.l3 * u, c4 * robot.l3 * ud, "m_cw4")
        H0 = H0 + i1 * w1 + (i3 + i4) * thd
        dH[:, col["I_S2"]] += w2
        dH[:, col["I_cr"]] += -thd
    add(robot.platform_mass, s.p, s.pd)
    H0 = H0 + robot.platform_inertia * s.phid
    return L0, H0, dL, dH


@dataclass(frozen=True)
class Balance:
    values: dict[str, float]
    residual: float


def balance(robot: ScottRusselRobot, p0: complex, phi0: float, n: int = 64) -> Balance:
    st = random_states(p0, phi0, n, seed=11)
    L0, H0, dL, dH = momentum_terms(robot, st)
    sl, sh = float(np.max(np.abs(L0))), float(np.max(np.abs(H0)))
    a = np.vstack([np.real(dL) / sl, np.imag(dL) / sl, dH / sh])
    b = -np.concatenate([np.real(L0) / sl, np.imag(L0) / sl, H0 / sh])
    x = solve_scaled(a, b)
    rank = np.linalg.matrix_rank(a)
    if rank < len(UNKNOWNS):
        raise RobotDesignError(f"the unknowns are not determined (rank {rank} of 6)")
    residual = float(np.max(np.abs(a @ x - b)))
    if residual > 1e-8:
        ip_needed = robot.platform_mass * float(np.mean(np.abs(np.array(robot.platform)) ** 2))
        raise RobotDesignError(
            f"no counterweights, I_S2 and I_cr make the robot reactionless (residual "
            f"{residual:.3g}): the platform must be equivalent to point masses m_p/3 at the "
            f"C_i (eq. 87: I_p = {ip_needed:.6g} kg m^2, given {robot.platform_inertia:.6g})"
        )
    values = dict(zip(UNKNOWNS, (float(v) for v in x), strict=True))
    for name, v in values.items():
        if v < -1e-9 * max(abs(x) for x in values.values()):
            raise RobotDesignError(f"{name} would be negative ({v:.6g})")
        values[name] = max(v, 0.0) if abs(v) < 1e-9 else v
    return Balance(values, residual)


def paper_robot(r4: float = 4.0) -> ScottRusselRobot:
    """Section 3.2.4's parameters (base 0.35 m, platform 0.1 m, l = 0.25 m, l3 = 0.025 m)."""
    ang = [math.radians(t) for t in (-90.0, 30.0, 150.0)]
    return ScottRusselRobot(
        base=tuple(0.35 * complex(math.cos(t), math.sin(t)) for t in ang),  # type: ignore[arg-type]
        platform=tuple(0.1 * complex(math.cos(t), math.sin(t)) for t in ang),  # type: ignore[arg-type]
        link=0.25,
        l3=0.025,
        m=(1.09, 1.1, 0.37, 0.75),
        inertia=(0.00738, 0.00344, 0.00025),
        r=(0.5, 0.5, 0.0, r4),
        rcw=(-0.5, -1.0, -0.5, -0.5),
        platform_mass=1.0,
        platform_inertia=0.01,
    )
