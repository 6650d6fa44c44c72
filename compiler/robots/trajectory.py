"""Platform trajectories of a planar parallel robot and their inverse kinematics.

A trajectory is a list of waypoints (x, y, phi) reached at given times; between two
waypoints the pose moves along the straight line (and the rotation) under the fifth-order
polynomial law of Briot & Arakelian's eqs. (70)-(71), s(tau) = 10 tau^3 - 15 tau^4 +
6 tau^5 with tau = (t - t_k) / (t_{k+1} - t_k): zero velocity and acceleration at every
waypoint. The paper's trajectory is the two-waypoint case.

`check_legs` solves the inverse kinematics (the shared engine's: leg_kinematics) at every
sample at once and names the first waypoint segment and time where a pose is out of reach
(the idler's, a Scott-Russell leg's), a leg leaves its stroke, or the legs' lines meet at
one point (a singular configuration of the 3-RPR with actuated prismatic joints: the legs'
forces cannot resist a platform rotation about that point).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.robots.idler_loop import RobotDesignError, State

R = NDArray[np.float64]
SINGULAR_MARGIN = 1e-3  # |det| of the normalised leg wrench matrix below this: singular


class TrajectoryError(RobotDesignError):
    """A pose of the trajectory the robot cannot take: `kind` is 'reach', 'stroke' or
    'singular'; `segment` the index of the waypoint the segment starts at."""

    def __init__(self, message: str, kind: str, segment: int, t: float):
        super().__init__(message)
        self.kind, self.segment, self.t = kind, segment, t


@dataclass(frozen=True)
class Waypoint:
    t: float  # s
    x: float  # m
    y: float
    phi: float  # rad


@dataclass(frozen=True)
class Trajectory:
    waypoints: tuple[Waypoint, ...]

    def __post_init__(self) -> None:
        if len(self.waypoints) < 2:
            raise RobotDesignError("a trajectory needs at least two waypoints")
        for k in range(1, len(self.waypoints)):
            if not self.waypoints[k].t > self.waypoints[k - 1].t:
                raise RobotDesignError(
                    f"waypoint {k}: time {self.waypoints[k].t:g} s must be after the previous "
                    f"waypoint's ({self.waypoints[k - 1].t:g} s)"
                )

    @property
    def duration(self) -> tuple[float, float]:
        return self.waypoints[0].t, self.waypoints[-1].t

    def segment(self, t: R) -> np.ndarray:
        """Index k of the segment [t_k, t_k+1] of each time."""
        times = np.array([w.t for w in self.waypoints])
        return np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)

    def sample(self, t: R) -> tuple[State, R, R]:
        """(pose and twist, platform acceleration (complex), angular acceleration) at t."""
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
        st = State(z0 + s * dz, p0 + s * dp, sd * dz, sd * dp)
        return st, sdd * dz, sdd * dp


def line_with_rotation(p0: complex, pf: complex, phi0: float, phif: float, tf: float) -> Trajectory:
    """Eq. (70): from (p0, phi0) at t = 0 to (pf, phif) at tf."""
    return Trajectory((Waypoint(0.0, p0.real, p0.imag, phi0), Waypoint(tf, pf.real, pf.imag, phif)))


@dataclass(frozen=True)
class Legs:
    rho: R  # (n, 3)
    rhod: R
    theta: R
    thetad: R
    c: np.ndarray  # (n, 3) complex


def _motion(
    robot: Any,
    st: State,
    pdd: np.ndarray | None = None,
    phidd: R | None = None,
    t: R | None = None,
) -> Any:
    from compiler.robots.leg_kinematics import InverseFailure, platform_motion

    try:
        return platform_motion(robot, st.p, st.phi, st.pd, st.phid, pdd, phidd, t)
    except InverseFailure as e:
        raise _Unreachable(str(e), e.sample) from None


class _Unreachable(RobotDesignError):
    def __init__(self, message: str, sample: int):
        super().__init__(message)
        self.sample = sample


def _legs(mo: Any) -> Legs:
    slides = [mo.slider[f"slide{i}"] for i in (1, 2, 3)]
    cyl = [mo[f"cylinder{i}"] for i in (1, 2, 3)]
    return Legs(
        np.stack([x[0] for x in slides], axis=1),
        np.stack([x[1] for x in slides], axis=1),
        np.stack([np.angle(np.exp(1j * b.angle)) for b in cyl], axis=1),
        np.stack([b.omega for b in cyl], axis=1),
        np.stack([mo[f"rod{i}"].point(0j)[0] for i in (1, 2, 3)], axis=1),
    )


def leg_states(robot: Any, st: State, t: R | None = None) -> Legs:
    """Leg lengths, angles and rates of either robot kind, by the shared engine
    (compiler.robots.leg_kinematics): RobotDesignError when a pose is out of reach (the idler
    loop's, or the Scott-Russell legs' 0 < |AC| < 2 l) or a group is singular there."""
    return _legs(_motion(robot, st, t=t))


def leg_accelerations(robot: Any, st: State, pdd: np.ndarray, phidd: R) -> R:
    """The legs' length accelerations rho-ddot (n, 3) along the motion."""
    mo = _motion(robot, st, pdd, phidd)
    return np.stack([mo.slider[f"slide{i}"][2] for i in (1, 2, 3)], axis=1)


