"""Inertial quantities along a solved motion: shaking force and moment, momenta, kinetic
energy, the input torque from the power balance, and the actuated joints' mass matrix and
forces along a prescribed output trajectory (the numeric back end of the momentum model,
next to the regressor of compiler/model/momentum.py)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from compiler.ir.mechanism import Mechanism
from compiler.kinematics.discs import disc_motion
from compiler.kinematics.motion import C, Motion, R, vec
from compiler.kinematics.trajectory import follow, unit_twists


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
        items.append((b.name, vec(b.com), b.mass, b.inertia))
        for cw in b.counterweights:
            items.append((b.name, vec(cw.position), cw.mass, cw.inertia))
    return items


def _masses(mech: Mechanism, motion: Motion) -> list[tuple[C, C, C, float, float, R, R]]:
    """(r, v, a, mass, inertia, omega, alpha) of every mass: links, counterweights and the
    counter-rotation discs (the disc's mass at its axle on the carrier, its inertia at the
    disc's own angular velocity)."""
    out = []
    for body, p, m, inertia in _mass_items(mech):
        bm = motion[body]
        out.append((*bm.point(p), m, inertia, bm.omega, bm.alpha))
    spins = disc_motion(mech, motion)
    for d in mech.counter_rotations:
        r, v, a = motion[d.carrier].point(vec(d.position))
        out.append((r, v, a, d.mass, d.inertia, spins[d.name].omega, spins[d.name].alpha))
    return out


def inertial(mech: Mechanism, motion: Motion) -> Inertial:
    n = motion.theta.shape[0]
    f = np.zeros(n, dtype=np.complex128)
    lin = np.zeros(n, dtype=np.complex128)
    mom = np.zeros(n)
    ang = np.zeros(n)
    ke = np.zeros(n)
    for r, v, a, m, inertia, w, al in _masses(mech, motion):
        f += m * a
        lin += m * v
        mom += m * np.imag(np.conj(r) * a) + inertia * al
        ang += m * np.imag(np.conj(r) * v) + inertia * w
        ke += 0.5 * (m * np.abs(v) ** 2 + inertia * w**2)
    return Inertial(f, mom, lin, ang, ke)


def input_torque(mech: Mechanism, motion: Motion) -> R:
    """Input torque without gravity, from the power balance tau * omega_in = dT/dt
    (the Lagrange equation (58) of the 1-dof mechanism, exact along the solved motion;
    ideal gears of the discs store and lose nothing)."""
    n = motion.theta.shape[0]
    power = np.zeros(n)
    for _, v, a, m, inertia, w, al in _masses(mech, motion):
        power += m * np.real(np.conj(v) * a) + inertia * w * al
    omega = motion[mech.input.body].omega
    at_rest = omega == 0
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = power / omega
    if np.any(at_rest):  # a start-up or braking at rest: tau = M(theta) alpha
        from compiler.kinematics.engine import solve

        unit = solve(mech, motion.theta[at_rest], 1.0, 0.0)
        m_in = 2.0 * inertial(mech, unit).kinetic_energy
        tau = np.where(at_rest, 0.0, tau)
        tau[at_rest] = m_in * motion[mech.input.body].alpha[at_rest]
    return np.asarray(tau)


def input_torques(mech: Mechanism, motion: Motion) -> R:
    """Input torques (forces, for a prismatic input) without gravity, one column per input,
    shape (n, m): by virtual power, tau_k = sum m a . v_k + I alpha omega_k, where v_k and
    omega_k are the velocities of the motion with input k at unit speed and the others
    still (the partial velocities; the velocity is linear in the input speeds). With one
    input this is the power balance of `input_torque`."""
    from compiler.kinematics.engine import solve

    n, m = motion.samples, len(mech.inputs)
    q = motion.theta.reshape(n, -1)
    actual = _masses(mech, motion)
    out = np.zeros((n, m))
    for k in range(m):
        unit = np.zeros(m)
        unit[k] = 1.0
        partial = solve(mech, q if m > 1 else q[:, 0], omega=unit if m > 1 else 1.0)
        for (_, _, a, mass, inertia, _, al), (_, vk, _, _, _, wk, _) in zip(
            actual, _masses(mech, partial), strict=True
        ):
            out[:, k] += mass * np.real(np.conj(vk) * a) + inertia * wk * al
    return out


def actuated_dynamics(mech: Mechanism, t: R | None = None) -> tuple[R, R]:
    """(M, tau) at the drive's poses at times `t`: the mass matrix in the actuated joints'
    coordinates (n, m, m) and the actuated joints' forces (torques for revolute ones)
    without gravity along the trajectory (n, m), by virtual power through the unit output
    twists: with J the joints' rates per unit twist (qd = J tw), K the kinetic energy's
    matrix in twist coordinates and F the inertial forces' power per unit twist,
    M = J^-T K J^-1 and tau = J^-T F."""
    sol = follow(mech, t)
    units = unit_twists(mech, t)
    jac = np.stack([u.qd for u in units], axis=-1)  # (n, m, 3)
    n = jac.shape[0]
    k = np.zeros((n, 3, 3))
    f = np.zeros((n, 3))
    actual = _masses(mech, sol.motion)
    partial = [_masses(mech, u.motion) for u in units]
    for i, (_, _, a, mass, inertia, _, al) in enumerate(actual):
        vs = [(p[i][1], p[i][5]) for p in partial]  # (velocity, omega) per unit twist
        for c, (vc, wc) in enumerate(vs):
            f[:, c] += mass * np.real(np.conj(vc) * a) + inertia * wc * al
            for e, (ve, we) in enumerate(vs):
                k[:, c, e] += mass * np.real(np.conj(vc) * ve) + inertia * wc * we
    inv = np.linalg.inv(jac)  # (n, 3, m): tw = inv qd
    m_q = np.einsum("nci,ncd,ndj->nij", inv, k, inv)
    tau = np.einsum("nci,nc->ni", inv, f)
    return np.asarray(m_q), np.asarray(tau)


def shaking(mech: Mechanism, motion: Motion) -> tuple[Any, Any]:
    """Shaking force sum m a (complex) and moment dH/dt about the world origin of the moving
    bodies and their counterweights along `motion`, whose parameters may be arrays (a batch
    of manufactured copies, compiler/design_space/batched.py: each result of shape (S, n));
    no counter-rotation discs (`inertial` has them)."""
    f: Any = 0.0
    mom: Any = 0.0
    for b in mech.moving_bodies:
        # Per body, with e = exp(i phi), K = i alpha - omega^2 and point i at r = o + e p_i
        # (a = a_o + K e p_i): sum m a = M a_o + K e S and
        # sum m r x a + I alpha = Im(M conj(o) a_o + conj(o) K e S + conj(e S) a_o)
        # + alpha (J + sum I), with M = sum m, S = sum m p, J = sum m |p|^2 (the same sums
        # as point by point, fewer operations on (S, n) arrays).
        bm = motion[b.name]
        ms = [b.mass, *(cw.mass for cw in b.counterweights)]
        ps: list[Any] = [complex(b.com[0], b.com[1])]
        ps += [
            np.asarray(cw.position[0]) + 1j * np.asarray(cw.position[1]) for cw in b.counterweights
        ]
        M = sum(ms)
        S = sum(m * p for m, p in zip(ms, ps, strict=True))
        J = sum(m * np.abs(p) ** 2 for m, p in zip(ms, ps, strict=True))
        inertia = b.inertia + sum(cw.inertia for cw in b.counterweights)
        eS = np.exp(1j * bm.angle) * S
        K = 1j * bm.alpha - bm.omega**2
        o, ao = bm.origin, bm.acceleration
        f = f + M * ao + K * eS
        mom = mom + np.imag(np.conj(o) * (M * ao + K * eS) + np.conj(eS) * ao)
        mom = mom + bm.alpha * (J + inertia)
    return np.asarray(f), np.asarray(mom)
