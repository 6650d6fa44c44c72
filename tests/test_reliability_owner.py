"""Issue 20, items 5 and 6: the tool removes only what it made, checked by type and
content, not by name alone; a resumed study reruns a part whose bytes are not the ones it
wrote. Each test fails on the code before the fix (noted per test)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from compiler.design_space.model import load_study
from compiler.design_space.runner import run_study
from compiler.output import MANIFEST, OutputError
from compiler.spec.loader import parse_document
from tests.test_reliability import FOURBAR, one_error, run, tree

REPO = Path(__file__).resolve().parents[1]
RRR = REPO / "specs" / "fourbar_rrr.yaml"


# ---- 5. ownership by type and content --------------------------------------------------------
def test_a_users_directory_at_a_listed_name_is_refused_and_kept(tmp_path: Path) -> None:
    # before: the next compile deleted plant.py/ and the notes in it
    out = tmp_path / "o"
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    (out / "plant.py").unlink()
    (out / "plant.py").mkdir()
    (out / "plant.py" / "notes.txt").write_text("mine\n", encoding="utf-8")
    before = tree(out)
    code, _, err = run("compile", FOURBAR, "-o", out)
    assert code == 2
    one_error(err, str(out), '"plant.py" (a directory where balance wrote a file)', "refusing")
    assert tree(out) == before


def test_a_link_or_a_foreign_verdict_at_an_owned_name_is_refused(tmp_path: Path) -> None:
    # before: a link at a listed name, or a user's verification.json, went with the directory
    out = tmp_path / "o"
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    mine = tmp_path / "mine.sdf"
    shutil.move(out / "balanced.sdf", mine)
    (out / "balanced.sdf").symlink_to(mine)
    code, _, err = run("compile", FOURBAR, "-o", out)
    assert code == 2
    one_error(err, '"balanced.sdf" (a symbolic link where balance wrote a file)')
    assert (out / "balanced.sdf").is_symlink() and mine.is_file()
    (out / "balanced.sdf").unlink()
    shutil.move(mine, out / "balanced.sdf")
    (out / "verification.json").write_text('{"my": "notes"}\n', encoding="utf-8")
    code, _, err = run("compile", FOURBAR, "-o", out)
    assert code == 2
    one_error(err, '"verification.json" (not the verdict balance verify writes)')
    assert (out / "verification.json").read_text(encoding="utf-8") == '{"my": "notes"}\n'


@pytest.mark.parametrize(
    "content", ["empty", "a copy of a compiled output", "the tool's and a user's"]
)
def test_a_users_directory_named_like_a_temporary_is_kept(tmp_path: Path, content: str) -> None:
    # before: `.o2.tmp-mine` beside o2 was deleted by the next compile into o2
    out = tmp_path / "o2"
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    mine = tmp_path / ".o2.tmp-mine"
    if content == "empty":
        mine.mkdir()
    else:
        shutil.copytree(out, mine)
    tool_like = tmp_path / ".o2.tmp-abcd1234"  # mkdtemp's form, but holding a user's file
    shutil.copytree(out, tool_like)
    (tool_like / "notes.txt").write_text("mine\n", encoding="utf-8")
    if content == "the tool's and a user's":
        (mine / "notes.txt").write_text("mine\n", encoding="utf-8")
    before = tree(tmp_path)
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    after = tree(tmp_path)
    assert {k: v for k, v in after.items() if not k.startswith("o2")} == {
        k: v for k, v in before.items() if not k.startswith("o2")
    }


def _tiny_study(tmp: Path, steps: int = 2, batch: int = 1) -> Path:
    path = tmp / f"tiny_{steps}_{batch}.yaml"
    path.write_text(
        "study_version: 1\n"
        f"name: tiny_{steps}_{batch}\n"
        "parameters:\n"
        f"  alpha: {{path: balance.group.alpha, range: [160 deg, 170 deg], steps: {steps}}}\n"
        f"batch_size: {batch}\n",
        encoding="utf-8",
    )
    return path


def _study(tmp: Path, study_file: Path, out: Path):  # type: ignore[no-untyped-def]
    text = RRR.read_text(encoding="utf-8")
    data = parse_document(text, str(RRR))[0]
    return run_study(load_study(str(study_file), data), text, str(RRR), out)


def test_a_users_file_in_a_studys_parts_is_kept_when_the_study_changes(tmp_path: Path) -> None:
    # before: the changed study removed parts/ with the user's notes in it
    out = tmp_path / "s"
    _study(tmp_path, _tiny_study(tmp_path), out)
    notes = out / "parts" / "notes.txt"
    notes.write_text("mine\n", encoding="utf-8")
    before = tree(out / "parts")
    with pytest.raises(OutputError) as e:
        _study(tmp_path, _tiny_study(tmp_path, steps=3), out)
    assert '"parts/notes.txt"' in str(e.value) and "refusing" in str(e.value)
    assert tree(out / "parts") == before
    notes.unlink()  # moved away: the study changes and its old parts go
    run3 = _study(tmp_path, _tiny_study(tmp_path, steps=3), out)
    assert run3.resumed_batches == 0 and len(run3.table.read_text().splitlines()) == 4


# ---- 6. resume checks each part's digest -------------------------------------------------------
@pytest.mark.parametrize("damage", ["final newline cut", "a value edited"])
def test_a_damaged_part_is_run_again(tmp_path: Path, damage: str) -> None:
    # before: a part without its final newline glued two rows of table.csv, exit 0; an
    # edited value was carried into the table silently
    study = _tiny_study(tmp_path, steps=2, batch=1)
    whole = _study(tmp_path, study, tmp_path / "whole")
    out = tmp_path / "damaged"
    _study(tmp_path, study, out)
    part = out / "parts" / "batch-000000.csv"
    text = part.read_text(encoding="utf-8")
    if damage == "final newline cut":
        part.write_text(text.rstrip("\n"), encoding="utf-8")
    else:
        cells = text.split(",")
        cells[-1] = "1" + cells[-1]  # a figure ten-odd times what it was
        part.write_text(",".join(cells), encoding="utf-8")
    resumed = _study(tmp_path, study, out)
    assert resumed.resumed_batches == 1  # of two: the damaged one ran again
    assert resumed.table.read_bytes() == whole.table.read_bytes()
    assert part.read_text(encoding="utf-8") == text
    doc = json.loads((out / "parts" / MANIFEST).read_text(encoding="utf-8"))
    assert doc["writer"] == "balance study" and doc["log"] == "digests.sha256"


def test_a_study_from_before_part_digests_is_resumed_afresh(tmp_path: Path) -> None:
    # parts/ without its manifest (an older run): still the tool's, its parts run again
    study = _tiny_study(tmp_path, steps=2, batch=1)
    whole = _study(tmp_path, study, tmp_path / "whole")
    out = tmp_path / "old"
    _study(tmp_path, study, out)
    for name in (MANIFEST, "digests.sha256"):
        (out / "parts" / name).unlink()
    resumed = _study(tmp_path, study, out)
    assert resumed.resumed_batches == 0
    assert resumed.table.read_bytes() == whole.table.read_bytes()
