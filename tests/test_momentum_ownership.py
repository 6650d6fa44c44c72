"""One momentum model (issue 16 item 3): compiler/model/ is the one place that computes
momentum, shaking force and moment, kinetic energy, joint reactions and mass matrices. No
other module computes them; the Drake readers of compiler/verify/ take Drake's momentum
from the emitted files (the independent check, which must stay Drake's).

Three rules, each with its exemptions and the reason for each; an exemption that no longer
matches anything fails, so the lists cannot rot:
1. a function whose name says it computes an inertial quantity lives in compiler/model/;
2. no module outside compiler/model/ reads a mass together with a body's velocity,
   acceleration or angular velocity (the ingredients of m v, m a, I omega);
3. Drake's momentum, mass matrix, bias, gravity forces and inverse dynamics are called
   only by the Drake readers of compiler/verify/.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent / "compiler"
MODEL = "model"

INERTIAL_NAME = re.compile(r"momentum|shaking|inertial|mass_matrix|mass_moment|kinetic|reaction")

# module -> {function name: why it is not a computation of the model's}
NAMED_EXEMPT: dict[str, dict[str, str]] = {
    "spec/momentum.py": {
        "check_momentum": "validates the spec's `balance.momentum` section (settings only)",
        "lower_momentum": "lowers that section to the IR's MomentumConfig (settings only)",
    },
    "passes/registry.py": {"_momentum": "lists the passes of strategy `momentum`"},
    "passes/force_system.py": {
        "_mass_moment_terms": "planar_symbolic.mass_moment plus the unknown counterweights' "
        "terms (the synthesis' unknowns: a mass at the pivot and its moment about it)",
    },
    "block/scott_russell_block.py": {
        "momentum_terms": "the Scott-Russell block's own L and H regressor: the block keeps "
        "its own format until a mechanism spec can pass a slider-crank's change points "
        "(issue 16; tests/test_layout.py exempts compiler.block too); goes with the block",
    },
    "emit/latex.py": {"_shaking": "prints the figures of passes/comparison.py (the model's)"},
    "emit/design_json.py": {
        "_shaking": "writes the figures of passes/comparison.py (the model's)",
        "_shaking_quantity": "writes one of those figures",
    },
    "design_space/batched.py": {
        "shaking": "solves a batch's motion and calls compiler.model.dynamics.shaking",
    },
    "verify/file_check.py": {"momentum": "Drake's momentum of the emitted files"},
    "verify/momentum.py": {"check_momentum": "Drake's momentum of the emitted files"},
    "verify/compare.py": {"momentum_relative": "ratio of the Drake-vs-model differences"},
}

# The Drake readers: the independent check of the emitted files.
DRAKE_CALLS = re.compile(
    r"Calc(SpatialMomentum\w*|MassMatrix\w*|BiasTerm|GravityGeneralizedForces|InverseDynamics)"
)
DRAKE_READERS = {
    "verify/file_check.py": "momentum and inverse dynamics of the SDFormat files",
    "verify/momentum.py": "momentum and input torque of a rendered SDFormat model",
    "verify/arm_check.py": "an arm's M, bias, gravity and momentum from its SDFormat file",
}

MOTION_ATTRS = {"velocity", "acceleration", "omega"}  # `alpha` is also the DH twist


def _modules() -> list[tuple[str, ast.Module]]:
    out = []
    for p in sorted(ROOT.rglob("*.py")):
        rel = p.relative_to(ROOT).as_posix()
        if rel.split("/")[0] == MODEL:
            continue
        out.append((rel, ast.parse(p.read_text(encoding="utf-8"))))
    assert len(out) > 50
    return out


def test_inertial_functions_live_in_the_model() -> None:
    found: dict[str, set[str]] = {}
    for rel, tree in _modules():
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                if INERTIAL_NAME.search(node.name):
                    found.setdefault(rel, set()).add(node.name)
    bad = sorted(
        f"{rel}: {name}"
        for rel, names in found.items()
        for name in names
        if name not in NAMED_EXEMPT.get(rel, {})
    )
    assert not bad, f"inertial quantities outside compiler/model/: {bad}"
    stale = sorted(
        f"{rel}: {name}"
        for rel, names in NAMED_EXEMPT.items()
        for name in names
        if name not in found.get(rel, set())
    )
    assert not stale, f"exemptions that match nothing: {stale}"


def test_no_module_outside_the_model_combines_masses_and_body_velocities() -> None:
    bad = []
    for rel, tree in _modules():
        attrs = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
        if "mass" in attrs and attrs & MOTION_ATTRS:
            bad.append(f"{rel}: .mass with {sorted(attrs & MOTION_ATTRS)}")
    assert not bad, bad


def test_drake_momentum_is_read_only_by_the_verifier() -> None:
    found: dict[str, set[str]] = {}
    for rel, tree in _modules():
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                if DRAKE_CALLS.fullmatch(node.func.attr):
                    found.setdefault(rel, set()).add(node.func.attr)
    bad = sorted(
        f"{rel}: {sorted(calls)}" for rel, calls in found.items() if rel not in DRAKE_READERS
    )
    assert not bad, f"Drake's dynamics called outside the verifier: {bad}"
    assert set(found) == set(DRAKE_READERS), sorted(set(DRAKE_READERS) ^ set(found))


def test_the_rules_see_a_violation() -> None:
    """The scans flag a module written as the removed duplicates were."""
    src = (
        "def shaking_force(mech, motion):\n"
        "    return sum(b.mass * motion[b.name].acceleration for b in mech.bodies)\n"
        "def f(plant, ctx, p):\n"
        "    return plant.CalcSpatialMomentumInWorldAboutPoint(ctx, p)\n"
    )
    tree = ast.parse(src)
    names = [n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)]
    attrs = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
    calls = [
        n.func.attr
        for n in ast.walk(tree)
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute)
    ]
    assert INERTIAL_NAME.search(names[0])
    assert "mass" in attrs and attrs & MOTION_ATTRS
    assert any(DRAKE_CALLS.fullmatch(c) for c in calls)
