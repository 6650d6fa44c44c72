"""Design stages: an ordered tuple of named designs, one SDFormat model each."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from compiler.emit import artifacts
from compiler.ir.mechanism import IRError
from compiler.ir.stages import Stage, ordered
from compiler.kinematics import drive, solve
from compiler.model.dynamics import inertial as inertial_with_discs
from compiler.verify.plan import VerifyInputError, load_plan
from tests import shipped

SPECS = Path(__file__).resolve().parent.parent / "specs"


def test_two_stage_strategies_keep_two_models() -> None:
    r = shipped.result("fourbar_rrr")
    assert [s.name for s in r.stages] == ["original", "balanced"]
    files = artifacts(r)
    assert sorted(f for f in files if f.endswith(".sdf")) == ["balanced.sdf", "original.sdf"]


def test_counter_rotations_add_the_counterweight_stage() -> None:
    r = shipped.result("fourbar_counter_rotation")
    assert [s.name for s in r.stages] == ["original", "counterweights", "balanced"]
    files = artifacts(r)
    assert '<model name="counterweights">' in files["counterweights.sdf"]
    doc = json.loads(files["design.json"])
    assert list(doc["verification"]["models"]) == ["original", "counterweights", "balanced"]
    assert "'counterweights'" in files["plant.py"]
    # the middle stage: force-balanced, not moment-balanced; the last one both
    th = drive.cycle(r.original, 90)
    peaks = {}
    for s in r.stages:
        ine = inertial_with_discs(s.mechanism, solve(s.mechanism, th))
        peaks[s.name] = (np.max(np.abs(ine.force)), np.max(np.abs(ine.moment)))
    f0, m0 = peaks["original"]
    assert peaks["counterweights"][0] < 1e-9 * f0
    assert peaks["counterweights"][1] > 0.5 * m0
    assert not r.stage("counterweights").counter_rotations
    assert peaks["balanced"][0] < 1e-9 * f0 and peaks["balanced"][1] < 1e-9 * m0


def test_stage_names_are_checked() -> None:
    r = shipped.result("fourbar_force")
    with pytest.raises(IRError, match="repeat"):
        ordered(r.original, (Stage("original", "x", r.original),), r.balanced)
    with pytest.raises(IRError, match="identifier"):
        ordered(r.original, (Stage("With CW", "x", r.original),), r.balanced)


def test_verify_plan_reads_every_stage_in_order(tmp_path: Path) -> None:
    r = shipped.result("fourbar_counter_rotation")
    for name, text in artifacts(r).items():
        (tmp_path / name).write_text(text)
    plan = load_plan(tmp_path)
    assert list(plan.models) == ["original", "counterweights", "balanced"]
    doc = json.loads((tmp_path / "design.json").read_text())
    models = doc["verification"]["models"]
    doc["verification"]["models"] = {
        "balanced": models["balanced"],
        "counterweights": models["counterweights"],
        "original": models["original"],
    }
    (tmp_path / "design.json").write_text(json.dumps(doc))
    with pytest.raises(VerifyInputError, match="original first"):
        load_plan(tmp_path)
