"""Inverse kinematics of the robots through the shared engine (compiler.kinematics.inverse).

Each robot's kinematic structure is a planar Mechanism IR: the ground (base pivots A_i, the
idler's pivot E), the platform (its joints C_i at c_i, its reference point P at the origin),
per leg a cylinder pinned at A_i with the rod sliding in it along the leg and pinned to the
platform at C_i (an RPR group), and either the idler chain E-F-P (an RRR group: link 5 from
E, link 6 to P) or per leg the Scott-Russell links A_i-B_i-C_i (an RRR group: link 1 from
A_i, link 2 to C_i). A prescribed platform pose decomposes the robot into these groups from
the ground and the platform, so `inverse` solves it in closed form: every body's angle, rate
and acceleration, the slides' lengths and rates, and an InverseFailure (unreachable,
singular: naming the sample and its time) where a group cannot close or is singular.

The masses of this IR are placeholders (1 kg, no inertia): the momentum is assembled by
idler_loop and scott_russell_legs from the motion, with the design's own parameters.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np

from compiler.ir.mechanism import GROUND, AssemblyHint, Body, InputMotion, Joint, Mechanism
from compiler.kinematics.inverse import InverseFailure, Target, inverse
from compiler.kinematics.motion import Motion

PLATFORM = "platform"


def _c(z: complex) -> tuple[float, float]:
    return (float(z.real), float(z.imag))


def _body(name: str, points: tuple[tuple[str, complex], ...]) -> Body:
    return Body(name, 1.0, (0.0, 0.0), 0.0, tuple((n, _c(z)) for n, z in points))


@cache
def robot_mechanism(robot: Any) -> Mechanism:
    """The kinematic structure of an IdlerRobot or a ScottRusselRobot (cached per robot)."""
    from compiler.robots.scott_russell_legs import ScottRusselRobot

    sr = isinstance(robot, ScottRusselRobot)
    ground_points = [(f"A{i + 1}", a) for i, a in enumerate(robot.base)]
    if not sr:
        ground_points.append(("E", robot.pivot_e))
    platform_points = [(f"C{i + 1}", c) for i, c in enumerate(robot.platform)]
    platform_points.append(("P", 0j))
    bodies = [_body(GROUND, tuple(ground_points)), _body(PLATFORM, tuple(platform_points))]
    joints: list[Joint] = []
    inputs: list[InputMotion] = []
    hints: list[AssemblyHint] = []
    for i in range(1, 4):
        bodies += [_body(f"cylinder{i}", (("A", 0j),)), _body(f"rod{i}", (("C", 0j),))]
        joints += [
            Joint(f"A{i}", "revolute", GROUND, f"A{i}", f"cylinder{i}", "A"),
            Joint(f"slide{i}", "prismatic", f"cylinder{i}", "A", f"rod{i}", "C", 0.0),
            Joint(f"C{i}", "revolute", f"rod{i}", "C", PLATFORM, f"C{i}"),
        ]
        inputs.append(InputMotion(f"slide{i}", f"rod{i}", 0.0, 0.0))
        hints.append(AssemblyHint(f"slide{i}", 1))  # the rod's C_i ahead of A_i: rho > 0
        if sr:
            ln = robot.link
            bodies += [
                _body(f"link1_{i}", (("A", 0j), ("B", complex(ln)))),
                _body(f"link2_{i}", (("B", 0j), ("C", complex(ln)))),
            ]
            joints += [
                Joint(f"A{i}_sr", "revolute", GROUND, f"A{i}", f"link1_{i}", "A"),
                Joint(f"B{i}", "revolute", f"link1_{i}", "B", f"link2_{i}", "B"),
                Joint(f"C{i}_sr", "revolute", f"link2_{i}", "C", PLATFORM, f"C{i}"),
            ]
            # link 1 at theta + beta, beta = elbow * acos(|AC| / 2 l): B left of A -> C
            hints.append(AssemblyHint(f"B{i}", int(robot.elbow), (f"A{i}_sr", f"C{i}_sr")))
    if not sr:
        l5, l6 = robot.link5.length, robot.link6.length
        bodies += [
            _body("link5", (("E", 0j), ("F", complex(l5)))),
            _body("link6", (("F", 0j), ("P", complex(l6)))),
        ]
        joints += [
            Joint("E", "revolute", GROUND, "E", "link5", "E"),
            Joint("F", "revolute", "link5", "F", "link6", "F"),
            Joint("P", "revolute", "link6", "P", PLATFORM, "P"),
        ]
        # theta6 - theta5 = elbow * acos(...): F right of E -> P for elbow = +1
        hints.append(AssemblyHint("F", -int(robot.elbow), ("E", "P")))
    m = Mechanism("robot", tuple(bodies), tuple(joints), tuple(inputs), assembly=tuple(hints))
    m.verify()
    return m


def platform_motion(
    robot: Any,
    p: np.ndarray,
    phi: np.ndarray,
    pd: np.ndarray,
    phid: np.ndarray,
    pdd: np.ndarray | None = None,
    phidd: np.ndarray | None = None,
    t: np.ndarray | None = None,
) -> Motion:
    """Every body of the robot with its platform at pose (p, phi), twist (pd, phid) and,
    when given, acceleration (pdd, phidd); samples timed `t` (default 0, 1, ...) for the
    messages. Raises InverseFailure (unreachable or singular, naming the sample)."""
    n = int(np.shape(p)[0])
    times = np.arange(n, dtype=float) if t is None else np.asarray(t, dtype=float)
    target = Target(
        PLATFORM,
        times,
        np.asarray(p, dtype=complex),
        angle=np.asarray(phi, dtype=float),
        velocity=np.asarray(pd, dtype=complex),
        acceleration=None if pdd is None else np.asarray(pdd, dtype=complex),
        omega=np.asarray(phid, dtype=float),
        alpha=None if phidd is None else np.asarray(phidd, dtype=float),
    )
    return inverse(robot_mechanism(robot), target).motion


__all__ = ["InverseFailure", "platform_motion", "robot_mechanism"]
