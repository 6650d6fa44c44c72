"""End to end through the real `balance` command line: exit codes, located messages without
tracebacks, nothing written on bad input, atomic and deterministic output equal to the
committed generated/ files, `compile --check`, the import boundary of `compile`, `verify`
and `sweep`. In this process (typer's CliRunner, tests/clirun.py) except where the process
is the subject: the exit codes 2 and 1 of the console entry point, hash seeds, imports."""

from __future__ import annotations

import contextvars
import csv
import difflib
import io
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.clirun import TIMEOUT, _argv, _env, balance, balance_process  # noqa: F401 (re-exported)

REPO = Path(__file__).resolve().parents[1]
SPECS = sorted((REPO / "specs").glob("*.yaml"))
FOURBAR = REPO / "specs" / "fourbar_force.yaml"
RRR = REPO / "specs" / "fourbar_rrr.yaml"
SLIDER = REPO / "specs" / "slider_crank_force.yaml"
WRONG_CW = REPO / "tests" / "data" / "fourbar_wrong_cw.yaml"
GENERATED = REPO / "generated"


def no_traceback(proc: subprocess.CompletedProcess[str]) -> None:
    assert "Traceback" not in proc.stdout + proc.stderr, proc.stdout + proc.stderr


def edit(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1, f"{old!r} must occur once"
    return text.replace(old, new)


def line_of(text: str, needle: str) -> int:
    """1-based number of the only line containing `needle`."""
    hits = [n for n, line in enumerate(text.splitlines(), 1) if needle in line]
    assert len(hits) == 1, (needle, hits)
    return hits[0]


def write_spec(tmp: Path, name: str, text: str) -> Path:
    path = tmp / f"{name}.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def snapshot(root: Path) -> dict[str, tuple[bytes, int]]:
    """Every file and directory under `root` (relative name -> bytes, mtime in ns)."""
    out: dict[str, tuple[bytes, int]] = {}
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root).as_posix()
        out[rel] = (p.read_bytes() if p.is_file() else b"<dir>", p.stat().st_mtime_ns)
    return out


def differing(a: Path, b: Path) -> list[str]:
    """Files that differ between two directories (missing on either side included), each
    with the head of a unified diff."""
    from compiler.output import VERIFY_FILES  # balance verify's verdict: never committed

    names = sorted(
        ({p.name for p in a.iterdir()} | {p.name for p in b.iterdir()}) - set(VERIFY_FILES)
    )
    found = []
    for name in names:
        pa, pb = a / name, b / name
        if not (pa.is_file() and pb.is_file()):
            found.append(f"{name}: only in {a if pa.exists() else b}")
        elif pa.read_bytes() != pb.read_bytes():
            diff = difflib.unified_diff(
                pa.read_text(encoding="utf-8").splitlines(),
                pb.read_text(encoding="utf-8").splitlines(),
                str(pa),
                str(pb),
                lineterm="",
                n=1,
            )
            found.append(f"{name} differs:\n" + "\n".join(list(diff)[:12]))
    return found


FOURBAR_TEXT = FOURBAR.read_text(encoding="utf-8")
RRR_TEXT = RRR.read_text(encoding="utf-8")


# ---- 1. check: a located diagnostic, exit 2 ---------------------------------------------------
def test_check_reports_an_unknown_key_located_and_exits_2(tmp_path: Path) -> None:
    text = FOURBAR_TEXT.rstrip("\n") + "\n  foo: 1\n"  # inside the trailing `verify:` block
    assert text.splitlines()[-2].startswith("  samples:")
    spec = write_spec(tmp_path, "unknown_key", text)
    line = len(text.splitlines())
    proc = balance_process("check", spec)  # the console entry point's exit code, in a process
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    assert re.search(
        rf"^error: {re.escape(str(spec))}:{line}:3: verify\.foo: unknown key 'foo'",
        proc.stderr,
        re.M,
    ), proc.stderr
    assert ": ok:" not in proc.stdout


def test_check_accepts_the_example_specs() -> None:
    proc = balance("check", *SPECS)
    assert proc.returncode == 0, proc.stderr
    for spec in SPECS:
        assert f"{spec}: ok:" in proc.stdout, proc.stdout


