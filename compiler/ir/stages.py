"""Design stages: the designs a strategy produces on the way, in order.

A compile result holds an ordered tuple of named stages. The first is always the original
mechanism (decomposed, nothing added) and the last the fully balanced design; a strategy's
passes may add stages in between (`State.stages`), for example the design with its
counterweights only, before the counter-rotations that cancel the shaking moment (the
paper's Figs. 12 and 16 compare all three). Every stage is emitted as its own SDFormat
model `<name>.sdf`, simulated by plant.py and evaluated by `verify`; the balance criteria
compare the last stage with the first.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from compiler.ir.mechanism import IRError, Mechanism

ORIGINAL = "original"
COUNTERWEIGHTS = "counterweights"
BALANCED = "balanced"

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


@dataclass(frozen=True)
class Stage:
    name: str  # a lower-case identifier: the model name and file stem
    title: str  # for tables and plot legends
    mechanism: Mechanism

    @property
    def file(self) -> str:
        return stage_file(self.name)


def stage_file(name: str) -> str:
    return f"{name}.sdf"


def ordered(
    original: Mechanism, between: tuple[Stage, ...], balanced: Mechanism
) -> tuple[Stage, ...]:
    """original, the intermediate stages in the order the passes added them, balanced;
    names unique identifiers (IRError otherwise: a pass bug)."""
    stages = (
        Stage(ORIGINAL, "original", original),
        *between,
        Stage(BALANCED, "balanced", balanced),
    )
    names = [s.name for s in stages]
    if len(set(names)) != len(names):
        raise IRError(f"design stages repeat a name: {names}")
    for n in names:
        if not _NAME.match(n):
            raise IRError(f"design stage name {n!r} is not a lower-case identifier")
    for s in stages:
        if s.mechanism.inputs != original.inputs:
            raise IRError(f"design stage {s.name!r} does not share the original's inputs")
    return stages
