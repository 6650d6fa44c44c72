"""Counter-rotation discs along a solved motion: the momentum model's inertial quantities
and input torque include them (compiler.kinematics.discs, compiler.model.dynamics); the names
here are the ones the counter-rotation passes and their tests use."""

from __future__ import annotations

from compiler.kinematics.discs import DiscMotion, disc_motion
from compiler.model.dynamics import inertial, input_torque

inertial_with_discs = inertial
input_torque_with_discs = input_torque

__all__ = ["DiscMotion", "disc_motion", "inertial_with_discs", "input_torque_with_discs"]
