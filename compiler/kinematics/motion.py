"""The motion a kinematic solve returns, and the planar helpers the groups share.

Planar vectors are numpy complex arrays (x + i y); a body pose is (origin z, angle phi), a
body point p maps to z + p exp(i phi).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.ir.mechanism import Dyad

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
    # input angle samples: shape (n,) for one input, (n, m) for m inputs (one column each)
    theta: R
    bodies: dict[str, BodyMotion]
    slider: dict[str, tuple[R, R, R]]  # prismatic joint -> (s, ds/dt, d2s/dt2)
    # dyad middle joint -> |sin| of the angle between the dyad's two directions (0 = singular)
    conditioning: dict[str, R]
    # input joint -> (q, dq/dt, d2q/dt2), in the order of Mechanism.inputs
    inputs: dict[str, tuple[R, R, R]] = field(default_factory=dict)

    @property
    def samples(self) -> int:
        return int(self.theta.shape[0])

    def __getitem__(self, body: str) -> BodyMotion:
        return self.bodies[body]


class AssemblyFailure(Exception):
    """A dyad cannot close for some input values; carries which dyad and where."""

    def __init__(self, dyad: Dyad, bad: NDArray[np.bool_], theta: R):
        self.dyad = dyad
        self.bad = bad
        self.theta = theta
        super().__init__(f"dyad at {dyad.middle} cannot close at {int(bad.sum())} input values")


def vec(p: tuple[float, float]) -> complex:
    """A body point as a complex number. A batch of geometries (the tolerance Monte Carlo,
    compiler/studies/batched.py, stores coordinates as arrays of shape (S, 1)) gives an
    array, which the group solves broadcast against the samples: shape (S, n)."""
    x, y = p
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        return np.asarray(x) + 1j * np.asarray(y)  # type: ignore[return-value]
    return complex(x, y)


def solve2(a: C, b: C, r: C) -> tuple[R, R]:
    """Real x, y with a x + b y = r (complex a, b, r), elementwise. At a singular
    configuration (a parallel to b) the result is inf or nan, without a warning: the
    dyad's conditioning reports it (Motion.conditioning, checked by the assembly pass)."""
    den = np.imag(a * np.conj(b))
    return np.imag(r * np.conj(b)) / den, np.imag(r * np.conj(a)) / (-den)


def fixed(n: int, z: complex = 0j, phi: float = 0.0) -> BodyMotion:
    zero_c = np.zeros(n, dtype=np.complex128)
    zero_r = np.zeros(n)
    return BodyMotion(zero_c + z, zero_c, zero_c, zero_r + phi, zero_r, zero_r)


def pinned(pin: tuple[C, C, C], p: complex, phi: R, omega: R, alpha: R) -> BodyMotion:
    """The motion of a body whose point p (body frame) is at `pin` (position, velocity,
    acceleration) and whose angle is phi (with its derivatives)."""
    P, vP, aP = pin
    e = np.exp(1j * phi)
    return BodyMotion(
        origin=P - p * e,
        velocity=vP - 1j * omega * p * e,
        acceleration=aP - (1j * alpha - omega**2) * p * e,
        angle=phi,
        omega=omega,
        alpha=alpha,
    )
