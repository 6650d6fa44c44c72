"""The compile pipeline: spec -> IR -> passes (verified after each) -> artifacts."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from compiler.ir.config import LoadedSpec
from compiler.ir.derivation import Derivation
from compiler.ir.mechanism import Mechanism
from compiler.passes.assembly import AssemblyPass
from compiler.passes.base import Pass, State
from compiler.passes.topology import TopologyPass


@dataclass(frozen=True)
class CompileResult:
    spec: LoadedSpec
    original: Mechanism  # decomposed (dyads set), no counterweights
    balanced: Mechanism  # the same plus the balancing elements
    derivation: Derivation


def strategy_passes(spec: LoadedSpec) -> tuple[Pass, ...]:
    """The synthesis passes of the spec's balancing strategy (compiler/passes/registry.py)."""
    from compiler.passes.registry import strategy

    return strategy(spec.balance.strategy).passes(spec)


def passes(spec: LoadedSpec) -> tuple[Pass, ...]:
    from compiler.passes.references import ReferencePass

    return (
        TopologyPass(),
        AssemblyPass(),
        *strategy_passes(spec),
        ReferencePass(spec.balance.references),
    )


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
    from compiler.passes.registry import strategy

    state = run(spec)
    assert state.original is not None and state.derivation is not None
    derivation = replace(state.derivation, claims=strategy(spec.balance.strategy).claims)
    return CompileResult(spec, state.original, state.mechanism, derivation)


def load_and_compile(path: str) -> CompileResult:
    from compiler.spec.loader import load_spec

    return compile_spec(load_spec(path))
