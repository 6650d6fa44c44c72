"""Issue 20, items 4, 7-12, 15: no internal error (exit 3) from any input. Crafted compiled
directories, huge or non-regular files, deep nesting, huge counts, bad Dask addresses and
odd names are located errors (exit 2, nothing written). In-process through the real
command line (typer's CliRunner); each test failed on the code before the fix."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from compiler.cli import app

REPO = Path(__file__).resolve().parents[1]
GENERATED = REPO / "generated"
LONG = "x" * 300  # longer than NAME_MAX (255): ENAMETOOLONG


def run(*args: object) -> tuple[int, str, str]:
    """`balance ARGS` in this process: (exit code, stdout, stderr); an exception that
    escapes the command (a bug: exit 3 from main()) fails the test."""
    r = CliRunner().invoke(app, [str(a) for a in args])
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise r.exception
    return r.exit_code, r.stdout, r.stderr


def one_error(stderr: str) -> str:
    lines = stderr.splitlines()
    assert lines and all(line.startswith("error: ") for line in lines), stderr
    assert "Traceback" not in stderr and "internal error" not in stderr, stderr
    return stderr


# ---- item 12: odd names on the command line ---------------------------------------------
@pytest.mark.parametrize("name", ["", ".", "..", "/", "x/..", ".yaml"])
def test_new_with_an_empty_or_dot_name_is_exit_2(name: str, tmp_path: Path) -> None:
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        code, _, err = run("new", "fourbar", name)
    finally:
        os.chdir(cwd)
    assert code == 2, err
    assert "name" in one_error(err)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", ["verify", "view", "check", "compile"])
def test_a_file_name_too_long_is_exit_2(command: str, tmp_path: Path) -> None:
    code, _, err = run(command, tmp_path / LONG)
    assert code == 2, err
    assert "File name too long" in one_error(err)


# ---- item 9: deep nesting, endless files, non-regular files the tool reads ---------------
FOURBAR = REPO / "specs" / "fourbar_force.yaml"


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("".join(" " * i + "k:\n" for i in range(1000)), 65),  # block mappings
        ("a: " + "[" * 1000 + "]" * 1000 + "\n", 1),  # flow sequences
        ('{"a":' * 1000 + "1" + "}" * 1000 + "\n", 1),  # JSON is YAML
    ],
)
def test_a_spec_nested_1000_levels_is_a_located_error(text: str, line: int, tmp_path: Path) -> None:
    spec = tmp_path / "deep.yaml"
    spec.write_text(text, encoding="utf-8")
    for command in ("check", "compile"):
        code, _, err = run(command, spec, *(["-o", tmp_path / "o"] if command == "compile" else []))
        assert code == 2, err
        assert f"deep.yaml:{line}:" in err and "nested more than 64 levels deep" in one_error(err)
    assert not (tmp_path / "o").exists()


def test_check_of_an_endless_file_stops_at_the_size_limit() -> None:
    code, _, err = run("check", "/dev/zero")
    assert code == 2, err
    assert "/dev/zero:1:1: cannot read the spec: larger than 16 MiB" in one_error(err)


def _hang_guarded(fn: Any) -> Any:
    """fn() in a thread: a read that blocks forever (a FIFO) fails the test, not the run."""
    import threading

    box: list[Any] = []
    t = threading.Thread(target=lambda: box.append(fn()), daemon=True)
    t.start()
    t.join(120)
    assert box, "blocked (the read waits on a FIFO)"
    return box[0]


@pytest.mark.parametrize("damage", ["fifo", "symlink_zero", "deep", "directory", "not_a_dict"])
def test_a_damaged_cache_entry_is_a_miss(
    damage: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from compiler import cache

    monkeypatch.setenv("BALANCE_CACHE_DIR", str(tmp_path / "cache"))
    spec = tmp_path / "s.yaml"
    spec.write_bytes(FOURBAR.read_bytes())
    k = cache.key(str(spec), spec.read_bytes())
    entry = tmp_path / "cache" / f"{k}.json"
    entry.parent.mkdir()
    if damage == "fifo":
        os.mkfifo(entry)
    elif damage == "symlink_zero":
        entry.symlink_to("/dev/zero")
    elif damage == "deep":
        entry.write_text("[" * 100_000 + "]" * 100_000, encoding="utf-8")
    elif damage == "directory":
        entry.mkdir()
    else:
        entry.write_text('["format", 1]', encoding="utf-8")
    assert _hang_guarded(lambda: cache.load(k)) is None
    code, _, err = _hang_guarded(lambda: run("compile", spec, "-o", tmp_path / "o"))
    assert code == 0, err
    assert (tmp_path / "o" / "design.json").is_file()


@pytest.mark.parametrize("kind", ["deep", "fifo", "huge"])
def test_an_odd_manifest_is_not_the_tools(kind: str, tmp_path: Path) -> None:
    """A deeply nested, non-regular or huge .balance-manifest.json in an output directory:
    the directory is not recognised as the tool's (exit 2, nothing replaced)."""
    out = tmp_path / "o"
    out.mkdir()
    (out / "notes.txt").write_bytes(b"mine")
    manifest = out / ".balance-manifest.json"
    if kind == "deep":
        manifest.write_text("[" * 100_000 + "]" * 100_000, encoding="utf-8")
    elif kind == "fifo":
        os.mkfifo(manifest)
    else:
        doc = {"tool": "balance-compiler", "entries": {"notes.txt": None}, "pad": "x" * 5 * 2**20}
        manifest.write_text(json.dumps(doc), encoding="utf-8")
    code, _, err = _hang_guarded(lambda: run("compile", FOURBAR, "-o", out))
    assert code == 2, err
    one_error(err)
    assert (out / "notes.txt").read_bytes() == b"mine"


