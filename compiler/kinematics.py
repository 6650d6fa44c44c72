"""Vectorised kinematics of planar closed chains (the shared engine).

The mechanism is solved as its input link followed by its class-two Assur groups (dyads),
each in closed form, for many input values at once. Planar vectors are numpy complex
arrays (x + i y); a body pose is (origin z, angle phi), a body point p maps to
z + p exp(i phi). Velocities and accelerations come from the differentiated loop closure
of each dyad, a real 2x2 linear system solved by Cramer's rule: no iteration, no loops
over samples, and the assembly mode fixed by the dyad's sign stays continuous.

Everything downstream (synthesis, sweeps, emitters, Drake verification) takes its motion
from `solve`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.ir.mechanism import GROUND, Dyad, Mechanism

# numpy's dtype algebra is not precise enough for mypy to follow complex results, so the
# aliases only name intent: C holds complex (planar vector) samples, R real ones.
C = NDArray[Any]
R = NDArray[Any]


@dataclass(frozen=True)
class BodyMotion:
    origin: C
    velocity: C  # of the frame origin
    acceleration: C
    angle: R
    omega: R
    alpha: R

    def point(self, p: complex) -> tuple[C, C, C]:
        """World position, velocity and acceleration of body point p (body frame)."""
        rp = p * np.exp(1j * self.angle)
        return (
            self.origin + rp,
            self.velocity + 1j * self.omega * rp,
            self.acceleration + (1j * self.alpha - self.omega**2) * rp,
        )


@dataclass(frozen=True)
class Motion:
    theta: R  # input angle samples
    bodies: dict[str, BodyMotion]
    slider: dict[str, tuple[R, R, R]]  # prismatic joint -> (s, ds/dt, d2s/dt2)
    # dyad middle joint -> |sin| of the angle between the dyad's two directions (0 = singular)
    conditioning: dict[str, R]

    def __getitem__(self, body: str) -> BodyMotion:
        return self.bodies[body]


class AssemblyFailure(Exception):
    """A dyad cannot close for some input values; carries which dyad and where."""

    def __init__(self, dyad: Dyad, bad: NDArray[np.bool_], theta: R):
        self.dyad = dyad
        self.bad = bad
        self.theta = theta
        super().__init__(f"dyad at {dyad.middle} cannot close at {int(bad.sum())} input values")


def _c(p: tuple[float, float]) -> complex:
    return complex(p[0], p[1])


def _solve2(a: C, b: C, r: C) -> tuple[R, R]:
    """Real x, y with a x + b y = r (complex a, b, r), elementwise. At a singular
    configuration (a parallel to b) the result is inf or nan, without a warning: the
    dyad's conditioning reports it (Motion.conditioning, checked by the assembly pass)."""
    den = np.imag(a * np.conj(b))
    return np.imag(r * np.conj(b)) / den, np.imag(r * np.conj(a)) / (-den)


def _fixed(n: int, z: complex = 0j, phi: float = 0.0) -> BodyMotion:
    zero_c = np.zeros(n, dtype=np.complex128)
    zero_r = np.zeros(n)
    return BodyMotion(zero_c + z, zero_c, zero_c, zero_r + phi, zero_r, zero_r)


