"""The serial-arm pipeline state: each pass adds its record (compiler.ir.arm_design) and
refuses to run before the records it needs."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from compiler.ir.arm_config import LoadedArmSpec
from compiler.ir.arm_design import (
    ArmDesign,
    CoupledModel,
    Decoupling,
    StaticBalance,
)
from compiler.passes.base import PassOrderError
from compiler.symbolic.arm import SymbolicArm


@dataclass(frozen=True)
class ArmState:
    spec: LoadedArmSpec
    model: SymbolicArm | None = None
    statics: StaticBalance | None = None
    coupled: CoupledModel | None = None
    decoupling: Decoupling | None = None
    design: ArmDesign | None = None
    seconds: dict[str, float] = field(default_factory=dict)

    def need_model(self) -> SymbolicArm:
        if self.model is None:
            raise PassOrderError("the arm model pass has not run")
        return self.model

    def need_statics(self) -> StaticBalance:
        if self.statics is None:
            raise PassOrderError("the static balancing pass has not run")
        return self.statics

    def need_coupled(self) -> CoupledModel:
        if self.coupled is None:
            raise PassOrderError("the disc coupling pass has not run")
        return self.coupled

    def need_decoupling(self) -> Decoupling:
        if self.decoupling is None:
            raise PassOrderError("the decoupling pass has not run")
        return self.decoupling


class ArmPass(Protocol):
    @property
    def name(self) -> str: ...

    def apply(self, state: ArmState) -> ArmState: ...