# ---- 2. bad input writes nothing ----------------------------------------------------------------
NAME_CASES = {
    "quote": '"cou\'pler"',
    "double_quote": '"cou\\"pler"',
    "backslash": "'cou\\pler'",
    "latex_input": "'\\input{x}'",
    "html_tag": "'<b>'",
    "newline_escape": '"cou\\npler"',
}


@pytest.mark.parametrize("key", NAME_CASES.values(), ids=NAME_CASES.keys())
def test_compile_rejects_unsafe_body_names_and_writes_nothing(key: str, tmp_path: Path) -> None:
    old = "    coupler:          # link 2"
    text = edit(FOURBAR_TEXT, old, f"    {key}:          # link 2")
    spec = write_spec(tmp_path, "bad_name", text)
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    line = line_of(text, "# link 2")
    lines = proc.stderr.splitlines()
    # one diagnostic, on one line (a newline in the name must not split it)
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"error: {spec}:{line}:5: mechanism.bodies."), proc.stderr
    assert "identifier" in lines[0]
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad_name.yaml"]


def _negative_mass() -> str:
    return edit(
        FOURBAR_TEXT, "mass: 1 kg\n      com: [100 mm, 0]", "mass: -1 kg\n      com: [100 mm, 0]"
    )


def _non_grashof() -> str:  # crank 400 mm: s + l = 0.25 + 0.4 > p + q = 0.27 + 0.3
    return edit(FOURBAR_TEXT, "A: [200 mm, 0]", "A: [400 mm, 0]")


def _no_assembly() -> str:
    # base 600 mm, crank at 180 deg: |AC| = 0.8 m > coupler + rocker = 0.52 m
    text = edit(FOURBAR_TEXT, "C: [300 mm, 0]\n    crank", "C: [600 mm, 0]\n    crank")
    return edit(text, "angle: 0 deg", "angle: 180 deg")


def test_compile_rejects_a_negative_mass(tmp_path: Path) -> None:
    text = _negative_mass()
    spec = write_spec(tmp_path, "negative_mass", text)
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    line = line_of(text, "mass: -1 kg")
    assert proc.stderr.startswith(
        f"error: {spec}:{line}:7: mechanism.bodies.crank.mass: must be > 0"
    ), proc.stderr
    assert not out.exists()


def test_compile_rejects_a_non_grashof_four_bar(tmp_path: Path) -> None:
    spec = write_spec(tmp_path, "non_grashof", _non_grashof())
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    assert re.match(rf"error: {re.escape(str(spec))}:\d+:\d+: ", proc.stderr), proc.stderr
    assert "Grashof" in proc.stderr
    for length in ("0.4", "0.27", "0.25", "0.3"):  # crank, coupler, rocker, base in m
        assert re.search(rf"(?<![\d.]){re.escape(length)}(?![\d])", proc.stderr), length
    assert not out.exists()


def test_compile_rejects_a_four_bar_that_cannot_assemble(tmp_path: Path) -> None:
    spec = write_spec(tmp_path, "no_assembly", _no_assembly())
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    assert re.match(rf"error: {re.escape(str(spec))}:\d+:\d+: ", proc.stderr), proc.stderr
    assert "assemble" in proc.stderr and "initial" in proc.stderr, proc.stderr
    assert not out.exists()


@pytest.mark.parametrize(
    ("source", "old", "new", "field", "words"),
    [
        # a crank of zero length (A on the input pivot O)
        (
            FOURBAR,
            "A: [200 mm, 0]",
            "A: [0 mm, 0]",
            "mechanism.bodies.crank.points.A",
            "input link crank has zero length",
        ),
        # a coupler of zero length in the six-bar's four-bar
        (
            RRR,
            "B: [270 mm, 0]",
            "B: [0, 0]",
            "mechanism.bodies.coupler.points.B",
            "link coupler has zero length",
        ),
        # a counterweight radius so small that its mass would overflow (the passes also
        # refuse a non-finite mass: test_counterweights)
        (
            FOURBAR,
            "rocker: {radius: 250 mm}",
            "rocker: {radius: 1e-320 mm}",
            "balance.counterweights.rocker.radius",
            "out of range: a nonzero magnitude must be >= 1e-30 m",
        ),
        # ... and one that made the simulation's PD gains overflow (test_drake)
        (
            SLIDER,
            "rod: {radius: 100 mm}",
            "rod: {radius: 1e-300 mm}",
            "balance.counterweights.rod.radius",
            "out of range",
        ),
    ],
    ids=["zero_crank", "zero_coupler", "counterweight_mass_overflows", "gains_overflow"],
)
def test_degenerate_designs_are_located_errors(
    source: Path, old: str, new: str, field: str, words: str, tmp_path: Path
) -> None:
    """Found by fuzzing the shipped specs' numbers: each crashed the compiler before (the
    last two are now refused by the loader's range, the passes refuse them as well)."""
    text = edit(source.read_text(encoding="utf-8"), old, new)
    spec = write_spec(tmp_path, "degenerate", text)
    out = tmp_path / "out"
    for command in (("check", spec), ("compile", spec, "-o", out)):
        proc = balance(*command)
        assert proc.returncode == 2, proc.stdout + proc.stderr
        no_traceback(proc)
        assert re.match(
            rf"error: {re.escape(str(spec))}:\d+:\d+: {re.escape(field)}: ", proc.stderr
        ), proc.stderr
        assert words in proc.stderr, proc.stderr
    assert not out.exists()