def solve(
    mech: Mechanism,
    theta: R | float,
    omega: R | float | None = None,
    alpha: R | float = 0.0,
) -> Motion:
    """Positions, velocities and accelerations for input angles `theta` (rad).

    `omega` and `alpha` are the input link's angular speed and acceleration (default: the
    spec's constant speed and zero). Raises AssemblyFailure where a dyad cannot close.
    At a singular configuration velocities and accelerations are inf or nan, silently:
    `Motion.conditioning` says where, and the passes report it as a design error.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        return _solve(mech, theta, omega, alpha)


def _solve(
    mech: Mechanism,
    theta: R | float,
    omega: R | float | None,
    alpha: R | float,
) -> Motion:
    th = np.atleast_1d(np.asarray(theta, dtype=np.float64))
    n = th.shape[0]
    w_in = np.broadcast_to(np.asarray(mech.input.speed if omega is None else omega, float), (n,))
    a_in = np.broadcast_to(np.asarray(alpha, float), (n,))

    bodies: dict[str, BodyMotion] = {GROUND: _fixed(n)}
    slider: dict[str, tuple[R, R, R]] = {}
    conditioning: dict[str, R] = {}

    def known_point(joint_name: str, body_known: str) -> tuple[C, C, C]:
        j = mech.joint(joint_name)
        return bodies[body_known].point(_c(mech.body(body_known).point(j.point_on(body_known))))

    # Input link: pinned to ground at the input joint, angle theta relative to ground.
    inp = mech.joint(mech.input.joint)
    ib = mech.input.body
    g_pos = _c(mech.body(GROUND).point(inp.point_on(GROUND)))
    p_in = _c(mech.body(ib).point(inp.point_on(ib)))
    rot = np.exp(1j * th)
    rp = p_in * rot
    bodies[ib] = BodyMotion(
        origin=g_pos - rp,
        velocity=-1j * w_in * rp,
        acceleration=-(1j * a_in - w_in**2) * rp,
        angle=th.copy(),
        omega=np.array(w_in, dtype=float),
        alpha=np.array(a_in, dtype=float),
    )

    for d in mech.dyads:
        jl, jm, jo = mech.joint(d.joint_link), mech.joint(d.middle), mech.joint(d.joint_other)
        link = mech.body(d.link)
        k1 = jl.other(d.link)
        A, vA, aA = known_point(d.joint_link, k1)
        p_l = _c(link.point(jl.point_on(d.link)))
        m_l = _c(link.point(jm.point_on(d.link)))
        d_l = m_l - p_l
        len_l = abs(d_l)
        other = mech.body(d.other)
        if d.kind == "RRR":
            k2 = jo.other(d.other)
            Cp, vC, aC = known_point(d.joint_other, k2)
            p_o = _c(other.point(jo.point_on(d.other)))
            m_o = _c(other.point(jm.point_on(d.other)))
            d_o = m_o - p_o
            len_o = abs(d_o)
            dv = Cp - A
            dist = np.abs(dv)
            with np.errstate(invalid="ignore", divide="ignore"):
                cos_psi = (len_l**2 + dist**2 - len_o**2) / (2.0 * len_l * dist)
            bad = ~(np.abs(cos_psi) <= 1.0 + 1e-12)
            if bad.any():
                raise AssemblyFailure(d, bad, th)
            psi = np.arccos(np.clip(cos_psi, -1.0, 1.0))
            u_l = np.exp(1j * (np.angle(dv) + d.mode * psi))
            B = A + len_l * u_l
            u_o = (B - Cp) / len_o
            a = 1j * len_l * u_l
            b = -1j * len_o * u_o
            w_l, w_o = _solve2(a, b, vC - vA)
            r2 = aC - aA + len_l * w_l**2 * u_l - len_o * w_o**2 * u_o
            al_l, al_o = _solve2(a, b, r2)
            conditioning[d.middle] = np.abs(np.imag(u_l * np.conj(u_o)))
            phi_o = np.angle(u_o) - np.angle(d_o)
            e_o = np.exp(1j * phi_o)
            bodies[d.other] = BodyMotion(
                origin=Cp - p_o * e_o,
                velocity=vC - 1j * w_o * p_o * e_o,
                acceleration=aC - (1j * al_o - w_o**2) * p_o * e_o,
                angle=phi_o,
                omega=w_o,
                alpha=al_o,
            )
        else:  # RRP: `other` is a slider on a guide of the ground
            guide = mech.body(jo.body_a)
            p_g = _c(guide.point(jo.point_a))
            u = complex(np.exp(1j * jo.axis_angle))
            p_o = _c(other.point(jo.point_b))
            m_o = _c(other.point(jm.point_on(d.other)))
            p_line = p_g + (m_o - p_o) * u  # the middle pin moves on this line
            w = (A - p_line) * np.conj(u)
            disc = len_l**2 - np.imag(w) ** 2
            bad = ~(disc >= -1e-12 * len_l**2)
            if bad.any():
                raise AssemblyFailure(d, bad, th)
            s = np.real(w) + d.mode * np.sqrt(np.clip(disc, 0.0, None))
            B = p_line + s * u
            u_l = (B - A) / len_l
            a = 1j * len_l * u_l
            b = np.full(n, -u, dtype=np.complex128)
            w_l, sd = _solve2(a, b, -vA)
            al_l, sdd = _solve2(a, b, -aA + len_l * w_l**2 * u_l)
            conditioning[d.middle] = np.abs(np.real(u_l * np.conj(u)))
            slider[d.joint_other] = (s, sd, sdd)
            phi_o = np.full(n, jo.axis_angle)
            bodies[d.other] = BodyMotion(
                origin=p_g + (s - p_o) * u,
                velocity=sd * u,
                acceleration=sdd * u,
                angle=phi_o,
                omega=np.zeros(n),
                alpha=np.zeros(n),
            )
        phi_l = np.angle(u_l) - np.angle(d_l)
        e_l = np.exp(1j * phi_l)
        bodies[d.link] = BodyMotion(
            origin=A - p_l * e_l,
            velocity=vA - 1j * w_l * p_l * e_l,
            acceleration=aA - (1j * al_l - w_l**2) * p_l * e_l,
            angle=phi_l,
            omega=w_l,
            alpha=al_l,
        )
    return Motion(th, bodies, slider, conditioning)


@dataclass(frozen=True)
class Inertial:
    """Shaking force f = sum m a (eq. 14 of Briot & Arakelian), shaking moment about the
    world origin M = dH/dt, linear momentum L and angular momentum H about the origin,
    kinetic energy T, all per sample. The force the frame receives is -f."""

    force: C
    moment: R
    momentum: C
    angular_momentum: R
    kinetic_energy: R


def _mass_items(mech: Mechanism) -> list[tuple[str, complex, float, float]]:
    items: list[tuple[str, complex, float, float]] = []
    for b in mech.moving_bodies:
        items.append((b.name, _c(b.com), b.mass, b.inertia))
        for cw in b.counterweights:
            items.append((b.name, _c(cw.position), cw.mass, cw.inertia))
    return items


def inertial(mech: Mechanism, motion: Motion) -> Inertial:
    n = motion.theta.shape[0]
    f = np.zeros(n, dtype=np.complex128)
    lin = np.zeros(n, dtype=np.complex128)
    mom = np.zeros(n)
    ang = np.zeros(n)
    ke = np.zeros(n)
    for body, p, m, inertia in _mass_items(mech):
        bm = motion[body]
        r, v, a = bm.point(p)
        f += m * a
        lin += m * v
        mom += m * np.imag(np.conj(r) * a) + inertia * bm.alpha
        ang += m * np.imag(np.conj(r) * v) + inertia * bm.omega
        ke += 0.5 * (m * np.abs(v) ** 2 + inertia * bm.omega**2)
    return Inertial(f, mom, lin, ang, ke)


def input_torque(mech: Mechanism, motion: Motion) -> R:
    """Input torque without gravity, from the power balance tau * omega_in = dT/dt
    (the Lagrange equation (58) of the 1-dof mechanism, exact along the solved motion)."""
    n = motion.theta.shape[0]
    power = np.zeros(n)
    for body, p, m, inertia in _mass_items(mech):
        bm = motion[body]
        _, v, a = bm.point(p)
        power += m * np.real(np.conj(v) * a) + inertia * bm.omega * bm.alpha
    return power / motion[mech.input.body].omega
