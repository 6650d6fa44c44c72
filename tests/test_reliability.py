"""Issue 7: never destroy a user's files, every user mistake a located exit 2, every emitted
file loads. In-process through the real command line (typer's CliRunner); each test fails
on the code before the issue was fixed (noted per test)."""

from __future__ import annotations

import contextvars
import errno
import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

import compiler.output
from compiler.cli import app
from compiler.output import MANIFEST
from tests import shipped

REPO = Path(__file__).resolve().parents[1]
FOURBAR = REPO / "specs" / "fourbar_force.yaml"
FOURBAR_TEXT = FOURBAR.read_text(encoding="utf-8")
GENERATED = REPO / "generated"


def run(*args: object) -> tuple[int, str, str]:
    """`balance ARGS` in this process: (exit code, stdout, stderr); an exception that
    escapes the command (a bug: exit 3 from main()) fails the test."""
    argv = [str(a) for a in args]
    r = contextvars.copy_context().run(CliRunner().invoke, app, argv)  # the sink ends with it
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r.exit_code, r.stdout, r.stderr


def tree(root: Path) -> dict[str, bytes]:
    return {
        p.relative_to(root).as_posix(): (p.read_bytes() if p.is_file() else b"<dir>")
        for p in sorted(root.rglob("*"))
    }


def one_error(err: str, *needles: str) -> None:
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    for n in needles:
        assert n in lines[0], (n, err)


# ---- 1. output ownership --------------------------------------------------------------------
def test_a_directory_holding_a_user_file_is_refused_and_the_file_kept(tmp_path: Path) -> None:
    # before: the directory was replaced and notes.txt deleted
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("my notes\n", encoding="utf-8")
    code, _, err = run("compile", FOURBAR, "-o", out)
    assert code == 2
    one_error(err, str(out), "did not create", "refusing")
    assert tree(tmp_path) == {"mine": b"<dir>", "mine/notes.txt": b"my notes\n"}


