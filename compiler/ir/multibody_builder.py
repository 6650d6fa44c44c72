"""The assembly of a planar multibody model, shared by every lowering: the linkages'
(compiler.passes.lowering), and the Scott-Russell block's (compiler.block).

A model is assembled in emission order: the ground welded to the world (its weld reaction
is the shaking wrench), rigid links posed in the plane z = 0 (the planar scalar inertia as
the z moment), counterweights as bodies welded to their carrier, joints, counter-rotation
discs (a body on a revolute axle `<disc>__axle` to its carrier, coupled by `drake:mimic`
to the coordinate it is geared to) and loop closures (ball constraints at cut joints).
Names of the generated parts come from compiler.ir.names.
"""

from __future__ import annotations

from compiler.ir import names
from compiler.ir.mechanism import GROUND
from compiler.ir.multibody import (
    WORLD,
    Coupling,
    Inertia,
    LoopClosure,
    MbJoint,
    MultibodySystem,
    Pose,
    RigidBody,
    Role,
    Visual,
)


class SystemBuilder:
    """Collects the parts of one model; `build` verifies and returns it."""

    def __init__(self, name: str, ground: bool = True):
        """`ground`: begin with a massless ground body at the origin (else the caller adds
        it, as a link of role "ground"); the weld world -> ground comes first either way."""
        self.name = name
        self.bodies: list[RigidBody] = []
        if ground:
            self.bodies.append(
                RigidBody(GROUND, "ground", Pose(), 0.0, (0.0, 0.0, 0.0), Inertia.planar(0.0))
            )
        self.joints: list[MbJoint] = [MbJoint(names.WELD_JOINT, "weld", WORLD, GROUND)]
        self.couplings: list[Coupling] = []
        self.closures: list[LoopClosure] = []

    def link(
        self,
        name: str,
        z: complex,
        yaw: float,
        mass: float,
        com: tuple[float, float],
        inertia: float,
        visuals: tuple[Visual, ...] = (),
        role: Role = "link",
    ) -> None:
        """A rigid link, its frame at `z` turned by `yaw` at the reference configuration."""
        self.bodies.append(
            RigidBody(
                name,
                role,
                Pose.planar(z.real, z.imag, yaw),
                mass,
                (com[0], com[1], 0.0),
                Inertia.planar(inertia),
                visuals,
            )
        )

    def counterweight(
        self,
        name: str,
        carrier: str,
        z: complex,
        yaw: float,
        mass: float,
        inertia: float = 0.0,
        visuals: tuple[Visual, ...] = (),
    ) -> None:
        """A counterweight body `name` at `z`, welded to `carrier`."""
        self.bodies.append(
            RigidBody(
                name,
                "counterweight",
                Pose.planar(z.real, z.imag, yaw),
                mass,
                (0.0, 0.0, 0.0),
                Inertia.planar(inertia),
                visuals,
            )
        )
        self.joints.append(MbJoint(names.counterweight_weld(name), "weld", carrier, name))

    def joint(self, joint: MbJoint) -> None:
        self.joints.append(joint)

    def disc(
        self,
        name: str,
        carrier: str,
        z: complex,
        yaw: float,
        mass: float,
        axial: float,
        leader: str,
        multiplier: float,
        visuals: tuple[Visual, ...] = (),
        axle: str | None = None,
    ) -> None:
        """A counter-rotation: disc `name` on its axle to `carrier`, the axle's coordinate
        `multiplier` times `leader`'s."""
        self.bodies.append(
            RigidBody(
                name,
                "disc",
                Pose.planar(z.real, z.imag, yaw),
                mass,
                (0.0, 0.0, 0.0),
                Inertia.disc(axial),
                visuals,
            )
        )
        axle = axle or names.disc_axle(name)
        self.joints.append(MbJoint(axle, "revolute", carrier, name))
        self.couplings.append(Coupling(axle, leader, multiplier))

    def coupling(self, follower: str, leader: str, multiplier: float) -> None:
        """Joint `follower`'s coordinate `multiplier` times `leader`'s (drake:mimic)."""
        self.couplings.append(Coupling(follower, leader, multiplier))

    def closure(
        self, name: str, body_a: str, point_a: complex, body_b: str, point_b: complex
    ) -> None:
        """Cut joint `name`: point_a of body_a and point_b of body_b coincide."""
        self.closures.append(
            LoopClosure(
                name,
                body_a,
                (point_a.real, point_a.imag, 0.0),
                body_b,
                (point_b.real, point_b.imag, 0.0),
            )
        )

    def build(self) -> MultibodySystem:
        system = MultibodySystem(
            self.name,
            tuple(self.bodies),
            tuple(self.joints),
            tuple(self.couplings),
            tuple(self.closures),
        )
        system.verify()
        return system
