"""Page 1 of derivation.tex: the summary a reviewer signs off. What was balanced and how
(the strategy and its claims in words), the parts the balancing added (mass, own inertia,
the discs' gear ratios), the resulting shaking and input-torque figures, and the verdict
of the last `balance verify` of the directory (the file `verification.tex` it writes,
input when present: see compiler/verify/verdict.py)."""

from __future__ import annotations

import math

import numpy as np

from compiler.emit.report import CompileResultLike, changes
from compiler.emit.tex import Tex, number, unit
from compiler.ir.claims import (
    DECOUPLED_DYNAMICS,
    SHAKING_FORCE,
    SHAKING_MOMENT_ANY_MOTION,
    SHAKING_MOMENT_CONSTANT_SPEED,
)
from compiler.ir.mechanism import Mechanism
from compiler.kinematics import drive, solve
from compiler.model.dynamics import input_torques

CLAIM_WORDS = {
    SHAKING_FORCE: "no shaking force (the centre of mass of the moving parts stays still)",
    SHAKING_MOMENT_CONSTANT_SPEED: "no shaking moment while the input turns at constant speed",
    SHAKING_MOMENT_ANY_MOTION: "no shaking moment for any motion (the angular momentum is zero)",
    DECOUPLED_DYNAMICS: "decoupled dynamics: each joint torque drives its own joint only",
}

STRATEGY_WORDS = {
    "counterweights": "Counterweights on the moving links move the centre of mass of the "
    "mechanism to a point that stays still.",
    "given": "No synthesis: the design as built is checked.",
    "assur-rrr": "An added RRR group (two links and three revolute joints) and counterweights "
    "cancel the shaking force and, at constant input speed, the shaking moment.",
    "assur-rrp": "An added RRP group (a link, a slider and a guide) and counterweights cancel "
    "the shaking force and, at constant input speed, the shaking moment.",
    "counter-rotations": "Counterweights cancel the shaking force; counter-rotating discs, "
    "geared to the links, cancel the angular momentum and so the shaking moment.",
    "momentum": "The designer's counterweights, discs and chosen inertias, their unknown "
    "values solved so that the momentum of the mechanism meets the claims in every state.",
}

# page 1's verdict line, for the robot emitters that write their documents in Python (the
# derivation template family has it in templates/derivation_base.tex.j2): goes with them
VERDICT = (
    r"\IfFileExists{verification.tex}{\input{verification.tex}}{\textbf{Verification:} "
    r"not yet verified. Run \texttt{balance verify} on this directory; it writes the "
    r"verdict beside this file, and the next build of this document shows it here.}"
)


def _turn_inputs(mech: Mechanism, samples: int) -> np.ndarray:
    """The input values over one period, sampled uniformly (as the shaking table)."""
    turn = np.linspace(0.0, 2.0 * math.pi, samples, endpoint=False)
    if len(mech.inputs) == 1:
        direction = -1.0 if mech.input.speed < 0 else 1.0
        return np.asarray(mech.input.angle0 + direction * turn)
    t = turn / (2.0 * math.pi) * drive.period(mech).duration
    return np.asarray(drive.times_to_inputs(mech, t))


def _peak_torques(mech: Mechanism, theta: np.ndarray) -> list[float]:
    tau = input_torques(mech, solve(mech, theta))
    return [float(np.max(np.abs(tau[:, k]))) for k in range(tau.shape[1])]


def _effort(mech: Mechanism, joint: str) -> dict[str, object]:
    """What drives the input joint: a force (N) for a prismatic one, else a torque."""
    if mech.joint(joint).kind == "prismatic":
        return {"what": "force", "unit": unit("N")}
    return {"what": "torque", "unit": unit("N m")}


def _peak_driven(mech: Mechanism) -> list[float]:
    from compiler.model.dynamics import actuated_dynamics

    tau = actuated_dynamics(mech)[1]
    return [float(np.max(np.abs(tau[:, k]))) for k in range(tau.shape[1])]


def added_parts(result: CompileResultLike) -> list[dict[str, object]]:
    """Every part the balancing added: counterweights, links of an added group, discs."""
    b = result.balanced
    ch = changes(result.original, b)
    rows: list[dict[str, object]] = []
    for name in ch.added_bodies:
        body = b.body(name)
        rows.append(
            {
                "name": name,
                "kind": "added link",
                "on": "",
                "mass": number(body.mass),
                "inertia": number(body.inertia),
                "ratio": Tex("--"),
            }
        )
    for c in b.counterweights:
        rows.append(
            {
                "name": c.name,
                "kind": "counterweight",
                "on": c.body,
                "mass": number(c.mass),
                "inertia": number(c.inertia),
                "ratio": Tex("--"),
            }
        )
    for x in b.counter_rotations:
        rows.append(
            {
                "name": x.name,
                "kind": "disc",
                "on": x.carrier,
                "mass": number(x.mass),
                "inertia": number(x.inertia),
                "ratio": number(x.ratio),
            }
        )
    return rows


def summary(result: CompileResultLike, shaking: dict[str, object]) -> dict[str, object]:
    """The summary's context (Tex values are LaTeX, str values text)."""
    d = result.derivation
    parts = added_parts(result)
    samples = max(result.spec.verify.samples, 2)
    if result.original.drive is not None:  # along the trajectory's samples
        before, after = (_peak_driven(m) for m in (result.original, result.balanced))
    else:
        theta = _turn_inputs(result.original, samples)
        before = _peak_torques(result.original, theta)
        after = _peak_torques(result.balanced, theta)
    torques = [
        {
            "joint": inp.joint,
            **_effort(result.balanced, inp.joint),
            "original": number(o),
            "balanced": number(a),
            "ratio": number(a / o, 4) if o > 0 else Tex("--"),
        }
        for inp, o, a in zip(result.balanced.inputs, before, after, strict=True)
    ]
    ch = changes(result.original, result.balanced)
    return {
        "how": STRATEGY_WORDS.get(d.strategy, ""),
        "claims": [CLAIM_WORDS[c] for c in d.claims if c in CLAIM_WORDS],
        "parts": parts,
        "added_mass": number(sum(float(_mass(result.balanced, p)) for p in parts)),
        "modified": ", ".join(ch.modified_bodies),
        "torques": torques,
        "rows": shaking["rows"],
    }


def _mass(mech: Mechanism, part: dict[str, object]) -> float:
    name = str(part["name"])
    if part["kind"] == "added link":
        return mech.body(name).mass
    if part["kind"] == "counterweight":
        return next(c.mass for c in mech.counterweights if c.name == name)
    return next(x.mass for x in mech.counter_rotations if x.name == name)
