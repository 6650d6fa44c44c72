"""A prescribed trajectory of an output body: the drive of a mechanism whose actuated joints
follow by inverse kinematics (a planar parallel robot: the platform's pose over time, the
legs' travel solved from it).

The trajectory is a list of waypoints (x, y of the output body's reference point, its angle
phi) reached at given times; between two waypoints the pose moves along the straight line
(and the rotation) under the fifth-order polynomial law s(tau) = 10 tau^3 - 15 tau^4 +
6 tau^5, tau = (t - t_k) / (t_{k+1} - t_k): zero velocity and acceleration at every
waypoint. The checks sample it at `samples` evenly spaced times, both ends included.

Pure numpy: read by the kinematics, the passes, the design record and `balance verify`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

R = NDArray[Any]


@dataclass(frozen=True)
class Waypoint:
    t: float  # s
    x: float  # m, of the output body's reference point
    y: float  # m
    phi: float  # rad, the output body's angle


@dataclass(frozen=True)
class PoseSamples:
    """The prescribed motion at times `t`: position, velocity and acceleration of the
    reference point (complex x + i y), the angle and its two derivatives."""

    t: R
    position: R
    velocity: R
    acceleration: R
    angle: R
    omega: R
    alpha: R


@dataclass(frozen=True)
class PoseDrive:
    """The output body `body`'s point `point` (None: its frame origin) follows the
    waypoints; the mechanism's inputs are the actuated joints (Mechanism.inputs)."""

    body: str
    point: str | None
    waypoints: tuple[Waypoint, ...]
    samples: int

    @property
    def start(self) -> float:
        return self.waypoints[0].t

    @property
    def end(self) -> float:
        return self.waypoints[-1].t

    @property
    def duration(self) -> float:
        return self.end - self.start

    @property
    def statement(self) -> str:
        """What the checks cover, for messages and the design record."""
        where = "its frame origin" if self.point is None else f"point {self.point}"
        return (
            f"the prescribed trajectory of {self.body} ({where}) through "
            f"{len(self.waypoints)} waypoints from {self.start:g} s to {self.end:g} s"
        )

    def times(self, n: int | None = None) -> R:
        """`n` (default `samples`) evenly spaced times from the first waypoint to the last,
        both included."""
        return np.linspace(self.start, self.end, self.samples if n is None else n)

    def segment(self, t: R) -> R:
        """Index k of the segment [t_k, t_k+1] of each time (clipped to the first and the
        last segment outside the trajectory)."""
        times = np.array([w.t for w in self.waypoints])
        idx = np.searchsorted(times, np.asarray(t, dtype=float), side="right") - 1
        return np.clip(idx, 0, len(times) - 2)

    def at(self, t: R) -> PoseSamples:
        """The pose and its derivatives at times t (held at the ends outside them)."""
        t = np.asarray(t, dtype=float)
        k = self.segment(t)
        w0 = [self.waypoints[i] for i in k]
        w1 = [self.waypoints[i + 1] for i in k]
        t0 = np.array([w.t for w in w0])
        h = np.array([w.t for w in w1]) - t0
        tau = np.clip((t - t0) / h, 0.0, 1.0)
        s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
        sd = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / h
        sdd = (60 * tau - 180 * tau**2 + 120 * tau**3) / h**2
        z0 = np.array([complex(w.x, w.y) for w in w0])
        dz = np.array([complex(w.x, w.y) for w in w1]) - z0
        p0 = np.array([w.phi for w in w0])
        dp = np.array([w.phi for w in w1]) - p0
        return PoseSamples(t, z0 + s * dz, sd * dz, sdd * dz, p0 + s * dp, sd * dp, sdd * dp)

    def describe_pose(self, t: float) -> str:
        """`t = .. s (segment from waypoint k to k + 1: x .. m, y .. m, phi .. deg)`."""
        p = self.at(np.array([t]))
        k = int(self.segment(np.array([t]))[0])
        z = complex(p.position[0])
        return (
            f"t = {t:.6g} s (between waypoints {k} and {k + 1}: x {z.real:.6g} m, "
            f"y {z.imag:.6g} m, phi {math.degrees(float(p.angle[0])):.6g} deg)"
        )

    def record(self) -> dict[str, Any]:
        """The drive as design.json records it (exact doubles, SI)."""
        return {
            "kind": "pose_trajectory",
            "body": self.body,
            "point": self.point,
            "law": "quintic",
            "samples": self.samples,
            "waypoints": [{"t": w.t, "x": w.x, "y": w.y, "phi": w.phi} for w in self.waypoints],
        }

    def problems(self) -> list[str]:
        """Broken invariants (for Mechanism.verify)."""
        out = []
        if len(self.waypoints) < 2:
            out.append("a trajectory needs at least two waypoints")
        if self.samples < 2:
            out.append("a trajectory is sampled at least twice")
        for k in range(1, len(self.waypoints)):
            if not self.waypoints[k].t > self.waypoints[k - 1].t:
                out.append(f"waypoint {k} is not after waypoint {k - 1}")
        for w in self.waypoints:
            if not all(math.isfinite(v) for v in (w.t, w.x, w.y, w.phi)):
                out.append("waypoint values must be finite")
        return out
