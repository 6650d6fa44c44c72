"""The Scott-Russell building block (Briot & Arakelian, section 3.2.1, eqs. 72-79): a
slider-crank with the slider's line through the crank pivot (a = 0) and equal crank and
rod (l_AB = l_BC), balanced completely, force and moment, by two counterweights and the
inertia condition on the rod, without a counter-rotation.

Crank A -> B at theta, rod B -> C at -theta (the isosceles linkage), slider C = 2 l cos
theta on the x axis through A: the smooth branch through the change point at theta = 90
deg, where the two assembly branches of a general slider-crank meet (followed by
continuity; the kinematics engine's RRP group refuses that point). Unknowns: the
counterweight masses m_cw1 (A M1 = r_cw1 AB) and m_cw2 (B M2 = r_cw2 BC) and the rod's
inertia I_S2; L = H = 0 at random crank angles and rates (see idler_loop).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

R = NDArray[np.float64]
C = NDArray[np.complex128]


class BlockDesignError(ValueError):
    """An infeasible block design (the message names the cause)."""


UNKNOWNS = ("m_cw1", "m_cw2", "I_S2")


@dataclass(frozen=True)
class ScottRussell:
    length: float  # l_AB = l_BC
    m: tuple[float, float, float]  # crank, rod, slider
    i_s1: float
    r: tuple[float, float]  # r1 (A S1 = r1 AB), r2 (B S2 = r2 BC)
    rcw: tuple[float, float]


def momentum_terms(sr: ScottRussell, theta: R, omega: R) -> tuple[C, R, C, R]:
    n = theta.shape[0]
    col = {u: i for i, u in enumerate(UNKNOWNS)}
    L0 = np.zeros(n, np.complex128)
    H0 = np.zeros(n)
    dL = np.zeros((n, 3), np.complex128)
    dH = np.zeros((n, 3))
    e1 = sr.length * np.exp(1j * theta)
    e2 = sr.length * np.exp(-1j * theta)
    b, bd = e1, 1j * omega * e1
    e2d = -1j * omega * e2
    c, cd = b + e2, bd + e2d  # on the x axis: 2 l cos(theta)

    def add(m: float, z: C, zd: C, unknown: str | None = None) -> None:
        nonlocal L0, H0
        ang = np.imag(np.conj(z) * zd)
        if unknown is None:
            L0, H0 = L0 + m * zd, H0 + m * ang
        else:
            dL[:, col[unknown]] += zd
            dH[:, col[unknown]] += ang

    (m1, m2, m3), (r1, r2), (c1, c2) = sr.m, sr.r, sr.rcw
    add(m1, r1 * e1, r1 * bd)
    add(1.0, c1 * e1, c1 * bd, "m_cw1")
    add(m2, b + r2 * e2, bd + r2 * e2d)
    add(1.0, b + c2 * e2, bd + c2 * e2d, "m_cw2")
    add(m3, c, cd)
    H0 = H0 + sr.i_s1 * omega
    dH[:, col["I_S2"]] += -omega  # the rod turns at -omega
    return L0, H0, dL, dH


def balance(sr: ScottRussell, n: int = 48, seed: int = 3) -> dict[str, float]:
    rng = np.random.default_rng(seed)
    theta = rng.uniform(0.0, 2 * np.pi, n)
    omega = rng.standard_normal(n)
    L0, H0, dL, dH = momentum_terms(sr, theta, omega)
    sl, sh = float(np.max(np.abs(L0))), float(np.max(np.abs(H0)))
    a = np.vstack([np.real(dL) / sl, np.imag(dL) / sl, dH / sh])
    b = -np.concatenate([np.real(L0) / sl, np.imag(L0) / sl, H0 / sh])
    x, *_ = np.linalg.lstsq(a, b, rcond=None)
    if np.linalg.matrix_rank(a) < 3 or float(np.max(np.abs(a @ x - b))) > 1e-8:
        raise BlockDesignError("no counterweights and rod inertia balance this linkage")
    values = dict(zip(UNKNOWNS, (float(v) for v in x), strict=True))
    for k, v in values.items():
        if v < 0:
            raise BlockDesignError(
                f"{k} would be negative ({v:.6g}): "
                + (
                    "the rod would need a negative inertia: lighten the crank side or "
                    "move the crank's counterweight closer to A"
                    if k == "I_S2"
                    else "put that counterweight on the other side of its joint"
                )
            )
    return values