def test_a_huge_counterweight_radius_still_draws(tmp_path: Path) -> None:
    """A 1000 km counterweight arm compiled to a derivation whose TikZ unit TeX could not
    read (6.5e-06cm): the sketch is now written in page coordinates (cm)."""
    text = edit(FOURBAR_TEXT, "crank: {radius: 100 mm}", "crank: {radius: 1e9 mm}")
    spec = write_spec(tmp_path, "huge", text)
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    tex = (out / "derivation.tex").read_text(encoding="utf-8")
    assert "[x=1cm, y=1cm]" in tex
    boxes = re.findall(
        r"useasboundingbox \(([-\d.]+),([-\d.]+)\) rectangle \(([-\d.]+),([-\d.]+)\)", tex
    )
    assert boxes
    for box in boxes:
        assert all(abs(float(v)) < 10.0 for v in box), box  # on the page, in cm


def test_a_failed_compile_leaves_the_previous_output_intact(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    proc = balance("compile", FOURBAR, "-o", out)
    assert proc.returncode == 0, proc.stderr
    before = snapshot(tmp_path)
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # no temporary directory left
    assert {"out/design.json", "out/plant.py", "out/balanced.sdf"} <= set(before)
    for name, text in [("negative_mass", _negative_mass()), ("non_grashof", _non_grashof())]:
        spec = write_spec(tmp_path, name, text)
        before[spec.name] = snapshot(tmp_path)[spec.name]
        proc = balance("compile", spec, "-o", out)
        assert proc.returncode == 2, proc.stdout + proc.stderr
        no_traceback(proc)
        # same files, same bytes, same mtimes, no temporary directory left beside `out`
        assert snapshot(tmp_path) == before, name


# ---- 3. determinism and golden files ------------------------------------------------------------
def test_compile_is_deterministic_and_matches_the_committed_output(tmp_path: Path) -> None:
    seeds = ("0", "12345")
    procs = {}
    for seed in seeds:  # both at once: default output generated/<name>/ under each cwd
        cwd = tmp_path / f"seed{seed}"
        cwd.mkdir()
        procs[seed] = subprocess.Popen(
            _argv("compile", *SPECS),
            cwd=cwd,
            env=_env(PYTHONHASHSEED=seed, BALANCE_CACHE="off"),  # derive, not recall
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
    for seed, p in procs.items():
        _, stderr = p.communicate(timeout=TIMEOUT)
        assert p.returncode == 0, f"PYTHONHASHSEED={seed}: {stderr}"
        cwd = tmp_path / f"seed{seed}"
        assert [q.name for q in cwd.iterdir()] == ["generated"], "compile wrote elsewhere"
        assert sorted(q.name for q in (cwd / "generated").iterdir()) == sorted(
            s.stem for s in SPECS
        )
    problems = []
    for spec in SPECS:
        a, b = (tmp_path / f"seed{s}" / "generated" / spec.stem for s in seeds)
        # one model per design stage, plant.py, derivation.tex, design.json, the manifest
        stages = json.loads((a / "design.json").read_text())["verification"]["models"]
        expected = {*stages.values(), "plant.py", "derivation.tex", "design.json"}
        expected.add(".balance-manifest.json")
        assert {q.name for q in a.iterdir()} == expected, sorted(a.iterdir())
        problems += [f"hash seeds 0 vs 12345: {d}" for d in differing(a, b)]
        problems += [
            f"committed generated/{spec.stem} (run `balance compile specs/*.yaml`): {d}"
            for d in differing(GENERATED / spec.stem, a)
        ]
    assert not problems, "\n".join(problems)


# ---- 4. compile --check ------------------------------------------------------------------------
def test_check_mode_passes_on_the_committed_output_and_writes_nothing() -> None:
    before = snapshot(GENERATED)
    proc = balance("compile", "--check", *SPECS)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for spec in SPECS:
        assert re.search(rf"^{re.escape(str(spec))}: .* up to date$", proc.stdout, re.M), (
            proc.stdout
        )
    assert snapshot(GENERATED) == before


def test_check_mode_names_the_stale_file_and_exits_1(tmp_path: Path) -> None:
    out = tmp_path / "fourbar_force"
    shutil.copytree(GENERATED / "fourbar_force", out)
    design = out / "design.json"
    data = bytearray(design.read_bytes())
    i = next(k for k, c in enumerate(data) if chr(c).isdigit())
    data[i] = ord("7" if chr(data[i]) != "7" else "8")
    design.write_bytes(bytes(data))
    before = snapshot(tmp_path)
    proc = balance_process("compile", "--check", "-o", out, FOURBAR)  # exit 1, in a process
    assert proc.returncode == 1, proc.stdout + proc.stderr
    no_traceback(proc)
    assert "stale" in proc.stderr and "design.json" in proc.stderr, proc.stderr
    for fresh in ("original.sdf", "balanced.sdf", "plant.py", "derivation.tex"):
        assert fresh not in proc.stderr, proc.stderr
    assert snapshot(tmp_path) == before  # nothing rewritten, no temporary directory


def test_check_mode_reports_a_missing_and_an_extra_file(tmp_path: Path) -> None:
    out = tmp_path / "fourbar_force"
    shutil.copytree(GENERATED / "fourbar_force", out)
    (out / "plant.py").unlink()
    (out / "notes.txt").write_text("not produced by compile\n", encoding="utf-8")
    before = snapshot(tmp_path)
    proc = balance("compile", "--check", "-o", out, FOURBAR)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "plant.py" in proc.stderr and "notes.txt" in proc.stderr, proc.stderr
    assert "design.json" not in proc.stderr, proc.stderr
    assert snapshot(tmp_path) == before


# ---- 5. compile does not import pydrake or matplotlib -------------------------------------------
def test_compile_imports_neither_pydrake_nor_matplotlib(tmp_path: Path) -> None:
    out = tmp_path / "out"
    code = (
        "import sys\n"
        "from compiler.cli import app\n"
        f"app(['compile', {str(FOURBAR)!r}, '-o', {str(out)!r}], standalone_mode=False)\n"
        f"assert open({str(out / 'design.json')!r}).read(), 'compile wrote nothing'\n"
        "heavy = sorted(m for m in sys.modules\n"
        "               if m.split('.')[0] in ('pydrake', 'matplotlib', 'dask', 'distributed',\n"
        "                                      'scipy'))\n"
        "assert not heavy, heavy\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (out / "balanced.sdf").is_file()


# ---- 6. verify ---------------------------------------------------------------------------------
def test_verify_passes_on_the_four_bar(tmp_path: Path) -> None:
    out = tmp_path / "verify"
    proc = balance("verify", FOURBAR, "--no-dynamic", "--detail", "-o", out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert re.search(r"^PASS\s+exact_force_ratio", proc.stdout, re.M), proc.stdout
    assert "verdict: PASS" in proc.stdout
    assert "FAIL" not in proc.stdout
    assert "dynamic_force_ratio" not in proc.stdout  # --no-dynamic: no simulation
    assert (out / "model" / "balanced.sdf").is_file()


def test_verify_fails_on_a_wrong_design(tmp_path: Path) -> None:
    proc = balance("verify", WRONG_CW, "--no-dynamic", "-d", "-o", tmp_path / "verify")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    no_traceback(proc)
    assert re.search(r"^FAIL\s+exact_force_ratio", proc.stdout, re.M), proc.stdout
    assert re.search(r"^PASS\s+drake_matches_kinematics", proc.stdout, re.M), proc.stdout
    assert "verdict: FAIL" in proc.stdout


def test_the_dynamic_check_alone_catches_the_wrong_design(tmp_path: Path) -> None:
    """The raw SAP ratio at dt cannot tell a 10 % counterweight error from the time-step
    residual (both about 1e-2); extrapolated to dt -> 0 from dt and dt/2 it can."""
    out = tmp_path / "verify"
    proc = balance("verify", WRONG_CW, "--json", "-o", out)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    crit = {c["name"]: c for c in json.loads(proc.stdout)["specs"][0]["report"]["criteria"]}
    assert crit["dynamic_force_ratio"]["passed"] is True
    assert crit["extrapolated_force_ratio"]["passed"] is False
    # it lands on the exact check's figure: the design error, not the time step
    exact, extrapolated = (
        crit["exact_force_ratio"]["value"],
        crit["extrapolated_force_ratio"]["value"],
    )
    assert abs(extrapolated - exact) < 0.1 * exact


def test_verify_json_is_parseable_and_carries_the_verdict(tmp_path: Path) -> None:
    proc = balance("verify", WRONG_CW, "--no-dynamic", "--json", "-o", tmp_path / "verify")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    doc = json.loads(proc.stdout)["specs"][0]["report"]  # stdout: the JSON document alone
    assert doc["name"] == "fourbar_wrong_cw"
    assert doc["passed"] is False
    crit = {c["name"]: c for c in doc["criteria"]}
    assert crit["exact_force_ratio"]["passed"] is False
    assert crit["exact_force_ratio"]["value"] > crit["exact_force_ratio"]["limit"]
    assert crit["drake_matches_kinematics"]["passed"] is True


def test_verify_with_the_dynamic_check_on_the_slider_crank(tmp_path: Path) -> None:
    out = tmp_path / "verify"
    proc = balance("verify", SLIDER, "--detail", "-o", out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert re.search(r"^PASS\s+dynamic_force_ratio", proc.stdout, re.M), proc.stdout
    assert re.search(r"^PASS\s+extrapolated_force_ratio", proc.stdout, re.M), proc.stdout
    assert "verdict: PASS" in proc.stdout
    report = json.loads((out / "verify_slider_crank_force.json").read_text(encoding="utf-8"))
    assert report["passed"] is True
    assert {c["name"] for c in report["criteria"]} >= {"exact_force_ratio", "dynamic_force_ratio"}
    for name in ("verify_slider_crank_force.csv", "verify_slider_crank_force.png"):
        assert (out / name).stat().st_size > 0


# ---- 7. sweep ----------------------------------------------------------------------------------
def _ranges(text: str) -> list[tuple[float, float]]:
    found = re.findall(r"(-?\d+(?:\.\d+)?) deg to (-?\d+(?:\.\d+)?) deg", text)
    return [(float(lo), float(hi)) for lo, hi in found]


def _where(alpha: float, ranges: list[tuple[float, float]]) -> tuple[bool, float]:
    """Whether `alpha` lies in one of the ranges (one with lo > hi runs through 0 deg), and
    its angular distance (deg) to the nearest range end."""
    a = alpha % 360.0
    inside = any((a - lo) % 360.0 <= (hi - lo) % 360.0 for lo, hi in ranges)
    ends = [e for r in ranges for e in r]
    near = min(min((a - e) % 360.0, (e - a) % 360.0) for e in ends)
    return inside, near


def test_sweep_alpha_writes_csv_and_figures_and_prints_the_optimum(tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    proc = balance("sweep", RRR, "alpha", "-o", out, "--points", 37)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    csv_path = out / "fourbar_rrr_alpha_sweep.csv"
    rows = list(csv.DictReader(io.StringIO(csv_path.read_text(encoding="utf-8"))))
    assert len(rows) == 37
    pngs = sorted(out.glob("*.png"))
    assert len(pngs) == 2, pngs
    for p in pngs:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 1000
    for p in (csv_path, *pngs):
        assert str(p) in proc.stdout, proc.stdout

    m = re.search(r"^admissible alpha: (.+)$", proc.stdout, re.M)
    assert m, proc.stdout
    ranges = _ranges(m.group(1))
    assert ranges, m.group(1)
    m = re.search(
        r"^optimum alpha: (-?[\d.]+) deg, peak input torque ([\d.e+-]+) N m", proc.stdout, re.M
    )
    assert m, proc.stdout
    optimum, torque = float(m.group(1)), float(m.group(2))

    # the printed summary agrees with the CSV, and the CSV with the printed ranges
    admissible = [r for r in rows if r["admissible"] == "1"]
    assert 0 < len(admissible) < len(rows)
    best = min(admissible, key=lambda r: float(r["peak_input_torque_Nm"]))
    # the printed optimum is the best grid row refined between its neighbours (10 deg apart)
    step = 360.0 / 37
    assert abs(float(best["alpha_deg"]) - optimum) <= step + 1e-9
    assert torque <= float(best["peak_input_torque_Nm"]) * (1 + 1e-9)
    assert torque >= 0.8 * float(best["peak_input_torque_Nm"])
    assert _where(optimum, ranges)[0]
    for r in rows:
        inside, near = _where(float(r["alpha_deg"]), ranges)
        assert inside == (r["admissible"] == "1") or near < 0.5, (r, ranges)


@pytest.mark.parametrize(
    ("spec", "parameter", "needle"),
    [(FOURBAR, "alpha", "assur"), (RRR, "beta", "beta")],
    ids=["not_an_assur_strategy", "unknown_parameter"],
)
def test_sweep_refuses_what_it_cannot_sweep(
    spec: Path, parameter: str, needle: str, tmp_path: Path
) -> None:
    out = tmp_path / "sweep"
    proc = balance("sweep", spec, parameter, "-o", out, "--points", 37)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    assert proc.stderr.startswith("error: ") and needle in proc.stderr, proc.stderr
    assert not out.exists()


# ---- 8. infeasible Assur-group designs ---------------------------------------------------------
def test_alpha_in_the_singular_band_is_rejected_with_the_admissible_range(tmp_path: Path) -> None:
    text = edit(RRR_TEXT, "alpha: 164 deg", "alpha: 90 deg")
    spec = write_spec(tmp_path, "rrr_alpha_90", text)
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    line = line_of(text, "alpha: 90 deg")
    assert re.match(
        rf"error: {re.escape(str(spec))}:{line}:\d+: balance\.group\.alpha: ", proc.stderr
    ), proc.stderr
    m = re.search(r"admissible alpha: (.+)$", proc.stderr, re.M)
    assert m and _ranges(m.group(1)), proc.stderr
    assert not _where(90.0, _ranges(m.group(1)))[0]
    assert _where(164.0, _ranges(m.group(1)))[0]  # the committed design's alpha is admissible
    assert not out.exists()


def test_negative_radius_of_gyration_squared_is_rejected(tmp_path: Path) -> None:
    old = "{name: link4, length: 800 mm, com: 400 mm, mass: 1.5 kg}"
    text = edit(RRR_TEXT, old, old.replace("1.5 kg", "0.2 kg"))
    spec = write_spec(tmp_path, "rrr_light_link4", text)
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    assert re.match(rf"error: {re.escape(str(spec))}:\d+:\d+: ", proc.stderr), proc.stderr
    assert "k^2" in proc.stderr and "eq. (33)" in proc.stderr and "link4" in proc.stderr
    assert re.search(r"k\^2 = -\d", proc.stderr), proc.stderr  # the negative value itself
    assert not out.exists()


def test_an_internal_error_is_one_line_and_exit_3(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The last line of defence: a bug (here: a pass that raises) is reported in one line
    with exit code 3, not as a traceback; BALANCE_TRACEBACK=1 lets it through."""
    from compiler import cli, documents

    def broken(path: str) -> None:
        raise RuntimeError("simulated bug")

    monkeypatch.setattr(documents, "compile_path", broken)
    monkeypatch.setattr(sys, "argv", ["balance", "verify", str(FOURBAR), "--no-dynamic"])
    monkeypatch.delenv("BALANCE_TRACEBACK", raising=False)
    with pytest.raises(SystemExit) as exit_info:  # in a copy of the context: the CLI's
        contextvars.copy_context().run(cli.main)  # warning sink ends with the command
    assert exit_info.value.code == 3
    err = capsys.readouterr().err
    assert err.startswith("error: internal error (RuntimeError: simulated bug)"), err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    monkeypatch.setenv("BALANCE_TRACEBACK", "1")
    with pytest.raises(RuntimeError, match="simulated bug"):
        contextvars.copy_context().run(cli.main)