# ---- items 4 and 7: a crafted design.json is bounded as a spec is -----------------------
def _set(doc: Any, dotted: str, value: Any) -> None:
    *parents, last = dotted.split(".")
    for p in parents:
        doc = doc[int(p)] if isinstance(doc, list) else doc[p]
    if isinstance(doc, list):
        doc[int(last)] = value
    else:
        doc[last] = value


DEEP = "[" * 100_000 + "]" * 100_000
LINKAGE_EDITS = [
    ("spec.name", "/tmp/relB_abs_name", "spec.name"),
    ("spec.name", "../../../x", "spec.name"),
    ("spec.name", "fourbar\nerror: forged", "spec.name"),
    ("spec.name", "x" * 65, "spec.name"),
    ("design.strategy", "counterweights\nerror: forged", "design.strategy"),
    ("design.claims", ["shaking_force\nerror: x"], "design.claims[0]"),
    (
        "design.claims",
        0.5,
        "design.claims",
    ),  # found by make fuzz: a TypeError choosing the verifier
    ("design", [], "design"),
    ("verification.samples", 0.5, "verification.samples"),
    ("verification.samples", 1e12, "verification.samples"),
    ("verification.samples", 10**12, "verification.samples"),
    ("verification.samples", 1, "verification.samples"),
    ("verification.samples", True, "verification.samples"),
    ("verification.cycles", 10**9, "verification.cycles"),
    ("verification.random_states.seed", -5, "verification.random_states.seed"),
    ("verification.random_states.draws", 1e9, "verification.random_states.draws"),
    ("verification.random_states.draws", 10**9, "verification.random_states.draws"),
    ("verification.random_states.min_accepted", 65, "verification.random_states.min_accepted"),
    ("verification.random_states.spread", float("nan"), "verification.random_states.spread"),
    ("verification.tolerances", {}, "verification.tolerances.force_ratio"),
    ("verification.tolerances", "1e-9", "verification.tolerances"),
    ("verification.tolerances.force_ratio", "1e-9", "verification.tolerances.force_ratio"),
    ("verification.tolerances.dynamic_time_step", 0, "verification.tolerances.dynamic_time_step"),
    ("verification.drive.duration", 1e-300, "verification.drive.duration"),
    ("verification.drive.duration", 1e300, "verification.drive.duration"),
    ("verification.drive.inputs.0.joint", "O\nerror: x", "verification.drive.inputs[0].joint"),
    ("verification.drive.inputs.0.rate", float("inf"), "verification.drive.inputs[0].rate"),
    ("verification.drive.inputs.0.rate", 0.0, "verification.drive.inputs[0].rate"),
    # found by make fuzz: the closure walked from 0 to 1e12 rad (hung for minutes)
    ("verification.drive.inputs.0.position0", 1e12, "verification.drive.inputs[0].position0"),
    ("verification.drive.inputs", [], "verification.drive.inputs"),
    ("verification.models.balanced", "../balanced.sdf", "verification.models.balanced"),
    ("verification.models.balanced", "/etc/passwd", "verification.models.balanced"),
    ("verification.models", DEEP, "design.json"),
]


