"""The compile pipeline: spec -> IR -> passes (verified after each) -> artifacts."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, TypeVar, cast, overload

from compiler.errors import DesignError
from compiler.ir.arm_config import LoadedArmSpec
from compiler.ir.claims import Claim
from compiler.ir.config import LoadedSpec
from compiler.ir.derivation import Derivation
from compiler.ir.mechanism import IRError, Mechanism
from compiler.ir.multibody import MultibodySystem
from compiler.ir.simulation import SimulationChoices
from compiler.ir.stages import Stage, ordered
from compiler.passes.arm_state import ArmState
from compiler.passes.assembly import AssemblyPass
from compiler.passes.base import Pass, State
from compiler.passes.topology import TopologyPass

if TYPE_CHECKING:
    from compiler.passes.arm_state import ArmPass


@dataclass(frozen=True)
class CompileResult:
    spec: LoadedSpec
    original: Mechanism  # decomposed (dyads set), no counterweights
    balanced: Mechanism  # the same plus the balancing elements
    derivation: Derivation
    simulation: SimulationChoices  # the simulation pass's choices (compiler/passes/simulation)
    intermediate: tuple[Stage, ...] = ()  # stages the strategy's passes added in between

    @property
    def stages(self) -> tuple[Stage, ...]:
        """Every design stage in order: original, the intermediate ones, balanced."""
        return ordered(self.original, self.intermediate, self.balanced)

    def stage(self, name: str) -> Mechanism:
        for s in self.stages:
            if s.name == name:
                return s.mechanism
        raise KeyError(name)


@dataclass(frozen=True)
class ArmCompileResult:
    """A serial arm's design: every pass's record (compiler.ir.arm_design) and the two
    multibody systems the emitters print."""

    spec: LoadedArmSpec
    state: ArmState
    original: MultibodySystem
    balanced: MultibodySystem
    claims: tuple[Claim, ...]


AnyResult = CompileResult | ArmCompileResult


def strategy_passes(spec: LoadedSpec) -> tuple[Pass, ...]:
    """The synthesis passes of the spec's balancing strategy (compiler/passes/registry.py)."""
    from compiler.passes.registry import strategy

    factory = cast(Any, strategy(spec.balance.strategy).passes)
    return cast(tuple[Pass, ...], factory(spec, run))


def compile_arm(spec: LoadedArmSpec) -> ArmCompileResult:
    """The serial-arm passes of the spec's strategy through `run` (verified after each)."""
    from compiler.passes.registry import strategy

    state = run(spec)
    assert state.design is not None
    claims = strategy(spec.strategy).claims
    return ArmCompileResult(spec, state, state.design.original, state.design.balanced, claims)


def passes(spec: LoadedSpec) -> tuple[Pass, ...]:
    from compiler.passes.references import ReferencePass
    from compiler.passes.rules import rule_passes

    return (
        TopologyPass(),
        AssemblyPass(),
        *rule_passes(spec.balance.rules),
        *strategy_passes(spec),
        ReferencePass(spec.balance.references, spec.balance.printed_references),
    )


def arm_passes(spec: LoadedArmSpec) -> tuple[ArmPass, ...]:
    """The synthesis passes of a serial arm's strategy (compiler/passes/registry.py)."""
    from compiler.passes.registry import strategy

    return cast(tuple["ArmPass", ...], cast(Any, strategy(spec.strategy).passes)(spec))


class PassIRError(IRError):
    """A pass left a state that breaks an IR invariant: a bug of that pass."""

    def __init__(self, pass_name: str, cause: IRError) -> None:
        super().__init__(f"after pass {pass_name!r}: {cause}")
        self.pass_name = pass_name


S = TypeVar("S", State, ArmState)


def run_passes(
    state: S, steps: Sequence[Any], dump_after: Callable[[str, S], None] | None = None
) -> S:
    """Each pass in order, the state's `verify()` before the first and after every one; a
    broken invariant is reported under the name of the pass that broke it."""
    state.verify()
    for p in steps:
        state = p.apply(state)
        try:
            state.verify()
        except IRError as e:
            raise PassIRError(p.name, e) from e
        if dump_after is not None:
            dump_after(p.name, state)
    return state


@overload
def run(spec: LoadedSpec, dump_after: Callable[[str, State], None] | None = None) -> State: ...
@overload
def run(
    spec: LoadedArmSpec, dump_after: Callable[[str, ArmState], None] | None = None
) -> ArmState: ...


def run(spec: LoadedSpec | LoadedArmSpec, dump_after: Any = None) -> State | ArmState:
    """The one pipeline: a linkage's or an arm's passes through `run_passes`."""
    if isinstance(spec, LoadedArmSpec):
        return run_passes(ArmState(spec=spec), arm_passes(spec), dump_after)
    return run_passes(State(spec=spec, mechanism=spec.mechanism), passes(spec), dump_after)


def simulate(spec: LoadedSpec, state: State) -> State:
    """The simulation pass on a synthesised design (not run for the alternatives a
    comparison synthesises: they are not simulated)."""
    from compiler.passes.simulation import SimulationPass

    sim = SimulationPass(spec.verify.tolerances.dynamic_time_step, spec.verify.cycles)
    return sim.apply(state)


@overload
def compile_spec(spec: LoadedSpec) -> CompileResult: ...
@overload
def compile_spec(spec: LoadedArmSpec) -> ArmCompileResult: ...
@overload
def compile_spec(spec: LoadedSpec | LoadedArmSpec) -> AnyResult: ...


def compile_spec(spec: LoadedSpec | LoadedArmSpec) -> AnyResult:
    from compiler.passes.registry import strategy

    if isinstance(spec, LoadedArmSpec):
        return compile_arm(spec)
    try:
        state = simulate(spec, run(spec))
    except DesignError as e:
        if not spec.origins:
            raise
        from compiler.spec.sugar import relabel

        raise DesignError(relabel(list(e.diagnostics), spec.origins)) from None
    assert state.original is not None and state.derivation is not None
    assert state.simulation is not None
    derivation = replace(
        state.derivation, claims=strategy(spec.balance.strategy).claims_of(spec.balance)
    )
    result = CompileResult(
        spec, state.original, state.mechanism, derivation, state.simulation, state.stages
    )
    ordered(result.original, result.intermediate, result.balanced)  # IRError: a pass bug
    return result


def load_and_compile(path: str) -> AnyResult:
    from compiler.spec.loader import load_spec

    return compile_spec(load_spec(path))
