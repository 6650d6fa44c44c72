"""`balance sweep` marks the paper's figures only for a spec that cites them
(balance.references.alpha_optimum / peak_torque_ratio)."""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler.errors import SpecError
from compiler.spec.loader import load_text
from compiler.sweep import paper_values
from tests.test_cli import balance

RRR = Path("specs/fourbar_rrr.yaml")
CITED = "    alpha_optimum: 164 deg"


def _uncited(tmp: Path) -> Path:
    lines = RRR.read_text(encoding="utf-8").splitlines(keepends=True)
    kept = [ln for ln in lines if "alpha_optimum" not in ln and "peak_torque_ratio" not in ln]
    assert len(kept) == len(lines) - 2
    spec = tmp / "fourbar_rrr.yaml"
    spec.write_text("".join(kept), encoding="utf-8")
    return spec


def test_paper_values_come_from_the_spec_only(tmp_path: Path) -> None:
    from compiler.spec.loader import load_spec

    assert paper_values(load_spec(str(RRR))) == (pytest.approx(164.0), pytest.approx(2.1188))
    assert paper_values(load_spec(str(_uncited(tmp_path)))) == (None, None)


def test_sweep_prints_paper_figures_only_where_the_spec_cites_them(tmp_path: Path) -> None:
    cited = balance("sweep", RRR, "alpha", "-o", tmp_path / "a", "--points", 13)
    assert cited.returncode == 0, cited.stderr
    assert "(paper: 164 deg)" in cited.stdout and "(paper: 2.12x)" in cited.stdout
    uncited = balance("sweep", _uncited(tmp_path), "alpha", "-o", tmp_path / "b", "--points", 13)
    assert uncited.returncode == 0, uncited.stderr
    assert "optimum alpha:" in uncited.stdout
    assert "(paper" not in uncited.stdout, uncited.stdout


def test_alpha_references_belong_to_the_assur_strategies() -> None:
    text = Path("specs/fourbar_force.yaml").read_text(encoding="utf-8")
    text = text.replace("verify:\n", "  references: {alpha_optimum: 164 deg}\nverify:\n", 1)
    with pytest.raises(SpecError) as e:
        load_text(text, "x.yaml")
    assert any(d.field == "balance.references.alpha_optimum" for d in e.value.diagnostics)
    assert CITED in RRR.read_text(encoding="utf-8")