def _crafted(tmp_path: Path, name: str, dotted: str, value: Any) -> Path:
    d = tmp_path / name
    shutil.copytree(GENERATED / name, d)
    (d / "verification.json").unlink(missing_ok=True)
    record = d / "design.json"
    doc = json.loads(record.read_text(encoding="utf-8"))
    if value is DEEP:
        _set(doc, dotted, "@DEEP@")
        record.write_text(json.dumps(doc).replace('"@DEEP@"', DEEP), encoding="utf-8")
    else:
        _set(doc, dotted, value)
        record.write_text(json.dumps(doc), encoding="utf-8")
    return d


def _refused(d: Path, where: str, tmp_path: Path, command: str = "verify") -> None:
    before = sorted(p.name for p in d.iterdir())
    report = tmp_path / "report"
    args = ("-o", report, "--no-dynamic") if command == "verify" else ("-o", tmp_path / "v.html")
    code, out, err = run(command, d, *args)
    assert code == 2, (out, err)
    one_error(err)
    assert f"design.json:1:1: {where}" in err or where == "design.json", err
    assert not any(line.startswith(("error: forged", "error: x")) for line in err.splitlines())
    assert sorted(p.name for p in d.iterdir()) == before  # no verdict written
    assert not report.exists() and not (tmp_path / "v.html").exists()
    assert not Path("/tmp/relB_abs_name").exists()


@pytest.mark.parametrize(("dotted", "value", "where"), LINKAGE_EDITS)
def test_a_crafted_linkage_record_is_refused_located(
    dotted: str, value: Any, where: str, tmp_path: Path
) -> None:
    _refused(_crafted(tmp_path, "fourbar_force", dotted, value), where, tmp_path)


@pytest.mark.parametrize(
    ("dotted", "value", "where"),
    [
        ("spec.name", "../../x", "spec.name"),
        ("spec.name", "arm\nerror: forged", "spec.name"),
        ("verification.samples", 0.5, "verification.samples"),
        ("verification.samples", 10**12, "verification.samples"),
        ("verification.seed", -5, "verification.seed"),
        ("verification.tolerance", "1e-9", "verification.tolerance"),
        ("verification.tolerance", {}, "verification.tolerance"),
        ("verification.joints", [], "verification.joints"),
        ("verification.gravity", [0, 0], "verification.gravity"),
        ("verification.joints", DEEP, "design.json"),
        ("design.decoupled.joint1.k", 0.0, "design.decoupled.joint1.k"),
        ("design.decoupled", {}, "design.decoupled.joint1"),
    ],
)
def test_a_crafted_arm_record_is_refused_located(
    dotted: str, value: Any, where: str, tmp_path: Path
) -> None:
    _refused(_crafted(tmp_path, "serial_rrr_planar", dotted, value), where, tmp_path)


@pytest.mark.parametrize(
    ("dotted", "value", "where"),
    [
        ("spec.name", "/tmp/relB_abs_name", "spec.name"),
        ("verification.random_states.draws", 10**9, "verification.random_states.draws"),
        ("verification.random_states.seed", -5, "verification.random_states.seed"),
        ("verification.tolerance", "x", "verification.tolerance"),
        ("verification.drive.t", [0.0, 1.0], "verification.drive.t"),
        ("verification.drive.t.1", float("nan"), "verification.drive.t[1]"),
        ("verification.inputs.0", "O\nerror: x", "verification.inputs[0]"),
        ("design.claims", 0.5, "design.claims"),  # found by make fuzz (a TypeError)
        ("verification.drive.t", list(range(360)), "verification.drive"),  # make fuzz too
        ("verification.drive.t.2", 0.0, "verification.drive"),
        ("design.strategy", "a\nerror: x", "design.strategy"),
    ],
)
def test_a_crafted_robot_record_is_refused_located(
    dotted: str, value: Any, where: str, tmp_path: Path
) -> None:
    _refused(_crafted(tmp_path, "scott_russell", dotted, value), where, tmp_path)


@pytest.mark.parametrize("name", ["fourbar\nerror: forged", "../../x", "/tmp/relB_abs_name"])
def test_view_refuses_a_crafted_name(name: str, tmp_path: Path) -> None:
    d = _crafted(tmp_path, "fourbar_force", "spec.name", name)
    _refused(d, "spec.name", tmp_path, command="view")


