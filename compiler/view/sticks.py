"""A stick figure for a model without illustration geometry (the robots' SDFormat files
carry inertia only): every body drawn in its own frame as bars between its attachment
points (its joint frames, the points of its ball constraints) and a ball at its centre of
mass whose volume is proportional to its mass. Fixed in the body frame, so the
animation moves it with the body's pose."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.verify.closure import read_constraints

R = NDArray[np.float64]
STICK_RGBA = (0.35, 0.38, 0.42, 1.0)
MASS_RGBA = (0.15, 0.15, 0.15, 1.0)


def attachment_points(plant: Any, instance: Any, sdf: str) -> dict[int, list[R]]:
    """Body index -> its attachment points in its own frame."""
    points: dict[int, list[R]] = {}

    def add(body: Any, p: R) -> None:
        pts = points.setdefault(int(body.index()), [])
        if all(np.linalg.norm(p - q) > 1e-9 for q in pts):
            pts.append(np.asarray(p, dtype=float))

    for index in plant.GetJointIndices(instance):
        joint = plant.get_joint(index)
        for frame in (joint.frame_on_parent(), joint.frame_on_child()):
            add(frame.body(), frame.GetFixedPoseInBodyFrame().translation())
    balls, _ = read_constraints(sdf)
    for b in balls:
        add(plant.GetBodyByName(b.body_a, instance), np.array(b.p_ap))
        add(plant.GetBodyByName(b.body_b, instance), np.array(b.p_bq))
    return points


def largest_mass(sdfs: list[str]) -> float:
    """The largest body mass in any of the models (the mass balls' common scale)."""
    from compiler.verify.file_check import load_plant

    out = 1e-9
    for sdf in sdfs:
        plant, instance = load_plant(sdf)
        for i in plant.GetBodyIndices(instance):
            m = plant.get_body(i).default_mass()
            if math.isfinite(m):
                out = max(out, m)
    return out


def draw_sticks(
    meshcat: Any, prefix: str, plant: Any, instance: Any, sdf: str, size: float, m_max: float
) -> list[tuple[str, Any]]:
    """The stick figure under `prefix`, mass balls scaled to `m_max`; returns (path, body)
    of every body drawn."""
    from pydrake.geometry import Cylinder, Rgba, Sphere

    ctx = plant.CreateDefaultContext()
    points = attachment_points(plant, instance, sdf)
    radius = 0.006 * size
    drawn = []
    for index in plant.GetBodyIndices(instance):
        body = plant.get_body(index)
        path = f"{prefix}/sticks/{body.name()}"
        pts = points.get(int(index), [])
        pairs = [(a, b) for i, a in enumerate(pts) for b in pts[i + 1 :]]
        if len(pts) > 4:  # a star from the centroid instead of every pair
            c = np.mean(pts, axis=0)
            pairs = [(c, p) for p in pts]
        for k, (a, b) in enumerate(pairs):
            d = b - a
            length = float(np.linalg.norm(d))
            if length < 1e-6:
                continue
            meshcat.SetObject(f"{path}/bar{k}", Cylinder(radius, length), Rgba(*STICK_RGBA))
            meshcat.SetTransform(f"{path}/bar{k}", pose((a + b) / 2, _z_to(d)))
        mass = body.default_mass()
        if math.isfinite(mass) and mass > 0:
            com = body.CalcCenterOfMassInBodyFrame(ctx)
            r = 0.03 * size * (mass / m_max) ** (1.0 / 3.0)
            meshcat.SetObject(f"{path}/mass", Sphere(max(r, 0.004 * size)), Rgba(*MASS_RGBA))
            meshcat.SetTransform(f"{path}/mass", pose(com))
        drawn.append((path, body))
    return drawn


def _z_to(d: R) -> Any:
    """The rotation taking +z to the direction of `d`."""
    from pydrake.math import RotationMatrix

    u = d / np.linalg.norm(d)
    yaw = math.atan2(u[1], u[0])
    pitch = math.acos(max(-1.0, min(1.0, float(u[2]))))
    return RotationMatrix.MakeZRotation(yaw).multiply(RotationMatrix.MakeYRotation(pitch))


def pose(p: Any, rot: Any = None) -> Any:
    """RigidTransform(rot, p) (identity rotation by default), p any 3-sequence."""
    import importlib

    math_: Any = importlib.import_module("pydrake.math")  # the stubs mistype arrays
    p = np.asarray(p, dtype=float)
    return math_.RigidTransform(p) if rot is None else math_.RigidTransform(rot, p)
