"""The 3-RPR robot with an idler loop as a multibody model, one per design stage.

Tree: ground (welded to the world: its weld reaction is the shaking wrench) -> for each leg
the cylinder (revolute A_i) -> the rod (prismatic slide_i, actuated); ground -> link 5
(revolute E) -> link 6 (revolute F) -> platform (revolute P). The legs are cut at C_i (ball
constraints platform - rod), so every joint a counter-rotation is geared to (A_i, E, F,
P) is a tree coordinate. The original robot has no idler loop (the paper adds it with
the counterweights): its platform hangs from leg 1 at C_1, legs 2 and 3 are cut.
Counterweights are welded bodies; counter-rotations are disc bodies on an axle to their
carrier with a `drake:mimic` coupling (multiplier -1) to the joint they are geared to.
Posed at the initial platform pose (all coordinates zero).
"""

from __future__ import annotations

import numpy as np

from compiler.ir import names
from compiler.ir.multibody import MbJoint, MultibodySystem
from compiler.ir.multibody_builder import SystemBuilder
from compiler.robots.idler_loop import IdlerRobot, State, inverse

GROUND = "ground"
STAGES = ("original", "counterweights", "balanced")
EFFORT = 1000.0  # N, the legs' actuators (an effort limit only; the checks are kinematic)


def slide_joints() -> tuple[str, ...]:
    return tuple(f"slide{i + 1}" for i in range(3))


def build_system(
    robot: IdlerRobot,
    p0: complex,
    phi0: float,
    stage: str,
    values: dict[str, float],
    disc_mass: float = 0.1,
) -> MultibodySystem:
    """The robot of `stage` ('original', 'counterweights' or 'balanced') with the derived
    `values` (balance().values). Discs have `disc_mass` each (Drake needs a mass); the
    derivation must have counted the moving discs' masses (robot.disc_mass)."""
    if stage not in STAGES:
        raise ValueError(f"unknown stage {stage!r}")
    cw = stage != "original"
    discs = stage == "balanced"
    st = State(
        np.array([p0], np.complex128), np.array([phi0]), np.zeros(1, np.complex128), np.zeros(1)
    )
    k = inverse(robot, st)
    model = SystemBuilder(f"rpr3_idler_{stage}")

    def body(name: str, z: complex, yaw: float, mass: float, com: float, inertia: float) -> None:
        model.link(name, z, yaw, mass, (com, 0.0), inertia)

    def counterweight(carrier: str, z: complex, yaw: float, mass: float, index: int = 0) -> None:
        model.counterweight(names.counterweight_link(carrier, index), carrier, z, yaw, mass)

    def disc(name: str, carrier: str, z: complex, yaw: float, leader: str, axial: float) -> None:
        model.disc(name, carrier, z, yaw, disc_mass, axial, leader, -1.0)

    housing = robot.disc_mass if cw else 0.0  # the moving discs' housings (counted if cw)
    for i in range(3):
        th = float(k.theta[0, i])
        u = complex(np.exp(1j * th))
        a, c = robot.base[i], complex(k.c[0, i])
        cyl, rod = f"leg{i + 1}_cylinder", f"leg{i + 1}_rod"
        body(cyl, a, th, robot.link1.mass, robot.link1.com, robot.link1.inertia)
        model.joint(MbJoint(f"A{i + 1}", "revolute", GROUND, cyl))
        body(rod, c, th, robot.link2.mass, robot.link2.com, robot.link2.inertia)
        model.joint(
            MbJoint(
                f"slide{i + 1}", "prismatic", cyl, rod, axis=(1.0, 0.0, 0.0), effort_limit=EFFORT
            )
        )
        if cw:
            counterweight(cyl, a + robot.link1.cw * u, th, values["m_cw1"])
            counterweight(rod, c + robot.link2.cw * u, th, values["m_cw2"])
        if discs:
            disc(f"cr1_{i + 1}", GROUND, a, th, f"A{i + 1}", values["I_cr1"])
    t5, t6 = float(k.t5[0]), float(k.t6[0])
    e, f = robot.pivot_e, complex(k.f[0])
    l5, l6 = robot.link5, robot.link6
    u5, u6 = complex(np.exp(1j * t5)), complex(np.exp(1j * t6))
    idler = stage != "original"  # the original robot has no idler loop (section 3.1.2)
    if idler:
        body("link5", e, t5, l5.mass, l5.com * l5.length, l5.inertia)
        model.joint(MbJoint("E", "revolute", GROUND, "link5"))
        body("link6", f, t6, l6.mass, l6.com * l6.length, l6.inertia)
        model.joint(MbJoint("F", "revolute", "link5", "link6"))
    body("platform", p0, phi0, robot.platform_mass, 0.0, robot.platform_inertia)
    if idler:
        model.joint(MbJoint("P", "revolute", "link6", "platform"))
    else:  # the platform hangs from leg 1 at C_1; legs 2 and 3 are cut
        c1 = robot.platform[0]
        model.joint(
            MbJoint("C1", "revolute", "leg1_rod", "platform", origin=(c1.real, c1.imag, 0.0))
        )
    if cw:
        counterweight("link5", e + l5.cw * l5.length * u5, t5, values["m_cw5"])
        counterweight("link6", f + l6.cw * l6.length * u6, t6, values["m_cw6"])
    if discs:
        disc("cr2", "link6", p0, t6, "P", values["I_cr2"])
        disc("cr3", "link5", f, t5, "F", values["I_cr3"])
        disc("cr4", GROUND, e, t5, "E", values["I_cr4"])
    elif housing > 0:  # the counterweight stage keeps the housings' masses, no discs
        counterweight("link6", p0, t6, housing, 1)
        counterweight("link5", f, t5, housing, 1)
    if discs and abs(disc_mass - robot.disc_mass) > 1e-12 * max(disc_mass, 1.0):
        raise ValueError("the discs' mass must be the one the derivation counted")
    for i in range(0 if idler else 1, 3):
        model.closure(f"C{i + 1}", "platform", robot.platform[i], f"leg{i + 1}_rod", 0j)
    return model.build()
