"""Strategy `given` on a mechanism driven by a prescribed output pose (a planar parallel
robot): the design as built, evaluated numerically along the trajectory's check samples.

The mass moment M r_G of a mechanism whose output pose (x, y, phi) is prescribed is a
function of the pose; it stays fixed for every motion (force balance) when its partial
derivatives with respect to x, y and phi vanish at every pose. They are the linear momentum
of the motion at unit output twist (kinematics/trajectory.unit_twists), so the design table
lists their largest magnitude over the trajectory, with the peak shaking force along it."""

from __future__ import annotations

import numpy as np

from compiler.ir.derivation import Derivation, DesignValue, Step
from compiler.ir.mechanism import Mechanism
from compiler.kinematics.trajectory import follow, output_size, unit_twists
from compiler.model.dynamics import inertial


def given_counterweight_values(mech: Mechanism) -> list[DesignValue]:
    """The design record's rows of the counterweights a design carries as given (strategy
    `given`, with a crank or a trajectory drive)."""
    return [
        DesignValue(
            f"counterweight.{c.body}.mass",
            c.mass,
            "kg",
            f"mass of the counterweight on {c.body} (given)",
        )
        for c in mech.counterweights
    ]


def evaluate_driven(mech: Mechanism) -> Derivation:
    assert mech.drive is not None
    d = mech.drive
    size = output_size(mech)
    partials = [inertial(mech, sol.motion).momentum for sol in unit_twists(mech)]
    scale = (1.0, 1.0, size)  # the third twist turns at 1/L rad/s: per rad, times L
    units = ("kg", "kg", "kg m")
    results = [
        DesignValue(
            f"unbalance.{q}",
            float(np.max(np.abs(p))) * k,
            unit,
            f"largest |partial derivative of the mass moment with respect to the output's {q}| "
            "over the trajectory",
        )
        for q, p, k, unit in zip(("x", "y", "phi"), partials, scale, units, strict=True)
    ]
    force = inertial(mech, follow(mech).motion).force
    results.append(
        DesignValue(
            "shaking_force.peak",
            float(np.max(np.abs(force))),
            "N",
            "peak shaking force along the trajectory",
        )
    )
    results += given_counterweight_values(mech)
    steps = (
        Step(
            "Motion along the trajectory",
            f"The pose of {d.body} is prescribed at {d.samples} times from "
            f"{d.start:g} s to {d.end:g} s; every other body follows from the ground and "
            f"{d.body} through the Assur groups, in closed form.",
        ),
        Step(
            "Partial derivatives of the mass moment",
            "The mass moment `M r_G` depends on the pose `(x, y, phi)` only; its partial "
            "derivatives are the linear momentum of the motion at unit output twist. The "
            "design is force-balanced when all three vanish at every pose; their largest "
            "magnitudes over the trajectory are listed in the design table.",
        ),
    )
    return Derivation(
        strategy="given",
        summary="Check of a design as built (no synthesis), along the prescribed trajectory.",
        symbols=(),
        steps=steps,
        results=tuple(results),
    )
