"""`balance compile tests/data/rpr3_plain.yaml -o DIR && balance verify DIR`: a robot as
bodies and joints, driven by a platform trajectory, is verified from its files end to end
(closure of every joint state from the SDFormat along the tabulated drive, random states,
the SAP run of plant.py). Built as it is (strategy `given`, no balancing elements) it is
not force-balanced: verify computes its shaking force from the files and fails, exit 1,
naming the criterion."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.test_cli import REPO, balance, no_traceback

SPEC = REPO / "tests" / "data" / "rpr3_plain.yaml"


def test_compile_then_verify_runs_end_to_end_and_fails_on_the_shaking_force(
    tmp_path: Path,
) -> None:
    out = tmp_path / "rpr3_plain"
    proc = balance("compile", SPEC, "-o", out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    design = json.loads((out / "design.json").read_text(encoding="utf-8"))
    values = {v["name"]: v["value"] for v in design["design"]["values"]}
    proc = balance("verify", out, "--json", "-o", tmp_path / "report")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    no_traceback(proc)
    report = json.loads(proc.stdout)["specs"][0]["report"]
    crit = {c["name"]: c for c in report["criteria"]}
    # the failing criterion is named: the shaking force of the unbalanced robot remains
    assert crit["exact_force_ratio"]["passed"] is False
    assert report["passed"] is False
    # the files agree with the compiler's motion and with each other
    for name in (
        "drake_matches_kinematics",
        "closure_matches_kinematics",
        "input_torque_matches_drake",
        "loop_closure",
        "random_states_accepted",
        "input_torque_matches_simulation",
    ):
        assert crit[name]["passed"] is True, crit[name]
    # the original's shaking force, from the files (Drake's momentum at the file-closed
    # states), is the kinematics' along the same 101 poses
    exact = report["exact"]["original"]
    assert exact["samples"] == 101
    assert exact["peak_force"] == pytest.approx(values["shaking_force.peak"], rel=1e-9)
    assert exact["peak_force"] > 20.0
    # SAP along the tabulated drive gives the same peak within 0.1 %
    runs = [r for r in report["dynamic"]["runs"] if r["model"] == "original"]
    assert len(runs) == 2  # dt and dt / 2
    for run in runs:
        assert run["peak_force"] == pytest.approx(exact["peak_force"], rel=1e-3)
    assert crit["dynamic_force_ratio"]["passed"] is False


IDLER = REPO / "tests" / "data" / "rpr3_idler_plain.yaml"


def test_the_robot_with_an_idler_dyad_is_force_balanced_by_the_momentum_synthesis(
    tmp_path: Path,
) -> None:
    """Bodies and joints, an idler_dyad rule, strategy momentum: the solved counterweights
    make L = 0 at every state; verify from the files passes (exact along the trajectory,
    random states), exit 0."""
    from compiler.pipeline import compile_spec
    from compiler.spec.loader import load_spec

    result = compile_spec(load_spec(str(IDLER)))  # type: ignore[arg-type]
    values = {v.name: v.value for v in result.derivation.results}
    for i in (1, 2, 3):  # the legs alike, every mass positive
        assert values[f"counterweight.cylinder{i}.mass"] == pytest.approx(
            values["counterweight.cylinder1.mass"], rel=1e-12
        )
        assert values[f"counterweight.rod{i}.mass"] > 0
    assert values["counterweight.link5.mass"] > 0
    assert max(values["momentum.residual.L_x"], values["momentum.residual.L_y"]) < 1e-12
    out = tmp_path / "rpr3_idler_plain"
    proc = balance("compile", IDLER, "-o", out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    proc = balance("verify", out, "--no-dynamic", "--json", "-o", tmp_path / "report")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads(proc.stdout)["specs"][0]["report"]
    crit = {c["name"]: c for c in report["criteria"]}
    assert crit["exact_force_ratio"]["passed"] and crit["exact_force_ratio"]["value"] < 1e-12
    assert crit["random_force_ratio"]["passed"] and crit["random_momentum_ratio"]["passed"]
    assert report["exact"]["original"]["peak_force"] > 30.0  # the idler's own mass moves
