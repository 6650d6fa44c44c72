"""The counterweight masses, exactly, from the solved mass moments.

The force-balancing conditions are linear in each counterweight's mass moment about its
body's pivot P (the body's point at the joint that places it: on ground, or on a body
placed before it), v = m_cw (c - p_P), c the counterweight's position in the body frame:
a mass at P moves with P, which belongs to the bodies placed before, so m_cw enters only
their conditions, never its own body's. The solved v_b therefore depends on the masses
of counterweights on bodies placed after b, never on b's own: an order exists in which
each v_b is known before its mass is needed (a cycle would be a bug of the model).

The designer gives the distance r of the counterweight from the body's frame origin
(or its mass). With c = p_P + v / m and |c| = r, the mass solves
    (|p_P|^2 - r^2) m^2 + 2 Re(v conj(p_P)) m + |v|^2 = 0,
in closed form. With the frame origin at the pivot (p_P = 0) this is m = |v| / r. With
|p_P| < r there is exactly one positive root; with |p_P| >= r there may be two (the
lighter counterweight, farther out, is taken) or none: the ray from P along v never comes
within r of the frame origin.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
from numpy.typing import NDArray

Arr = NDArray[np.float64]
CArr = NDArray[np.complex128]


class MassOrderCycle(Exception):
    """The solved mass moments depend on each other's masses in a cycle (a model bug)."""

    def __init__(self, bodies: list[str]):
        super().__init__(", ".join(bodies))
        self.bodies = bodies


def solve_order(deps: Mapping[str, set[str]]) -> list[str]:
    """Bodies in an order where each comes after every body whose mass it depends on."""
    order: list[str] = []
    left = {b: set(d) for b, d in deps.items()}
    while left:
        ready = sorted(b for b, d in left.items() if d <= set(order))
        if not ready:
            raise MassOrderCycle(sorted(left))
        order.extend(ready)
        for b in ready:
            del left[b]
    return order


def mass_for_radius(v: CArr | complex, p: complex, r: float) -> Arr:
    """Mass m > 0 with |p + v/m| = r (elementwise over v); nan where none exists, 0 where
    v = 0 (no counterweight needed)."""
    v = np.asarray(v, dtype=np.complex128)
    if p == 0:
        return np.asarray(np.abs(v) / r, dtype=np.float64)
    a = abs(p) ** 2 - r * r
    b = 2.0 * np.real(v * np.conj(p))
    c = np.abs(v) ** 2
    disc = b * b - 4.0 * a * c
    with np.errstate(divide="ignore", invalid="ignore"):
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        q = -(b + np.where(b >= 0, sq, -sq)) / 2.0  # no cancellation
        roots = np.stack([q / a if a != 0 else np.full(np.shape(q), np.nan), c / q])
    roots = np.where(np.isfinite(roots) & (roots > 0), roots, np.inf)
    m = roots.min(axis=0)
    m = np.where(np.isinf(m), np.nan, m)
    return np.asarray(np.where(c == 0, 0.0, m), dtype=np.float64)


def least_radius(v: complex, p: complex) -> float:
    """The distance from the frame origin to the ray p + t v, t > 0: a counterweight with
    mass moment v about P lies on that ray, so its radius exceeds this."""
    if v == 0:
        return abs(p)
    along = (np.conj(v) * p).real
    if along >= 0:
        return abs(p)
    return abs((np.conj(v) * p).imag) / abs(v)


def solve_masses(
    order: list[str],
    v_of: Callable[[str, dict[str, Arr]], CArr],
    pivot: Mapping[str, complex],
    radius: Mapping[str, float | None],
    mass: Mapping[str, float | None],
    shape: tuple[int, ...] = (),
) -> tuple[dict[str, Arr], dict[str, CArr]]:
    """Masses and mass moments about the frame origin (m c = m p_P + v) of the
    counterweights, body by body in `order`. `v_of(body, masses)` evaluates the solved
    mass moment about the pivot with the masses known so far."""
    masses: dict[str, Arr] = {}
    moments: dict[str, CArr] = {}
    for b in order:
        v = np.broadcast_to(np.asarray(v_of(b, masses), dtype=np.complex128), shape)
        given = mass[b]
        if given is not None:
            m = np.full(shape, float(given))
        else:
            r = radius[b]
            assert r is not None
            m = np.broadcast_to(mass_for_radius(v, pivot[b], float(r)), shape)
        masses[b] = np.asarray(m, dtype=np.float64)
        with np.errstate(invalid="ignore"):  # nan where no mass exists: inadmissible
            moments[b] = np.asarray(m * pivot[b] + v, dtype=np.complex128)
    return masses, moments
