"""Issue 20, items 1-3: a verdict always belongs to the files beside it; a directory's
plant.py runs in a subprocess with a time limit; verify reads nothing outside the directory.
In-process through the real command line (typer's CliRunner), except where the process
itself is at stake (a crash, a hang). Each test fails on the code before the fix."""

from __future__ import annotations

import hashlib
import json
import random
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from typer.testing import CliRunner

from compiler.cli import app
from compiler.output import MANIFEST, VERIFY_FILES, parent_lock, write_atomically
from tests.test_cli import GENERATED, REPO, _env

WRONG = REPO / "tests" / "data" / "fourbar_wrong_cw.yaml"


def run(*args: object) -> tuple[int, str, str]:
    r = CliRunner().invoke(app, [str(a) for a in args])
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r.exit_code, r.stdout, r.stderr


def one_error(err: str, *needles: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    for n in needles:
        assert n in lines[0], (n, err)
    return lines[0]


def _copy(tmp: Path, spec: str = "fourbar_rrr") -> Path:
    target = tmp / spec
    shutil.copytree(GENERATED / spec, target)
    for name in VERIFY_FILES:
        (target / name).unlink(missing_ok=True)
    return target


def _files(d: Path) -> dict[str, str]:
    return {p.name: p.read_text(encoding="utf-8") for p in d.iterdir() if p.is_file()}


def _sha(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _verdict_agrees(d: Path, passes: dict[str, bool]) -> bool | None:
    """Under the lock compile takes: None if `d` holds no verdict, else whether the verdict
    names the design.json beside it and the outcome that design has."""
    with parent_lock(d):
        try:
            verdict = json.loads((d / "verification.json").read_text(encoding="utf-8"))
        except FileNotFoundError:
            return None
        sha = hashlib.sha256((d / "design.json").read_bytes()).hexdigest()
    return verdict["design_sha256"] == sha and verdict["passed"] == passes[sha]


@pytest.fixture()
def designs(tmp_path: Path) -> tuple[dict[str, str], dict[str, str]]:
    """The compiled files (manifest included) of a good design and of a wrong one."""
    good, wrong = tmp_path / "good", tmp_path / "wrong"
    assert run("compile", REPO / "specs" / "fourbar_force.yaml", "-o", good)[0] == 0
    assert run("compile", WRONG, "-o", wrong)[0] == 0
    return _files(good), _files(wrong)


def _write(d: Path, files: dict[str, str]) -> None:
    rest = {n: t for n, t in files.items() if n != MANIFEST}
    write_atomically(d, rest, files[MANIFEST])


@pytest.fixture()
def fast_verify(monkeypatch: pytest.MonkeyPatch) -> None:
    """The rounds below judge the same two designs again and again: the in-memory
    recompile of a recorded spec is memoised and the report's figure is a placeholder,
    so that a round costs the reading and the Drake checks (what the race is about)."""
    import compiler.verify.figures as figures
    import compiler.verify.report as report

    memo: dict[str, object] = {}
    recompile = report.recompile

    def memo_recompile(plan):  # type: ignore[no-untyped-def]
        key = json.dumps(plan.spec_inputs, sort_keys=True)
        if key not in memo:
            memo[key] = recompile(plan)
        return memo[key]

    monkeypatch.setattr(report, "recompile", memo_recompile)
    monkeypatch.setattr(figures, "write_plot", lambda path, *a, **k: path.write_bytes(b"png"))


# ---- 1. a verdict for other files -------------------------------------------------------------
def test_a_directory_replaced_while_verified_gets_no_verdict(
    tmp_path: Path,
    designs: tuple[dict[str, str], dict[str, str]],
    fast_verify: None,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # before: verify judged the good design and wrote passed: true with the wrong design's
    # design.json hash into the replaced directory
    good, wrong = designs
    d = tmp_path / "race"
    _write(d, good)
    import compiler.verify.report as report

    checks = report.file_criteria

    def replaced_meanwhile(*a, **k):  # type: ignore[no-untyped-def]
        _write(d, wrong)  # `balance compile fourbar_wrong_cw.yaml -o race`, mid-verify
        return checks(*a, **k)

    monkeypatch.setattr(report, "file_criteria", replaced_meanwhile)
    code, _, err = run("verify", d, "--no-dynamic", "-o", tmp_path / "report")
    assert code == 2, err
    one_error(err, str(d), "changed while balance verify read it", "design.json", "again")
    assert not any((d / n).exists() for n in VERIFY_FILES)
    monkeypatch.setattr(report, "file_criteria", checks)
    code, _, err = run("verify", d, "--no-dynamic", "-o", tmp_path / "report")
    assert code == 1, err  # the design now there is the wrong one
    passes = {_sha(good["design.json"]): True, _sha(wrong["design.json"]): False}
    assert _verdict_agrees(d, passes) is True


def test_fifty_verifies_against_concurrent_compiles_never_leave_a_foreign_verdict(
    tmp_path: Path, designs: tuple[dict[str, str], dict[str, str]], fast_verify: None
) -> None:
    """The acceptance race: 50 rounds of `verify DIR` while another thread compiles the
    good and the wrong design in turn into DIR (compile's own write, write_atomically),
    at random instants. After every round and before every write, under the lock, a
    verdict in DIR names DIR's design.json and the outcome of that design."""
    good, wrong = designs
    passes = {_sha(good["design.json"]): True, _sha(wrong["design.json"]): False}
    d = tmp_path / "race"
    _write(d, good)
    rng = random.Random(20)
    done = threading.Event()
    disagreements: list[str] = []
    writes = [0]

    def compiles() -> None:
        while not done.is_set():
            if done.wait(rng.uniform(0.0, 1.5)):
                return
            if _verdict_agrees(d, passes) is False:
                disagreements.append("before a write")
            _write(d, wrong if writes[0] % 2 == 0 else good)
            writes[0] += 1

    writer = threading.Thread(target=compiles)
    writer.start()
    outcomes: dict[int, int] = {}
    try:
        for k in range(50):
            code, _, err = run("verify", d, "--no-dynamic", "-q", "-o", tmp_path / "report")
            outcomes[code] = outcomes.get(code, 0) + 1
            if code == 2:
                one_error(err, "changed while balance verify read it")
            else:
                assert code in (0, 1), err
            if _verdict_agrees(d, passes) is False:
                disagreements.append(f"after round {k}")
    finally:
        done.set()
        writer.join()
    assert not disagreements, disagreements
    assert writes[0] > 0 and outcomes.get(0, 0) + outcomes.get(1, 0) > 0, (writes, outcomes)


# ---- 2. plant.py runs in a subprocess, with a time limit ---------------------------------------
def _plant_edit(tmp: Path, line: str) -> Path:
    d = _copy(tmp)
    plant = d / "plant.py"
    plant.write_text(plant.read_text(encoding="utf-8") + line + "\n", encoding="utf-8")
    return d


def _plant_line(d: Path) -> int:
    return len((d / "plant.py").read_text(encoding="utf-8").splitlines())


@pytest.mark.parametrize(
    ("line", "needle"),
    [
        ("raise SystemExit(0)", "raised SystemExit(0) before its simulation finished"),
        ("def broken(:", "SyntaxError"),
        ("raise RuntimeError('edited')", "RuntimeError: edited"),
        ("simulate = None", "TypeError"),
    ],
)
def test_a_failing_plant_py_is_one_located_error(tmp_path: Path, line: str, needle: str) -> None:
    # before: SystemExit(0) ended verify with exit 0 and no verdict; a SyntaxError exit 3
    d = _plant_edit(tmp_path, line)
    code, out, err = run("verify", d, "-o", tmp_path / "report")
    assert code == 2, out + err
    where = f"{d / 'plant.py'}:{_plant_line(d)}:" if line != "simulate = None" else "plant.py:"
    one_error(err, where, needle)
    assert not any((d / n).exists() for n in VERIFY_FILES)


def test_plant_py_does_not_run_inside_verify(tmp_path: Path) -> None:
    # before: plant.py ran in verify's own process: a line of it could change verify itself
    d = _plant_edit(
        tmp_path,
        "import compiler.verify.criteria as _c\n"
        "_c.dynamic_criteria = lambda *a, **k: []\n"
        "raise SystemExit(0)",
    )
    import compiler.verify.criteria as criteria

    before = criteria.dynamic_criteria
    code, _, err = run("verify", d, "-o", tmp_path / "report")
    assert code == 2, err
    assert criteria.dynamic_criteria is before


def test_no_dynamic_does_not_run_plant_py(tmp_path: Path) -> None:
    d = _plant_edit(tmp_path, f"open({str(tmp_path / 'ran')!r}, 'w').close()")
    code, _, err = run("verify", d, "--no-dynamic", "-o", tmp_path / "report")
    assert code == 0, err
    assert not (tmp_path / "ran").exists()


@pytest.mark.parametrize(
    ("line", "needle"),
    [
        ("import time\nwhile True:\n    time.sleep(1)", "did not finish its simulation within 3 s"),
        ("import os, signal\nos.kill(os.getpid(), signal.SIGSEGV)", "crashed (signal SIGSEGV)"),
        ("import os\nos._exit(0)", "ended (exit status 0) without the simulation"),
    ],
)
def test_a_plant_py_that_hangs_or_crashes_is_exit_2(tmp_path: Path, line: str, needle: str) -> None:
    # before: verify hung for good (the timeout below ended the test) or died with the crash
    d = _plant_edit(tmp_path, line)
    proc = subprocess.run(
        [sys.executable, "-m", "compiler.cli", "verify", str(d), "-o", str(tmp_path / "r")],
        cwd=REPO,
        env=_env(BALANCE_PLANT_TIME_LIMIT="3"),
        capture_output=True,
        text=True,
        timeout=240,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    one_error(proc.stderr, f"{d / 'plant.py'}:", needle)


# ---- 3. nothing read from outside the directory ------------------------------------------------
@pytest.mark.parametrize("name", ["balanced.sdf", "design.json", "plant.py"])
def test_a_symbolic_link_among_the_files_is_refused(tmp_path: Path, name: str) -> None:
    # before: a balanced.sdf linking to another file was read (and passed)
    d = _copy(tmp_path)
    elsewhere = tmp_path / f"elsewhere-{name}"
    shutil.move(d / name, elsewhere)
    (d / name).symlink_to(elsewhere)
    code, out, err = run("verify", d, "-o", tmp_path / "report")
    assert code == 2, out + err
    one_error(err, f"{d / name}:1:1:", "symbolic link")
    assert not any((d / n).exists() for n in VERIFY_FILES)


@pytest.mark.parametrize(
    "element",
    [
        "<include><uri>file:///etc/passwd</uri></include>",
        "<include><uri>model://other</uri></include>",
        "<sdf:uri>package://x/y.sdf</sdf:uri>",
    ],
)
def test_an_sdf_that_names_other_files_is_refused(tmp_path: Path, element: str) -> None:
    # before: Drake followed the include, then "too many values to unpack" (exit 3)
    d = _copy(tmp_path)
    sdf = d / "balanced.sdf"
    lines = sdf.read_text(encoding="utf-8").splitlines(keepends=True)
    at = next(i for i, t in enumerate(lines) if "<model" in t) + 1
    lines.insert(at, "    " + element + "\n")
    sdf.write_text("".join(lines), encoding="utf-8")
    code, out, err = run("verify", d, "--no-dynamic", "-o", tmp_path / "report")
    assert code == 2, out + err
    one_error(err, f"{sdf}:{at + 1}:5:", "names other files")


def test_a_directory_among_the_files_is_refused(tmp_path: Path) -> None:
    d = _copy(tmp_path)
    (d / "balanced.sdf").unlink()
    (d / "balanced.sdf").mkdir()
    code, out, err = run("verify", d, "--no-dynamic", "-o", tmp_path / "report")
    assert code == 2, out + err
    one_error(err, f"{d / 'balanced.sdf'}:1:1:", "is a directory")
