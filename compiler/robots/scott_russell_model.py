"""The 3-RPR with Scott-Russell legs as multibody models, one per design stage.

Per leg: ground -> cylinder (revolute A_i) -> piston (prismatic slide_i, actuated); the
added Scott-Russell links ground -> link 1 (revolute SR_A_i, coaxial with A_i) -> link 2
(revolute B_i), cut at C_i against the piston (a ball constraint). The platform hangs
from leg 1's piston at C_1; legs 2 and 3 are cut at C_i. Counterweights are welded
bodies; the counter-rotation of each leg is a disc on an axle to the ground at A_i with a
`drake:mimic` coupling (multiplier -1) to joint A_i. The original robot is the bare 3-RPR
(no Scott-Russell links, no counterweights). Posed at the initial platform pose.
"""

from __future__ import annotations

import numpy as np

from compiler.ir import names
from compiler.ir.multibody import MbJoint, MultibodySystem
from compiler.ir.multibody_builder import SystemBuilder
from compiler.robots.idler_loop import State
from compiler.robots.scott_russell_legs import ScottRusselRobot, legs

GROUND = "ground"
STAGES = ("original", "counterweights", "balanced")
EFFORT = 1000.0  # N


def build_sr_system(
    robot: ScottRusselRobot,
    p0: complex,
    phi0: float,
    stage: str,
    values: dict[str, float],
    disc_mass: float = 0.1,
) -> MultibodySystem:
    if stage not in STAGES:
        raise ValueError(f"unknown stage {stage!r}")
    modified = stage != "original"
    discs = stage == "balanced"
    st = State(
        np.array([p0], np.complex128), np.array([phi0]), np.zeros(1, np.complex128), np.zeros(1)
    )
    k = legs(robot, st)
    model = SystemBuilder(f"rpr3_scott_russell_{stage}")

    def body(name: str, z: complex, yaw: float, mass: float, com: float, inertia: float) -> None:
        model.link(name, z, yaw, mass, (com, 0.0), inertia)

    def counterweight(carrier: str, z: complex, yaw: float, mass: float) -> None:
        if mass != 0.0:
            model.counterweight(names.counterweight_link(carrier, 0), carrier, z, yaw, mass)

    m1, m2, m3, m4 = robot.m
    i1, i3, i4 = robot.inertia
    r1, r2, r3, r4 = robot.r
    c1, c2, c3, c4 = robot.rcw
    for i in range(3):
        n = i + 1
        a, c = robot.base[i], complex(k.c[0, i])
        th, beta = float(k.theta[0, i]), float(k.beta[0, i])
        u = complex(np.exp(1j * th))
        cyl, pis = f"leg{n}_cylinder", f"leg{n}_piston"
        body(cyl, a, th, m4, r4 * robot.l3, i4)
        model.joint(MbJoint(f"A{n}", "revolute", GROUND, cyl))
        body(pis, c, th, m3, r3 * robot.l3, i3)
        model.joint(
            MbJoint(f"slide{n}", "prismatic", cyl, pis, axis=(1.0, 0.0, 0.0), effort_limit=EFFORT)
        )
        if modified:
            counterweight(cyl, a + c4 * robot.l3 * u, th, values["m_cw4"])
            counterweight(pis, c + c3 * robot.l3 * u, th, values["m_cw3"])
            t1, t2 = th + beta, th - beta
            e1 = robot.link * complex(np.exp(1j * t1))
            b = a + e1
            l1, l2 = f"leg{n}_sr1", f"leg{n}_sr2"
            body(l1, a, t1, m1, r1 * robot.link, i1)
            model.joint(MbJoint(f"SR_A{n}", "revolute", GROUND, l1))
            body(l2, b, t2, m2, r2 * robot.link, values["I_S2"])
            model.joint(MbJoint(f"B{n}", "revolute", l1, l2, origin=(0.0, 0.0, 0.0)))
            counterweight(l1, a + c1 * e1, t1, values["m_cw1"])
            counterweight(l2, b + c2 * robot.link * complex(np.exp(1j * t2)), t2, values["m_cw2"])
            model.closure(f"SR_C{n}", l2, complex(robot.link), pis, 0j)
        if discs:
            model.disc(f"cr{n}", GROUND, a, th, disc_mass, values["I_cr"], f"A{n}", -1.0)
    body("platform", p0, phi0, robot.platform_mass, 0.0, robot.platform_inertia)
    cp1 = robot.platform[0]
    model.joint(
        MbJoint("C1", "revolute", "leg1_piston", "platform", origin=(cp1.real, cp1.imag, 0.0))
    )
    for i in (1, 2):
        model.closure(f"C{i + 1}", "platform", robot.platform[i], f"leg{i + 1}_piston", 0j)
    return model.build()