# ---- item 8: a serial arm's broken model file is bad input, as a linkage's --------------
@pytest.mark.parametrize("name", ["serial_rrr_planar", "fourbar_force"])
@pytest.mark.parametrize("damage", ["empty", "nan_mass", "not_xml"])
def test_an_empty_or_nan_mass_model_is_a_located_error(
    name: str, damage: str, tmp_path: Path
) -> None:
    d = tmp_path / name
    shutil.copytree(GENERATED / name, d)
    (d / "verification.json").unlink(missing_ok=True)
    sdf = d / "balanced.sdf"
    text = sdf.read_text(encoding="utf-8")
    if damage == "empty":
        sdf.write_text("", encoding="utf-8")
    elif damage == "nan_mass":
        start = text.index("<mass>")
        end = text.index("</mass>", start)
        sdf.write_text(text[:start] + "<mass>nan" + text[end:], encoding="utf-8")
    else:
        sdf.write_text(text[: len(text) // 2], encoding="utf-8")
    code, out, err = run("verify", d, "--no-dynamic", "-o", tmp_path / "report")
    assert code == 2, (out, err)
    assert "balanced.sdf:1:1: cannot load the model" in one_error(err)
    assert not (d / "verification.json").exists()


# ---- item 15: a study's own values are SI and silent ------------------------------------
def _study_file(tmp_path: Path, sampling: str, **params: str) -> Path:
    lines = ["study_version: 1", "name: s", "parameters:"]
    for name, body in params.items():
        lines.append(f"  {name}: {body}")
    lines += ["sampling:", *(f"  {x}" for x in sampling.split(";")), "batch_size: 2"]
    path = tmp_path / "study.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_a_study_over_a_mass_warns_nothing(tmp_path: Path) -> None:
    study = _study_file(
        tmp_path,
        "method: grid",
        crank_mass="{path: mechanism.bodies.crank.mass, range: [0.5 kg, 2 kg], steps: 3}",
    )
    code, out, err = run("study", FOURBAR, study, "-o", tmp_path / "o")
    assert code == 0, (out, err)
    assert "has no unit" not in err and "warning" not in err, err
    table = (tmp_path / "o" / "table.csv").read_text(encoding="utf-8").splitlines()
    assert len(table) == 4  # the header and the 3 points, each compiled with its mass


# ---- item 10: huge counts are refused at a stated cap, located --------------------------
GRID = "{path: mechanism.bodies.crank.mass, range: [0.5 kg, 2 kg], steps: %d}"
GRID2 = "{path: mechanism.bodies.coupler.mass, range: [0.5 kg, 2 kg], steps: %d}"
GRID3 = "{path: mechanism.bodies.rocker.mass, range: [0.5 kg, 2 kg], steps: %d}"
SAMPLED = "{path: mechanism.bodies.crank.mass, range: [0.5 kg, 2 kg]}"


@pytest.mark.parametrize(
    ("sampling", "params", "where"),
    [
        ("method: grid", {"a": GRID % 40000, "b": GRID2 % 40000}, "study.yaml:3:1: parameters"),
        (
            "method: grid",
            {"a": GRID % 100000, "b": GRID2 % 100000, "c": GRID3 % 100000},
            "study.yaml:3:1: parameters",
        ),
        ("method: sobol;points: 10000000", {"a": SAMPLED}, "sampling.points"),
        ("method: random;points: 10000000", {"a": SAMPLED}, "sampling.points"),
        ("method: latin-hypercube;points: 100001", {"a": SAMPLED}, "sampling.points"),
    ],
)
def test_a_study_over_the_point_cap_is_refused(
    sampling: str, params: dict[str, str], where: str, tmp_path: Path
) -> None:
    study = _study_file(tmp_path, sampling, **params)
    code, out, err = run("study", FOURBAR, study, "-o", tmp_path / "o")
    assert code == 2, (out, err)
    assert where in one_error(err)
    assert "100000" in err
    assert not (tmp_path / "o").exists()


def test_a_sweep_over_the_point_cap_is_refused(tmp_path: Path) -> None:
    code, out, err = run(
        "sweep",
        REPO / "specs" / "fourbar_rrr.yaml",
        "alpha",
        "--points",
        100_000_000,
        "-o",
        tmp_path / "o",
    )
    assert code == 2, (out, err)
    assert "--points: 3 to 10001 alpha values" in one_error(err)
    assert not (tmp_path / "o").exists()


# ---- item 11: Dask addresses, a lost scheduler, no worker left ---------------------------
STUDY = REPO / "specs" / "studies" / "fourbar_rrr_geometry.yaml"
RRR = REPO / "specs" / "fourbar_rrr.yaml"


@pytest.mark.parametrize(
    "address", ["garbage", "http://127.0.0.1:8786", "ucx://127.0.0.1:8786", "inproc://x", ""]
)
def test_a_bad_scheduler_address_is_exit_2_naming_it(address: str, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    code, out, err = run("study", RRR, STUDY, "--scheduler", address, "-o", tmp_path / "o")
    assert code == 2, (out, err)
    assert f"--scheduler {address!r}: not a Dask scheduler address" in one_error(err)
    assert not (tmp_path / "o").exists()


def _cluster(tmp_path: Path) -> tuple[Any, Any, str]:
    """A Dask scheduler and one single-threaded worker, each its own process."""
    import subprocess
    import sys
    import time

    info = tmp_path / "scheduler.json"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    cli = [sys.executable, "-m"]
    sched = subprocess.Popen(
        [
            *cli[:2],
            "distributed.cli.dask_scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--scheduler-file",
            str(info),
            "--no-dashboard",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
    )
    for _ in range(600):
        if info.exists() and info.stat().st_size:
            break
        time.sleep(0.1)
    address = json.loads(info.read_text(encoding="utf-8"))["address"]
    worker = subprocess.Popen(
        [
            *cli[:2],
            "distributed.cli.dask_worker",
            address,
            "--nthreads",
            "1",
            "--nworkers",
            "1",
            "--no-dashboard",
            "--no-nanny",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        cwd=REPO,
    )
    return sched, worker, address


def _study_until_a_part(tmp_path: Path, address: str, **env: str) -> Any:
    import subprocess
    import sys
    import time

    out = tmp_path / "o"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "compiler.cli",
            "study",
            str(RRR),
            str(STUDY),
            "--scheduler",
            address,
            "-o",
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO,
        env={**os.environ, **env},
    )
    for _ in range(3000):  # until the first batch is written (a bounded wait, not a timing)
        if list((out / "parts").glob("batch-*.csv")) or proc.poll() is not None:
            break
        time.sleep(0.1)
    assert proc.poll() is None, proc.communicate()
    return proc


@pytest.mark.parametrize("killed", ["scheduler", "worker"])
def test_a_lost_scheduler_or_worker_is_exit_2_rerun_to_resume(killed: str, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    sched, worker, address = _cluster(tmp_path)
    try:
        proc = _study_until_a_part(tmp_path, address, BALANCE_DASK_WAIT="4")
        (worker if killed == "worker" else sched).kill()
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 2, err
        assert "Traceback" not in err and "internal error" not in err, err
        assert "rerun the same command to resume" in err, err
        if killed == "worker":
            assert f"warning: dask: no worker left on the scheduler {address}" in err, err
            assert f"no worker on the Dask scheduler {address} for 4 s" in err, err
        else:
            assert f"lost the Dask scheduler {address}" in err, err
        assert list((tmp_path / "o" / "parts").glob("batch-*.csv"))  # what was done is kept
    finally:
        for p in (worker, sched):
            p.kill()
            p.wait()


@pytest.mark.parametrize("name", ["fourbar_force", "serial_rrr_planar"])
@pytest.mark.parametrize("command", ["verify", "view"])
def test_a_model_file_that_is_not_utf8_is_a_located_error(
    command: str, name: str, tmp_path: Path
) -> None:
    """Found by make fuzz: view read the linkage's models raw, verify the arm's
    (UnicodeDecodeError)."""
    d = tmp_path / name
    shutil.copytree(GENERATED / name, d)
    sdf = d / "balanced.sdf"
    sdf.write_bytes(b"\xff\xfe" + sdf.read_bytes())
    out = (
        ["-o", tmp_path / "r", "--no-dynamic"]
        if command == "verify"
        else ["-o", tmp_path / "p.html"]
    )
    code, _, err = run(command, d, *out)
    assert code == 2, err
    assert "balanced.sdf:1:1: cannot" in one_error(err)


@pytest.mark.parametrize("spec", ["scott_russell"])
def test_a_robot_spec_seed_is_bounded_as_the_record_is(spec: str, tmp_path: Path) -> None:
    """A robot's seed of -5 compiled, and its verify then failed (numpy takes seeds >= 0)."""
    text = (REPO / "specs" / f"{spec}.yaml").read_text(encoding="utf-8")
    path = tmp_path / f"{spec}.yaml"
    path.write_text(text.replace("  seed: 1\n", "  seed: -5\n"), encoding="utf-8")
    code, _, err = run("check", path)
    assert code == 2, err
    assert "verify.seed" in one_error(err)
