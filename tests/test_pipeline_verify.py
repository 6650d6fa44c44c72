"""One pipeline (issue 16, item 2): `compiler.pipeline.run` runs a linkage's and an arm's
passes and the state's `verify()` after every one; a pass that breaks an IR invariant is
reported under its own name. Each test corrupts the state in one pass (monkeypatched) and
expects the failure after that pass, and the uncorrupted pipeline to pass."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
import sympy as sp

from compiler.passes.arm_model import ArmModelPass
from compiler.passes.arm_realise import ArmRealisationPass
from compiler.passes.arm_state import ArmState
from compiler.passes.base import State
from compiler.passes.counterweights import CounterweightBalancing
from compiler.passes.decoupling import DecouplingPass
from compiler.passes.disc_coupling import DiscCouplingPass
from compiler.passes.static_balancing import StaticBalancingPass
from compiler.passes.topology import TopologyPass
from compiler.pipeline import PassIRError, run
from compiler.spec.loader import load_spec

REPO = Path(__file__).resolve().parents[1]


def _corrupt(monkeypatch: pytest.MonkeyPatch, cls: type, damage: Callable[[Any], Any]) -> None:
    """`cls.apply` followed by `damage` on the state it returns."""
    original = cls.apply

    def apply(self: Any, state: Any) -> Any:
        return damage(original(self, state))

    monkeypatch.setattr(cls, "apply", apply)


def _negative_mass(state: State) -> State:
    mech = state.mechanism
    bodies = tuple(
        replace(b, mass=-1.0) if b.name == mech.bodies[-1].name else b for b in mech.bodies
    )
    return replace(state, mechanism=replace(mech, bodies=bodies))


def _duplicate_joint(state: State) -> State:
    mech = state.mechanism
    return replace(state, mechanism=replace(mech, joints=(*mech.joints, mech.joints[0])))


@pytest.mark.parametrize(
    ("cls", "name", "damage", "words"),
    [
        (TopologyPass, "topology", _duplicate_joint, "duplicate joint names"),
        (CounterweightBalancing, "counterweights", _negative_mass, "mass must be positive"),
    ],
)
def test_linkage_pass_breaking_the_ir_is_named(
    monkeypatch: pytest.MonkeyPatch,
    cls: type,
    name: str,
    damage: Callable[[Any], Any],
    words: str,
) -> None:
    spec = load_spec(str(REPO / "specs" / "fourbar_force.yaml"))
    run(spec)  # intact: passes
    _corrupt(monkeypatch, cls, damage)
    with pytest.raises(PassIRError) as err:
        run(spec)
    assert err.value.pass_name == name
    assert str(err.value).startswith(f"after pass {name!r}: ")
    assert words in str(err.value)


def _drop_symbol(state: ArmState) -> ArmState:
    model = state.need_model()
    return replace(state, model=replace(model, symbols=model.symbols[1:]))


def _free_and_solved(state: ArmState) -> ArmState:
    st = state.need_statics()
    (u, *_) = st.solution
    return replace(state, statics=replace(st, free=(*st.free, u)))


def _asymmetric(state: ArmState) -> ArmState:
    c = state.need_coupled()
    rows = [list(r) for r in c.mass]
    zero = (0,) * len(state.need_model().kin)
    rows[0][1] = {**rows[0][1], zero: rows[0][1].get(zero, sp.Integer(0)) + 1}
    return replace(state, coupled=replace(c, mass=tuple(tuple(r) for r in rows)))


def _negative_k(state: ArmState) -> ArmState:
    d = state.need_decoupling()
    return replace(state, decoupling=replace(d, k_values=(-1.0, *d.k_values[1:])))


def _no_disc(state: ArmState) -> ArmState:
    design = state.design
    assert design is not None
    bal = design.balanced
    keep = tuple(b for b in bal.bodies if b.role != "disc")
    names = {b.name for b in keep}
    joints = tuple(j for j in bal.joints if j.child in names)
    axles = {j.name for j in joints}
    couplings = tuple(c for c in bal.couplings if c.follower in axles and c.leader in axles)
    bal = replace(bal, bodies=keep, joints=joints, couplings=couplings)
    return replace(state, design=replace(design, balanced=bal))


@pytest.mark.parametrize(
    ("cls", "damage", "words"),
    [
        (ArmModelPass, _drop_symbol, "one symbol per inertial field"),
        (StaticBalancingPass, _free_and_solved, "solved and free coordinates"),
        (DiscCouplingPass, _asymmetric, "M' must be symmetric"),
        (DecouplingPass, _negative_k, "k_i must be finite and positive"),
        (ArmRealisationPass, _no_disc, "carries every disc"),
    ],
)
def test_arm_pass_breaking_the_ir_is_named(
    monkeypatch: pytest.MonkeyPatch, cls: type, damage: Callable[[Any], Any], words: str
) -> None:
    spec = load_spec(str(REPO / "specs" / "serial_rrr_planar.yaml"))
    _corrupt(monkeypatch, cls, damage)
    with pytest.raises(PassIRError) as err:
        run(spec)
    assert err.value.pass_name == cls().name
    assert str(err.value).startswith(f"after pass {cls().name!r}: ")
    assert words in str(err.value)


def test_arm_pipeline_reports_every_pass() -> None:
    """The arm's passes go through `run` like a linkage's: each is seen by `dump_after`,
    in order, with the state verified."""
    spec = load_spec(str(REPO / "specs" / "scara_rrp.yaml"))
    seen: list[str] = []
    state = run(spec, lambda name, st: seen.append(name))
    assert isinstance(state, ArmState) and state.design is not None
    assert seen == [
        "arm-model",
        "static-balancing",
        "disc-coupling",
        "decoupling",
        "arm-realisation",
    ]
