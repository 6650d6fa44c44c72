"""Topology pass: mobility (Grubler-Kutzbach: one degree of freedom per input) and
decomposition into the input links and class-two Assur groups (dyads: RRR, RRP, RPR), in
solving order, with each loop's assembly mode taken from the spec's `assembly:` section.

A mechanism driven by a prescribed pose of an output body (`mechanism.drive`) is decomposed
from the ground and that body instead (its groups then hold every joint, the actuated ones
too: their travel follows from the pose, kinematics/trajectory.py)."""

from __future__ import annotations

from dataclasses import dataclass, replace

from compiler.errors import DesignError, Diagnostic
from compiler.ir.mechanism import GROUND, Mechanism
from compiler.kinematics.decompose import find_groups
from compiler.passes.base import PassOrderError, State


def decompose(mech: Mechanism) -> Mechanism:
    """The mechanism with its dyads, solved from the ground and the input links: one input
    per degree of freedom, each a joint to ground (so every input body is known)."""
    if mech.drive is not None:
        return _decompose_driven(mech)
    n, j = len(mech.bodies), len(mech.joints)
    m = len(mech.inputs)
    if mech.mobility != m:
        need = "one input needs M = 1" if m == 1 else f"{m} inputs need M = {m}"
        raise DesignError(
            [
                mech.diagnostic(
                    "mechanism.joints",
                    f"mobility (Grubler-Kutzbach) M = 3(n - 1) - 2j = 3({n} - 1) - 2*{j} = "
                    f"{mech.mobility}; a linkage with {need}",
                )
            ]
        )
    prismatic = [i.joint for i in mech.inputs if mech.joint(i.joint).kind != "revolute"]
    if prismatic:
        raise DesignError(
            [
                mech.diagnostic(
                    "mechanism.inputs",
                    f"prismatic inputs ({', '.join(prismatic)}) are solved from a prescribed "
                    "output pose (inverse kinematics), not by the forward decomposition",
                )
            ]
        )
    known = {GROUND, *(i.body for i in mech.inputs)}
    used = set(mech.input_joints)
    dyads, problems = find_groups(mech, known, used)
    if problems:
        return _fail(problems)
    return replace(mech, dyads=tuple(dyads))


def _decompose_driven(mech: Mechanism) -> Mechanism:
    assert mech.drive is not None
    n, j, out = len(mech.bodies), len(mech.joints), mech.drive.body
    m = len(mech.inputs)
    if mech.mobility != m:
        raise DesignError(
            [
                mech.diagnostic(
                    "mechanism.joints",
                    f"mobility (Grubler-Kutzbach) M = 3(n - 1) - 2j = 3({n} - 1) - 2*{j} = "
                    f"{mech.mobility}; a mechanism whose output pose (x, y, phi) is prescribed "
                    f"and reached by {m} actuated joints needs M = {m}",
                )
            ]
        )
    dyads, problems = find_groups(mech, {GROUND, out}, set(), f"the ground, the driven body {out}")
    if problems:
        return _fail(problems)
    return replace(mech, dyads=tuple(dyads))


def _fail(problems: list[Diagnostic]) -> Mechanism:
    raise DesignError(problems)


@dataclass(frozen=True)
class TopologyPass:
    name: str = "topology"

    def apply(self, state: State) -> State:
        if state.mechanism.dyads:
            raise PassOrderError("topology pass ran twice")
        return replace(state, mechanism=decompose(state.mechanism))
