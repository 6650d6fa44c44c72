"""Topology pass: mobility (Grubler-Kutzbach: one degree of freedom per input) and
decomposition into the input links and class-two Assur groups (dyads: RRR, RRP, RPR), in
solving order, with each loop's assembly mode taken from the spec's `assembly:` section."""

from __future__ import annotations

from dataclasses import dataclass, replace

from compiler.errors import DesignError, Diagnostic
from compiler.ir.mechanism import GROUND, Mechanism
from compiler.kinematics.decompose import find_groups
from compiler.passes.base import PassOrderError, State


def decompose(mech: Mechanism) -> Mechanism:
    """The mechanism with its dyads, solved from the ground and the input links: one input
    per degree of freedom, each a joint to ground (so every input body is known)."""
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


def _fail(problems: list[Diagnostic]) -> Mechanism:
    raise DesignError(problems)


@dataclass(frozen=True)
class TopologyPass:
    name: str = "topology"

    def apply(self, state: State) -> State:
        if state.mechanism.dyads:
            raise PassOrderError("topology pass ran twice")
        return replace(state, mechanism=decompose(state.mechanism))