def test_dot_is_refused_and_the_spec_survives(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # before: `-o .` deleted the working directory's files, the spec included
    spec = tmp_path / "d.yaml"
    spec.write_text(FOURBAR_TEXT, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    code, _, err = run("compile", "d.yaml", "-o", ".")
    assert code == 2
    one_error(err, "did not create")
    assert tree(tmp_path) == {"d.yaml": FOURBAR_TEXT.encode()}


def test_a_regular_file_a_device_and_a_symlink_are_refused(tmp_path: Path) -> None:
    # before: the file became a directory; /dev/null was replaced when run as root
    f = tmp_path / "file"
    f.write_text("keep\n", encoding="utf-8")
    target = tmp_path / "elsewhere"
    target.mkdir()
    (tmp_path / "link").symlink_to(target)
    for path, what in ((f, "regular file"), (Path("/dev/null"), "character device")):
        code, _, err = run("compile", FOURBAR, "-o", path)
        assert code == 2
        one_error(err, str(path), what)
    code, _, err = run("compile", FOURBAR, "-o", tmp_path / "link")
    assert code == 2
    one_error(err, "symbolic link")
    assert f.read_text(encoding="utf-8") == "keep\n" and list(target.iterdir()) == []
    assert Path("/dev/null").is_char_device()


def test_an_output_of_the_tool_is_replaced_and_carries_a_manifest(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()  # empty: may be used
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    doc = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    assert doc["tool"] == "balance-compiler" and doc["writer"] == "balance compile"
    assert sorted(doc["entries"]) == sorted(p.name for p in out.iterdir() if p.name != MANIFEST)
    assert len(doc["spec"]["sha256"]) == 64
    assert run("compile", FOURBAR, "-o", out)[0] == 0  # its own: replaced
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # no temporary directory left
    # a compile output from before manifests (the five artifacts) is the tool's too
    legacy = tmp_path / "legacy"
    shutil.copytree(GENERATED / "fourbar_force", legacy)
    (legacy / MANIFEST).unlink()
    assert run("compile", FOURBAR, "-o", legacy)[0] == 0
    assert (legacy / MANIFEST).is_file()
    # ... but a stray entry in the tool's own directory is the user's
    (out / "sim").mkdir()
    code, _, err = run("compile", FOURBAR, "-o", out)
    assert code == 2 and (out / "sim").is_dir()
    one_error(err, '"sim"')


def test_the_committed_outputs_carry_the_manifest() -> None:
    from compiler.output import VERIFY_FILES  # a verdict of balance verify: not committed

    for d in sorted(p for p in GENERATED.iterdir() if p.is_dir()):
        doc = json.loads((d / MANIFEST).read_text(encoding="utf-8"))
        names = {p.name for p in d.iterdir()} - {MANIFEST, *VERIFY_FILES}
        assert sorted(doc["entries"]) == sorted(names)


def test_verify_and_sweep_refuse_a_directory_they_did_not_write(tmp_path: Path) -> None:
    # before: verify wrote into (and replaced model/ of) any directory; sweep wrote anywhere
    out = tmp_path / "mine"
    out.mkdir()
    (out / "model").mkdir()
    (out / "model" / "thesis.tex").write_text("x\n", encoding="utf-8")
    before = tree(tmp_path)
    code, _, err = run("verify", FOURBAR, "--no-dynamic", "-o", out)
    assert code == 2
    one_error(err, str(out))
    rrr = REPO / "specs" / "fourbar_rrr.yaml"
    code, _, err = run("sweep", rrr, "alpha", "--points", "5", "-o", out)
    assert code == 2
    one_error(err, str(out))
    code, _, err = run("sweep", rrr, "alpha", "--points", "5", "-o", out / "model" / "thesis.tex")
    assert code == 2
    one_error(err, "not a directory")
    assert tree(tmp_path) == before


def test_verify_and_sweep_outputs_from_before_manifests_are_the_tools(tmp_path: Path) -> None:
    old = tmp_path / "old"
    shutil.copytree(GENERATED / "fourbar_force", old / "model")
    (old / "model" / MANIFEST).unlink()
    for name in ("verify_fourbar_force.png", "verify_fourbar_force.json"):
        (old / name).write_bytes(b"old")
    code, _, err = run("verify", FOURBAR, "--no-dynamic", "-o", old)
    assert code == 0, err
    doc = json.loads((old / MANIFEST).read_text(encoding="utf-8"))
    assert "model" in doc["entries"] and "verify_fourbar_force.csv" in doc["entries"]
    # compile replaces whole directories: there the old result files are not the tool's
    code, _, err = run("compile", FOURBAR, "-o", tmp_path / "res")
    (tmp_path / "res2").mkdir()
    (tmp_path / "res2" / "verify_x.png").write_bytes(b"?")
    code, _, err = run("compile", FOURBAR, "-o", tmp_path / "res2")
    assert code == 2 and (tmp_path / "res2" / "verify_x.png").read_bytes() == b"?"


# ---- 2. atomic replacement, concurrency ------------------------------------------------------
def test_concurrent_compiles_into_one_directory_serialise(tmp_path: Path) -> None:
    # before: the second compile's rename failed while the first had the old output aside
    out = tmp_path / "out"
    other = tmp_path / "other.yaml"
    other.write_text(FOURBAR_TEXT.replace("mass: 1 kg", "mass: 1.25 kg", 1), encoding="utf-8")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    argv = [sys.executable, "-m", "compiler.cli", "compile"]
    procs = [
        subprocess.Popen([*argv, str(s), "-o", str(out)], env=env, stderr=subprocess.PIPE)
        for s in (FOURBAR, other, FOURBAR, other)
    ]
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    doc = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    for name, sha in doc["entries"].items():  # one compile's complete output, not a mix
        assert hashlib.sha256((out / name).read_bytes()).hexdigest() == sha, name
    assert sorted(p.name for p in tmp_path.iterdir()) == ["other.yaml", "out"]


def test_without_rename_exchange_the_fallback_still_replaces_whole(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "out"
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    other = _spec(tmp_path, "other", FOURBAR_TEXT.replace("mass: 1 kg", "mass: 1.25 kg", 1))
    monkeypatch.setattr(compiler.output, "_exchange", lambda a, b: False)
    assert run("compile", other, "-o", out)[0] == 0
    doc = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    assert doc["spec"]["sha256"] == hashlib.sha256(other.read_bytes()).hexdigest()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["other.yaml", "out"]


def test_a_stranded_temporary_directory_is_removed_by_the_next_compile(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    # named as mkdtemp names them (eight characters; issue 20: the name is checked too)
    stranded = tmp_path / ".out.tmp-killed00"  # what a kill -9 after the swap leaves
    shutil.copytree(out, stranded)
    (tmp_path / ".out.tmp-empty000").mkdir()  # ... or before the first file
    (tmp_path / ".out.tmp-partial0").mkdir()  # ... or while the manifest was written
    (tmp_path / ".out.tmp-partial0" / (MANIFEST + ".part")).write_text('{"to', encoding="utf-8")
    shutil.copytree(out, tmp_path / ".out.tmp-aside000" / "old")  # ... or in the fallback swap
    user = tmp_path / ".out.tmp-mine"  # not the tool's: kept
    user.mkdir()
    (user / "x").write_text("x\n", encoding="utf-8")
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.tmp-mine", "out"]


# ---- 3. write failures are the user's: exit 2, one line, old output intact -------------------
def test_an_unwritable_parent_is_exit_2_and_the_old_output_intact(tmp_path: Path) -> None:
    # before: exit 3 ("internal error")
    if shutil.which("chattr") is None:
        pytest.skip("chattr not available")
    parent = tmp_path / "ro"
    parent.mkdir()
    out = parent / "out"
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    before = tree(tmp_path)
    if subprocess.run(["chattr", "+i", str(parent)], capture_output=True).returncode != 0:
        pytest.skip("chattr +i not permitted here")
    try:  # immutable: even root cannot create the temporary directory beside `out`
        code, _, err = run("compile", FOURBAR, "-o", out)
    finally:
        subprocess.run(["chattr", "-i", str(parent)], check=True)
    assert code == 2
    one_error(err, str(out), "cannot write", "not permitted")
    assert tree(tmp_path) == before


def test_a_path_under_a_regular_file_is_exit_2(tmp_path: Path) -> None:
    f = tmp_path / "file"
    f.write_text("keep\n", encoding="utf-8")
    for cmd in (["compile", FOURBAR], ["verify", FOURBAR, "--no-dynamic"]):
        code, _, err = run(*cmd, "-o", f / "sub" / "out")
        assert code == 2
        one_error(err, "not a directory")
    assert tree(tmp_path) == {"file": b"keep\n"}


@pytest.mark.parametrize(
    ("err", "reason"),
    [(errno.ENOSPC, "No space left on device"), (errno.EACCES, "Permission denied")],
)
def test_a_full_disk_is_exit_2_and_the_old_output_intact(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, err: int, reason: str
) -> None:
    # before: exit 3
    out = tmp_path / "out"
    assert run("compile", FOURBAR, "-o", out)[0] == 0
    before = tree(tmp_path)
    real = compiler.output._write_file
    calls = []

    def failing(path: Path, text: str) -> None:
        calls.append(path)
        if len(calls) == 3:  # part way through the new output
            with open(path, "w", encoding="utf-8") as f:
                f.write(text[: len(text) // 2])
            raise OSError(err, os.strerror(err), str(path))
        real(path, text)

    monkeypatch.setattr(compiler.output, "_write_file", failing)
    code, _, stderr = run("compile", FOURBAR, "-o", out)
    assert code == 2
    one_error(stderr, "cannot write", reason)
    assert tree(tmp_path) == before


# ---- 4. names -------------------------------------------------------------------------------
def _spec(tmp: Path, name: str, text: str) -> Path:
    p = tmp / f"{name}.yaml"
    p.write_text(text, encoding="utf-8")
    return p


NAME_CASES = {
    # before: compiled, and Drake refused the model (links and joints share a namespace)
    "joint_like_body": (
        FOURBAR_TEXT.replace("    A: {type: revolute", "    coupler: {type: revolute").replace(
            "[A, C]", "[coupler, C]"
        ),
        "mechanism.joints.coupler",
    ),
    # before: exit 3
    "body_world": (
        FOURBAR_TEXT.replace("    coupler:   ", "    world:   ").replace("coupler.", "world."),
        "mechanism.bodies.world: 'world' is reserved",
    ),
    "body_like_counterweight": (
        FOURBAR_TEXT.replace("    coupler:   ", "    crank__cw:   ").replace(
            "coupler.", "crank__cw."
        ),
        "counterweight link of crank",
    ),
    "body_like_weld": (
        FOURBAR_TEXT.replace("    coupler:   ", "    ground_weld:   ").replace(
            "coupler.", "ground_weld."
        ),
        "welds ground",
    ),
}


@pytest.mark.parametrize("case", sorted(NAME_CASES))
def test_names_the_model_cannot_hold_are_located_errors(case: str, tmp_path: Path) -> None:
    text, needle = NAME_CASES[case]
    spec = _spec(tmp_path, case, text)
    out = tmp_path / "out"
    code, _, err = run("compile", spec, "-o", out)
    assert code == 2, err
    one_error(err, f"{spec}:", needle)
    assert not out.exists()


def test_two_specs_with_one_name_in_one_command(tmp_path: Path) -> None:
    # before: the second silently replaced the first's output
    a, b = _spec(tmp_path, "a", FOURBAR_TEXT), _spec(tmp_path, "b", FOURBAR_TEXT)
    for cmd in ("check", "compile"):
        code, _, err = run(cmd, a, b)
        assert code == 2
        line = FOURBAR_TEXT.splitlines().index("name: fourbar_force") + 1
        assert f"error: {b}:{line}:1: name:" in err and "a.yaml" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.yaml", "b.yaml"]


def test_every_generated_sdf_name_comes_from_the_names_module() -> None:
    """The emitter and the loader's check use compiler.ir.names: every link and joint of the
    committed models is a name of the IR or one the module generates."""
    import re

    from compiler import documents
    from compiler.ir import names
    from compiler.pipeline import ArmCompileResult

    for d in sorted(p for p in GENERATED.iterdir() if p.is_dir()):
        spec = REPO / "specs" / f"{d.name}.yaml"
        assert spec.exists(), d
        if documents.format_of_text(spec.read_text()) is not documents.MECHANISM:
            continue  # a robot or block: tests/test_robot_cli.py checks its names
        result = shipped.result(d.name)
        sdf = (d / "balanced.sdf").read_text(encoding="utf-8")
        found = set(re.findall(r'<(?:link|joint) name="([^"]+)"', sdf))
        if isinstance(result, ArmCompileResult):  # a serial arm: spec names and generated
            arm = result.spec.arm
            known = {lk.name for lk in arm.links} | set(arm.joints)
            for c in arm.counterweights:
                cw = names.counterweight_link(c.link)
                known |= {cw, names.counterweight_weld(cw)}
            known |= {x for disc in arm.discs for x in (disc.name, names.disc_axle(disc.name))}
            assert found and found <= known, found - known
            continue
        m = result.balanced
        known = {b.name for b in m.bodies} | {j.name for j in m.joints} | {names.WELD_JOINT}
        for b in m.bodies:
            for i, _ in enumerate(b.counterweights):
                link = names.counterweight_link(b.name, i)
                known |= {link, names.counterweight_weld(link)}
        known |= {x for c in m.counter_rotations for x in (c.name, names.disc_axle(c.name))}
        sdf = (d / "balanced.sdf").read_text(encoding="utf-8")
        found = set(re.findall(r'<(?:link|joint) name="([^"]+)"', sdf))
        assert found and found <= known, found - known


# ---- 6. free text and diagnostics -----------------------------------------------------------
def test_a_long_description_is_wrapped_in_the_derivation(tmp_path: Path) -> None:
    # before: one 200,000-character line (TeX's buffer overflows)
    words = " ".join(["balance"] * 19_950) + " " + "x" * 40_000 + " a_b%c\\d"
    assert 199_000 < len(words) <= 200_000
    text = FOURBAR_TEXT.replace(
        "description: In-line", f"description: {json.dumps(words)}\nx_: In-line", 1
    ).replace("\nx_: In-line four-bar", "\n# In-line four-bar", 1)
    spec = _spec(tmp_path, "long", text)
    out = tmp_path / "out"
    code, _, err = run("compile", spec, "-o", out)
    assert code == 0, err
    tex = (out / "derivation.tex").read_text(encoding="utf-8")
    assert max(len(line) for line in tex.splitlines()) < 400
    assert "xxxxxxxx%\n" in tex and r"a\_b\%c\textbackslash{}d" in tex
    too_long = _spec(tmp_path, "too_long", text.replace(json.dumps(words), "y" * 200_001))
    code, _, err = run("check", too_long)
    assert code == 2
    one_error(err, "description: must be at most 200000 characters")


def test_a_description_of_the_largest_accepted_length_compiles_in_tex(tmp_path: Path) -> None:
    """200,000 characters on one line (the limit) and a word longer than a line."""
    if shutil.which("latexmk") is None:
        pytest.skip("latexmk is not on PATH")
    from tests.test_emit_latex import _latexmk

    words = "x" * 5_000 + " " + " ".join(["balance"] * 24_370)
    words += " " + "y" * (200_000 - len(words) - 1)
    assert len(words) == 200_000
    text = FOURBAR_TEXT.replace(
        "description: In-line four-bar", f"description: {json.dumps(words)}\n# four-bar", 1
    )
    out = tmp_path / "out"
    code, _, err = run("compile", _spec(tmp_path, "longest", text), "-o", out)
    assert code == 0, err
    _latexmk(tmp_path, "longest", (out / "derivation.tex").read_text(encoding="utf-8"))


def test_a_document_too_large_is_one_error(tmp_path: Path) -> None:
    # before: one error and some 6,700 follow-on lines
    points = "".join(f"        P{i}: [{i}, 0]\n" for i in range(40_000))
    text = FOURBAR_TEXT.replace("        C: [300 mm, 0]\n", "        C: [300 mm, 0]\n" + points, 1)
    code, _, err = run("check", _spec(tmp_path, "big", text))
    assert code == 2
    one_error(err, "document too large")


def test_a_newline_in_a_file_name_cannot_forge_a_line(tmp_path: Path) -> None:
    # before: the name was printed raw, so a second "error:" line appeared
    spec = _spec(tmp_path, "x\nerror: forged", FOURBAR_TEXT + "colour: 1\n")
    code, _, err = run("check", spec)
    assert code == 2
    one_error(err, "x\\nerror: forged.yaml")
    code, _, err = run("check", tmp_path / "missing\rerror: x.yaml")
    assert code == 2
    one_error(err, "missing\\rerror")


# ---- 7. --check reports stray directories ---------------------------------------------------
def test_check_reports_a_stray_directory(tmp_path: Path) -> None:
    # before: only stray files were reported; a directory passed as up to date
    out = tmp_path / "fourbar_force"
    shutil.copytree(GENERATED / "fourbar_force", out)
    assert run("compile", "--check", "-o", out, FOURBAR)[0] == 0
    (out / "sim").mkdir()
    code, _, err = run("compile", "--check", "-o", out, FOURBAR)
    assert code == 1
    assert '"sim" (directory not produced by compile)' in err, err


# ---- 8. plant.py's own command line ---------------------------------------------------------
def _plant(tmp: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(GENERATED / "fourbar_force" / "plant.py"), *args],
        cwd=tmp,
        capture_output=True,
        text=True,
        timeout=300,
        env=dict(os.environ, MPLBACKEND="Agg"),
    )


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("--dt=-1e-4",), "--dt: must be a finite number > 0"),
        (("--dt", "0"), "--dt: must be a finite number > 0"),
        (("--dt", "nan"), "--dt: must be a finite number > 0"),
        (("--dt", "0.05"), "steps per crank turn: at least 8"),
        (("--cycles", "0"), "--cycles: must be 1 to 100"),
        (("--cycles", "1.5"), "--cycles: not a whole number"),
        (("--out", "/dev/null"), "not a directory"),
    ],
)
def test_plant_py_rejects_bad_arguments(tmp_path: Path, args: tuple[str, ...], needle: str) -> None:
    # before: a Drake assertion or a traceback
    pytest.importorskip("pydrake")
    proc = _plant(tmp_path, *args)
    assert proc.returncode == 2, proc.stderr
    assert needle in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
    assert list(tmp_path.iterdir()) == []


def test_plant_py_warns_about_a_coarse_step_and_claims_its_directory(tmp_path: Path) -> None:
    # before: at --dt 0.01 the balanced peak force was printed without a word
    pytest.importorskip("pydrake")
    proc = _plant(tmp_path, "--dt", "0.01", "--out", "sim")
    assert proc.returncode == 0, proc.stderr
    assert "warning: --dt 0.01 s is 10 steps per crank turn (fewer than 360" in proc.stderr
    doc = json.loads((tmp_path / "sim" / MANIFEST).read_text(encoding="utf-8"))
    assert sorted(doc["entries"]) == ["shaking.png", "shaking_balanced.csv", "shaking_original.csv"]
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "shaking.png").write_bytes(b"my figure")
    proc = _plant(tmp_path, "--dt", "0.01", "--out", "mine")
    assert proc.returncode == 2 and "refusing" in proc.stderr, proc.stderr
    assert (tmp_path / "mine" / "shaking.png").read_bytes() == b"my figure"
