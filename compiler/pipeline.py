"""The compile pipeline: spec -> IR -> passes (verified after each) -> artifacts."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from compiler.ir.derivation import Derivation
from compiler.ir.mechanism import Mechanism
from compiler.passes.assembly import AssemblyPass
from compiler.passes.base import Pass, State
from compiler.passes.topology import TopologyPass
from compiler.spec.config import LoadedSpec


@dataclass(frozen=True)
class CompileResult:
    spec: LoadedSpec
    original: Mechanism  # decomposed (dyads set), no counterweights
    balanced: Mechanism  # the same plus the balancing elements
    derivation: Derivation


def strategy_passes(spec: LoadedSpec) -> tuple[Pass, ...]:
    """The synthesis passes of each balancing strategy (compiler/passes/<strategy>.py)."""
    from compiler.passes.counterweights import CounterweightBalancing

    if spec.balance.strategy == "counterweights":
        return (CounterweightBalancing(),)
    if spec.balance.strategy == "given":
        from compiler.passes.counterweights import GivenCounterweights

        return (GivenCounterweights(),)
    if spec.balance.strategy in ("assur-rrr", "assur-rrp"):
        from compiler.passes.assur import AssurGroupInsertion, MomentBalancing

        return (AssurGroupInsertion(), CounterweightBalancing(), MomentBalancing())
    raise NotImplementedError(spec.balance.strategy)  # the spec model admits no other


def passes(spec: LoadedSpec) -> tuple[Pass, ...]:
    from compiler.passes.references import ReferencePass

    return (TopologyPass(), AssemblyPass(), *strategy_passes(spec), ReferencePass())


def run(spec: LoadedSpec, dump_after: Callable[[str, State], None] | None = None) -> State:
    state = State(spec=spec, mechanism=spec.mechanism)
    state.mechanism.verify()
    for p in passes(spec):
        state = p.apply(state)
        state.mechanism.verify()
        if dump_after is not None:
            dump_after(p.name, state)
    return state


def compile_spec(spec: LoadedSpec) -> CompileResult:
    state = run(spec)
    assert state.original is not None and state.derivation is not None
    return CompileResult(spec, state.original, state.mechanism, state.derivation)


def load_and_compile(path: str) -> CompileResult:
    from compiler.spec.loader import load_spec

    return compile_spec(load_spec(path))
