"""Many manufactured copies of one built design, solved at once.

A design's manufacturing parameters (`Item`s) are the coordinates of every joint point of
every body in its body frame (lengths), every body's and counterweight's mass, and every
counterweight's position. A batch of S copies stores each as an array of shape (S, 1) in an
otherwise ordinary `Mechanism` (dataclasses.replace), and the kinematics engine's closed
forms broadcast against the input samples: every array along the motion has shape (S, n).
No synthesis is re-run (the counterweights are the built ones) and no Drake plant is made:
the shaking force sum m a and moment dH/dt of each copy (compiler.model.dynamics.shaking)
are exact along its own motion.
A body's inertia about its centre of mass scales with its mass (the same part, heavier).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.errors import DesignError
from compiler.ir.mechanism import Mechanism
from compiler.kinematics.motion import AssemblyFailure, Motion
from compiler.model.dynamics import shaking as shaking_of

Array = NDArray[Any]


@dataclass(frozen=True)
class Item:
    kind: str  # "length" | "mass" | "counterweight_position"
    body: str
    what: str  # point name, "mass", or counterweight name (its mass: kind "mass")
    coord: int  # 0 x, 1 y; -1 for a mass
    nominal: float
    half_width: float  # absolute: m or kg

    @property
    def label(self) -> str:
        if self.kind == "mass":
            return f"{self.body}.{self.what}.mass" if self.what != "mass" else f"{self.body}.mass"
        return f"{self.body}.{self.what}.{'xy'[self.coord]}"


def items(mech: Mechanism, lengths: float, masses: float, cw_positions: float) -> list[Item]:
    """Every manufacturing parameter of the built design, with its tolerance."""
    if mech.counter_rotations:
        raise DesignError(
            [
                mech.diagnostic(
                    "balance.strategy",
                    "the tolerance analysis does not model counter-rotation discs",
                )
            ]
        )
    out = []
    for b in mech.bodies:
        for name, p in b.points:
            for c in (0, 1):
                out.append(Item("length", b.name, name, c, p[c], lengths))
        if b.is_ground:
            continue
        out.append(Item("mass", b.name, "mass", -1, b.mass, masses * b.mass))
        for cw in b.counterweights:
            out.append(Item("mass", b.name, cw.name, -1, cw.mass, masses * cw.mass))
            for c in (0, 1):
                out.append(
                    Item("counterweight_position", b.name, cw.name, c, cw.position[c], cw_positions)
                )
    return out


def batch_mechanism(mech: Mechanism, its: list[Item], delta: Array) -> Mechanism:
    """`mech` with item k perturbed by delta[:, k] (shape (S, P)); arrays of shape (S, 1)."""
    S = delta.shape[0]
    col = {(i.kind, i.body, i.what, i.coord): delta[:, k : k + 1] for k, i in enumerate(its)}
    zero = np.zeros((S, 1))

    def d(*key: Any) -> Any:  # an (S, 1) array, typed loosely: it stands in for floats
        return col.get(key, zero)

    bodies = []
    for b in mech.bodies:
        pts = tuple(
            (n, (p[0] + d("length", b.name, n, 0), p[1] + d("length", b.name, n, 1)))
            for n, p in b.points
        )
        if b.is_ground:
            bodies.append(replace(b, points=pts))  # type: ignore[arg-type]
            continue
        m = b.mass + d("mass", b.name, "mass", -1)
        cws = tuple(
            replace(
                cw,
                mass=cw.mass + d("mass", b.name, cw.name, -1),
                position=(
                    cw.position[0] + d("counterweight_position", b.name, cw.name, 0),
                    cw.position[1] + d("counterweight_position", b.name, cw.name, 1),
                ),
                inertia=cw.inertia * (1 + d("mass", b.name, cw.name, -1) / cw.mass),
            )
            for cw in b.counterweights
        )
        bodies.append(
            replace(b, points=pts, mass=m, inertia=b.inertia * m / b.mass, counterweights=cws)  # type: ignore[arg-type]
        )
    return replace(mech, bodies=tuple(bodies))


def copies(
    mech: Mechanism, its: list[Item], delta: Array, theta: Array
) -> tuple[Array, Array, Array, str]:
    """Shaking force and moment of the copies `delta` (rows), NaN for a copy that does not
    assemble somewhere along the motion; also the mask of assembled copies and the group
    that failed ("" if none)."""
    ok = np.ones(delta.shape[0], dtype=bool)
    n = np.asarray(theta).shape[0]
    f = np.full((delta.shape[0], n), np.nan, dtype=np.complex128)
    m = np.full((delta.shape[0], n), np.nan)
    failed = ""
    while ok.any():
        rows = np.flatnonzero(ok)
        try:
            with np.errstate(invalid="ignore", over="ignore"):  # a copy at a singular pose
                fr, mr = shaking(batch_mechanism(mech, its, delta[rows]), theta, raw=True)
        except AssemblyFailure as e:
            failed = e.dyad.middle
            bad = np.asarray(e.bad)
            ok[rows[bad.any(axis=1) if bad.ndim == 2 else slice(None)]] = False
            continue
        f[rows], m[rows] = fr, mr
        break
    return f, m, ok, failed


def shaking(mech: Mechanism, theta: Array, raw: bool = False) -> tuple[Array, Array]:
    """Shaking force (complex) and moment about the world origin of a (batched) mechanism
    along the input values `theta`: each of shape (S, n), or (n,) for a plain one."""
    from compiler.kinematics import solve

    try:
        motion: Motion = solve(mech, theta)
    except AssemblyFailure as e:
        if raw:
            raise
        raise DesignError(
            [mech.diagnostic("mechanism", f"a manufactured copy does not assemble: {e}")]
        ) from None
    return shaking_of(mech, motion)