def singularity(robot: Any, st: State, legs: Legs | None = None) -> R:
    """|det| of the 3x3 matrix of the legs' unit wrenches on the platform (force along
    u_i through C_i: (u_x, u_y, (C_i - P) x u_i / L)), L the platform's size: 0 where the
    leg lines meet at one point or are parallel."""
    k = leg_states(robot, st) if legs is None else legs
    u = np.exp(1j * k.theta)
    arm = k.c - st.p[:, None]
    size = max(abs(c) for c in robot.platform)
    m = np.stack([np.real(u), np.imag(u), np.imag(np.conj(arm) * u) / size], axis=-1)
    return np.abs(np.linalg.det(m))


def check_legs(
    robot: Any,
    traj: Trajectory,
    stroke: tuple[float, float],
    samples: int = 400,
    where: str = "trajectory",
) -> None:
    """RobotDesignError naming the waypoint segment and the time of the first sample
    where a pose is unreachable, a leg leaves `stroke` (min, max length, m) or the
    configuration is singular (all samples solved at once; the first failure reported)."""
    t = np.linspace(*traj.duration, samples)
    st, _, _ = traj.sample(t)
    seg = traj.segment(t)

    def at(i: int) -> str:
        k = int(seg[i])
        return f"{where}: segment from waypoint {k} to {k + 1}, t = {t[i]:.6g} s"

    reach: tuple[int, str] | None = None
    n = samples
    k: Legs | None
    k = None
    while n > 0 and k is None:  # each group reports its first bad sample: the earliest of all
        try:
            k = leg_states(robot, _first(st, n), t[:n])
        except _Unreachable as e:
            reach, n = (e.sample, str(e)), e.sample
    if k is not None and n > 0:
        out = (k.rho < stroke[0]) | (k.rho > stroke[1])
        det = singularity(robot, _first(st, n), k)
        bad_stroke = np.flatnonzero(out.any(axis=1))
        bad_det = np.flatnonzero(~(det >= SINGULAR_MARGIN))
        first = min([*bad_stroke[:1], *bad_det[:1]], default=None)
        if first is not None:
            i = int(first)
            if out[i].any():
                leg = int(np.argmax(out[i]))
                rho = float(k.rho[i, leg])
                raise TrajectoryError(
                    f"{at(i)}: leg {leg + 1} would be {rho:.6g} m long, outside its stroke "
                    f"{stroke[0]:.6g} .. {stroke[1]:.6g} m",
                    "stroke",
                    int(seg[i]),
                    float(t[i]),
                )
            raise TrajectoryError(
                f"{at(i)}: singular configuration (the leg lines meet at one point: wrench "
                f"determinant {det[i]:.3g} < {SINGULAR_MARGIN:g}); at phi = "
                f"{math.degrees(float(st.phi[i])):.6g} deg",
                "singular",
                int(seg[i]),
                float(t[i]),
            )
    if reach is not None:
        i, why = reach
        raise TrajectoryError(
            f"{at(i)}: unreachable pose: {why}", "reach", int(seg[i]), float(t[i])
        )


def _first(st: State, n: int) -> State:
    return State(st.p[:n], st.phi[:n], st.pd[:n], st.phid[:n])
