"""Compile a robot spec: the robot, the trajectory checked pose by pose, the balancing
derived from the momentum, the design stages and the tabulated drive of the legs."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from compiler.ir.multibody import MultibodySystem
from compiler.robots.idler_loop import (
    IdlerLink,
    IdlerRobot,
    LegLink,
    RobotDesignError,
    State,
    balance,
)
from compiler.robots.idler_model import STAGES, build_system
from compiler.robots.scott_russell_legs import ScottRusselRobot
from compiler.robots.scott_russell_legs import balance as sr_balance
from compiler.robots.scott_russell_model import build_sr_system
from compiler.robots.trajectory import (
    Trajectory,
    TrajectoryError,
    Waypoint,
    check_legs,
    leg_accelerations,
    leg_states,
)
from compiler.spec.robot import IdlerLinkSpec, LoadedRobot, triangle

R = np.ndarray


@dataclass(frozen=True)
class TabulatedLegs:
    t: R  # (n,)
    travel: R  # (n, 3) slide coordinates (leg length - initial length)
    rate: R
    accel: R
    rho0: R  # (3,) initial leg lengths


@dataclass(frozen=True)
class CompiledRobot:
    loaded: LoadedRobot
    robot: IdlerRobot | ScottRusselRobot
    trajectory: Trajectory
    values: dict[str, float]  # 12 significant digits
    residual: float
    values_massless_discs: dict[str, float]  # the same robot with massless discs (the paper's)
    systems: dict[str, MultibodySystem]  # by stage, in order
    drive: TabulatedLegs


def _idler_link(x: IdlerLinkSpec, cw: float) -> IdlerLink:
    return IdlerLink(mass=x.mass, inertia=x.inertia, length=x.length, com=x.com, cw=cw)


def sr_robot_of(lr: LoadedRobot) -> ScottRusselRobot:
    r, b = lr.spec.robot, lr.spec.balance
    cw, sr = b.counterweights, r.scott_russell
    assert sr is not None and cw.link1 is not None and cw.link2 is not None  # the loader
    l3 = 1.0  # the leg's positions are given in metres: r3, r4 are metres / l3 with l3 = 1
    return ScottRusselRobot(
        base=triangle(r.base),
        platform=triangle(r.platform),
        link=sr.length,
        l3=l3,
        m=(sr.link1.mass, sr.link2.mass, r.leg.rod.mass, r.leg.cylinder.mass),
        inertia=(sr.link1.inertia or 0.0, r.leg.rod.inertia, r.leg.cylinder.inertia),
        r=(sr.link1.com, sr.link2.com, r.leg.rod.com / l3, r.leg.cylinder.com / l3),
        rcw=(cw.link1, cw.link2, cw.rod / l3, cw.cylinder / l3),
        platform_mass=r.platform.mass,
        platform_inertia=r.platform.inertia,
        elbow=float(sr.elbow),
    )


def robot_of(lr: LoadedRobot) -> IdlerRobot | ScottRusselRobot:
    if lr.spec.balance.strategy == "scott-russell-legs":
        return sr_robot_of(lr)
    r, b = lr.spec.robot, lr.spec.balance
    cw = b.counterweights
    assert r.idler is not None and cw.link5 is not None and cw.link6 is not None
    return IdlerRobot(
        base=triangle(r.base),
        platform=triangle(r.platform),
        link1=LegLink(r.leg.cylinder.mass, r.leg.cylinder.inertia, r.leg.cylinder.com, cw.cylinder),
        link2=LegLink(r.leg.rod.mass, r.leg.rod.inertia, r.leg.rod.com, cw.rod),
        platform_mass=r.platform.mass,
        platform_inertia=r.platform.inertia,
        pivot_e=complex(*r.idler.pivot),
        link5=_idler_link(r.idler.link5, cw.link5),
        link6=_idler_link(r.idler.link6, cw.link6),
        elbow=float(r.idler.elbow),
        disc_mass=b.disc_mass,
    )


def _trajectory(lr: LoadedRobot) -> Trajectory:
    return Trajectory(
        tuple(Waypoint(w.t, w.x, w.y, w.phi) for w in lr.spec.robot.trajectory.waypoints)
    )


def compile_robot(lr: LoadedRobot) -> CompiledRobot:
    robot, tr = robot_of(lr), _trajectory(lr)
    stroke = (lr.spec.robot.leg.stroke[0], lr.spec.robot.leg.stroke[1])
    n = lr.spec.robot.trajectory.samples
    try:
        check_legs(robot, tr, stroke, samples=max(n, 400))
    except TrajectoryError as e:
        at_start = e.t <= tr.waypoints[e.segment].t
        fld = {
            "reach": f"robot.trajectory.waypoints[{e.segment + (0 if at_start else 1)}]",
            "stroke": "robot.leg.stroke",
            "singular": f"robot.trajectory.waypoints[{e.segment}].phi",
        }[e.kind]
        raise lr.error(fld, str(e)) from None
    w0 = tr.waypoints[0]
    p0, phi0 = complex(w0.x, w0.y), w0.phi
    sr = isinstance(robot, ScottRusselRobot)
    fields = (
        {
            "m_cw1": "link1",
            "m_cw2": "link2",
            "m_cw3": "rod",
            "m_cw4": "cylinder",
            "I_S2": "link1",
        }
        if sr
        else {"m_cw1": "cylinder", "m_cw2": "rod", "m_cw5": "link5", "m_cw6": "link6"}
    )
    try:
        if isinstance(robot, ScottRusselRobot):
            b_sr = sr_balance(robot, p0, phi0, n=64)
            raw, residual = b_sr.values, b_sr.residual
            massless = raw  # its discs sit on the base: their mass does not move
        else:
            b_il = balance(robot, p0, phi0, n=64, seed=7)
            raw, residual = b_il.values, b_il.residual
            massless = balance(replace(robot, disc_mass=0.0), p0, phi0, n=64, seed=7).values
    except RobotDesignError as e:
        name = str(e).split(" ", 1)[0]
        fld = f"balance.counterweights.{fields[name]}" if name in fields else "balance.strategy"
        raise lr.error(fld, str(e)) from None
    values = {k: _rounded(v) for k, v in raw.items()}
    dm = lr.spec.balance.disc_mass
    systems = {
        s: (
            build_sr_system(robot, p0, phi0, s, values, dm)
            if isinstance(robot, ScottRusselRobot)
            else build_system(robot, p0, phi0, s, values, dm)
        )
        for s in STAGES
    }
    t = np.linspace(*tr.duration, n)
    st, pdd, phidd = tr.sample(t)
    k = leg_states(robot, st)
    k0 = leg_states(
        robot,
        State(np.array([p0]), np.array([phi0]), np.zeros(1, np.complex128), np.zeros(1)),
    )
    acc = leg_accelerations(robot, st, pdd, phidd)
    drive = TabulatedLegs(
        _rounded_array(t),
        _rounded_array(k.rho - k0.rho[0]),
        _rounded_array(k.rhod),
        _rounded_array(acc),
        k0.rho[0],
    )
    return CompiledRobot(
        lr,
        robot,
        tr,
        values,
        residual,
        {k: _rounded(v) for k, v in massless.items()},
        systems,
        drive,
    )


def _rounded(x: float, digits: int = 12) -> float:
    """12 significant digits: the solve is exact to ~1e-15, so the emitted numbers do not
    change between machines; a magnitude below 1e-12 of the unknowns' scale is 0."""
    return 0.0 if abs(x) < 1e-13 else float(f"{x:.{digits}g}")


def _rounded_array(a: np.ndarray) -> np.ndarray:
    return np.vectorize(lambda v: float(f"{v:.12g}") if abs(v) > 1e-15 else 0.0)(a)
