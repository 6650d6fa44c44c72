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
from compiler.ir.mechanism import IRError
from compiler.passes import arm_invariants as inv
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

    def verify(self) -> None:
        """The arm IR and every record present (compiler.passes.arm_invariants); a record only
        with the records before it."""
        arm = self.spec.arm
        arm.verify()
        chain = (self.model, self.statics, self.coupled, self.decoupling, self.design)
        present = [r is not None for r in chain]
        if present != sorted(present, reverse=True):
            raise IRError("arm state: a record is present only with the records before it")
        if self.model is not None:
            inv.verify_model(arm, self.model)
        if self.model is not None and self.statics is not None:
            inv.verify_statics(arm, self.model, self.statics)
        if self.model is not None and self.coupled is not None:
            inv.verify_coupled(arm, self.model, self.coupled)
        if self.model is not None and self.coupled is not None and self.decoupling is not None:
            inv.verify_decoupling(arm, self.model, self.coupled, self.decoupling)
        if self.decoupling is not None and self.design is not None:
            inv.verify_design(arm, self.decoupling, self.design)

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
