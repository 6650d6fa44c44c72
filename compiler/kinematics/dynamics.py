"""Inertial quantities along a solved motion: shaking force and moment, momenta, kinetic
energy, and the input torque from the power balance."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from compiler.ir.mechanism import Mechanism
from compiler.kinematics.motion import C, Motion, R, vec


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


def input_torques(mech: Mechanism, motion: Motion) -> R:
    """Input torques (forces, for a prismatic input) without gravity, one column per input,
    shape (n, m): by virtual power, tau_k = sum m a . v_k + I alpha omega_k, where v_k and
    omega_k are the velocities of the motion with input k at unit speed and the others
    still (the partial velocities; the velocity is linear in the input speeds). With one
    input this is the power balance of `input_torque`."""
    from compiler.kinematics.engine import solve

    n, m = motion.samples, len(mech.inputs)
    q = motion.theta.reshape(n, -1)
    items = _mass_items(mech)
    out = np.zeros((n, m))
    for k in range(m):
        unit = np.zeros(m)
        unit[k] = 1.0
        partial = solve(mech, q if m > 1 else q[:, 0], omega=unit if m > 1 else 1.0)
        for body, p, mass, inertia in items:
            _, _, a = motion[body].point(p)
            _, vk, _ = partial[body].point(p)
            out[:, k] += mass * np.real(np.conj(vk) * a) + inertia * partial[body].omega * (
                motion[body].alpha
            )
    return out
