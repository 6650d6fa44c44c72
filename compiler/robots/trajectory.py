"""Platform trajectories of a planar parallel robot and their inverse kinematics.

A trajectory is a list of waypoints (x, y, phi) reached at given times; between two
waypoints the pose moves along the straight line (and the rotation) under the fifth-order
polynomial law of Briot & Arakelian's eqs. (70)-(71), s(tau) = 10 tau^3 - 15 tau^4 +
6 tau^5 with tau = (t - t_k) / (t_{k+1} - t_k): zero velocity and acceleration at every
waypoint. The paper's trajectory is the two-waypoint case.

`check_legs` walks the inverse kinematics along the samples and names the first waypoint
segment and time where a pose is out of the idler's reach, a leg leaves its stroke, or the
legs' lines meet at one point (a singular configuration of the 3-RPR with actuated
prismatic joints: the legs' forces cannot resist a platform rotation about that point).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.robots.idler_loop import RobotDesignError, State, inverse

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


def leg_states(robot: Any, st: State) -> Legs:
    """Leg lengths, angles and rates of either robot kind (RobotDesignError when a pose is
    out of reach: the idler loop's reach, or the Scott-Russell legs' 0 < |AC| < 2 l)."""
    from compiler.robots.scott_russell_legs import ScottRusselRobot, legs

    if isinstance(robot, ScottRusselRobot):
        k = legs(robot, st)
        d = k.c - k.a[None, :]
        rho = np.abs(d)
        u = d / rho
        return Legs(rho, np.real(np.conj(u) * k.cd), k.theta, k.thetad, k.c)
    ki = inverse(robot, st)
    return Legs(ki.rho, ki.rhod, ki.theta, ki.thetad, ki.c)


def leg_accelerations(robot: Any, st: State, pdd: np.ndarray, phidd: R) -> R:
    """The legs' length accelerations rho-ddot (n, 3) along the motion."""
    k = leg_states(robot, st)
    c = np.array(robot.platform)[None, :]
    rot = np.exp(1j * st.phi)[:, None]
    cdd = pdd[:, None] + (1j * phidd[:, None] - st.phid[:, None] ** 2) * rot * c
    u = np.exp(1j * k.theta)
    return np.real(np.conj(u) * cdd) + k.rho * k.thetad**2


def singularity(robot: Any, st: State) -> R:
    """|det| of the 3x3 matrix of the legs' unit wrenches on the platform (force along
    u_i through C_i: (u_x, u_y, (C_i - P) x u_i / L)), L the platform's size: 0 where the
    leg lines meet at one point or are parallel."""
    k = leg_states(robot, st)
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
    configuration is singular."""
    t = np.linspace(*traj.duration, samples)
    for tn in t:
        st, _, _ = traj.sample(np.array([tn]))
        k_seg = int(traj.segment(np.array([tn]))[0])
        at = f"{where}: segment from waypoint {k_seg} to {k_seg + 1}, t = {tn:.6g} s"
        try:
            k = leg_states(robot, st)
        except RobotDesignError as e:
            raise TrajectoryError(f"{at}: unreachable pose: {e}", "reach", k_seg, tn) from None
        for i in range(3):
            rho = float(k.rho[0, i])
            if not stroke[0] <= rho <= stroke[1]:
                raise TrajectoryError(
                    f"{at}: leg {i + 1} would be {rho:.6g} m long, outside its stroke "
                    f"{stroke[0]:.6g} .. {stroke[1]:.6g} m",
                    "stroke",
                    k_seg,
                    tn,
                )
        d = float(singularity(robot, st)[0])
        if d < SINGULAR_MARGIN:
            raise TrajectoryError(
                f"{at}: singular configuration (the leg lines meet at one point: wrench "
                f"determinant {d:.3g} < {SINGULAR_MARGIN:g}); at phi = "
                f"{math.degrees(float(st.phi[0])):.6g} deg",
                "singular",
                k_seg,
                tn,
            )
