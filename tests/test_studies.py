"""Design-space studies and the tolerance Monte Carlo (compiler/design_space/).

Small on purpose (the machine is shared): 24 cheap points for the cluster comparison, 12
points of the RRR four-bar for the kill-and-resume run, a few thousand tolerance samples.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from compiler.design_space.model import default_tolerance, load_study, study_from
from compiler.design_space.overrides import apply
from compiler.design_space.runner import run_study
from compiler.design_space.sampling import design_matrix
from compiler.design_space.table import read_rows
from compiler.errors import CompilerError, SpecError
from compiler.pipeline import compile_spec
from compiler.spec.loader import load_data, parse_document
from tests import shipped
from tests.clirun import balance

REPO = Path(__file__).resolve().parents[1]
FOURBAR = REPO / "specs" / "fourbar_force.yaml"
RRR = REPO / "specs" / "fourbar_rrr.yaml"
LHS = REPO / "tests" / "data" / "studies" / "fourbar_force_lhs.yaml"
RESUME = REPO / "tests" / "data" / "studies" / "fourbar_rrr_resume.yaml"
GEOMETRY = REPO / "specs" / "studies" / "fourbar_rrr_geometry.yaml"


def _spec(path: Path) -> tuple[str, object]:
    text = path.read_text(encoding="utf-8")
    return text, parse_document(text, str(path))[0]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    env["MPLBACKEND"] = "Agg"
    return env


# ---- the study file ------------------------------------------------------------------------
def test_the_shipped_study_has_two_parameters_and_400_points() -> None:
    st = load_study(str(GEOMETRY), _spec(RRR)[1])
    assert len(st.parameters) >= 2 and st.points >= 400
    assert {p.dimension for p in st.parameters} == {"length", "angle"}


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("study_version: 1\nname: s\ncolour: red\n", ":3:1: colour:", "unknown key 'colour'"),
        (
            "study_version: 1\nname: s\nparameters:\n  l: {path: mechanism.bodies.nope.mass,"
            " range: [1 kg, 2 kg], steps: 3}\n",
            ":4:7: parameters.l.path:",
            "mechanism.bodies has no 'nope'",
        ),
        (
            "study_version: 1\nname: s\nparameters:\n  l:\n    path: balance.group.alpha\n"
            "    range: [10 deg, 5 deg]\n    steps: 3\n",
            ":6:5: parameters.l.range:",
            "needs low < high",
        ),
        (
            "study_version: 1\nname: s\nparameters:\n  l:\n    path: balance.group.alpha\n"
            "    range: [1 kg, 5 kg]\n    steps: 3\n",
            ":6:5: parameters.l.range:",
            "expected an angle",
        ),
        (
            "study_version: 1\nname: s\nsampling: {method: sobol}\nparameters:\n  l:\n"
            "    path: balance.group.alpha\n    range: [1 deg, 5 deg]\n",
            ":3:1: sampling:",
            "sobol needs points",
        ),
    ],
)
def test_study_file_errors_are_located(text: str, where: str, message: str, tmp_path: Path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text(text, encoding="utf-8")
    with pytest.raises(SpecError) as e:
        load_study(str(f), _spec(RRR)[1])
    lines = [str(d) for d in e.value.diagnostics]
    assert any(where in line and message in line for line in lines), lines


def test_bad_study_file_exits_2_and_writes_nothing(tmp_path: Path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text("study_version: 1\nname: s\nparameters: {a: {path: x.y, range: [0, 1]}}\n")
    out = tmp_path / "out"
    proc = balance("study", FOURBAR, f, "-o", out)  # in this process (typer's CliRunner)
    assert proc.returncode == 2, proc.stderr
    assert "s.yaml:3:" in proc.stderr and "parameters.a.path" in proc.stderr
    assert not out.exists()


def test_samplers_are_seeded_and_inside_the_box() -> None:
    _, data = _spec(RRR)
    for method in ("random", "latin-hypercube", "sobol"):
        doc = {
            "study_version": 1,
            "name": "s",
            "sampling": {"method": method, "points": 16, "seed": 5},
            "parameters": {
                "a": {"path": "balance.group.alpha", "range": ["150 deg", "170 deg"]},
                "l": {"path": "mechanism.bodies.coupler.points.B", "range": ["260 mm", "280 mm"]},
            },
        }
        st = study_from(doc, {}, "s.yaml", method, data)
        x = design_matrix(st)
        assert x.shape == (16, 2)
        assert np.array_equal(x, design_matrix(st))  # seeded
        assert (x[:, 1] >= 0.26).all() and (x[:, 1] <= 0.28).all()
        assert len(np.unique(x[:, 0])) == 16
    other = study_from(
        {**doc, "sampling": {"method": "sobol", "points": 16, "seed": 6}}, {}, "s", "", data
    )
    assert not np.array_equal(design_matrix(other), x)


def test_a_point_value_is_the_distance_along_the_points_direction() -> None:
    _, data = _spec(RRR)
    spec = load_data(apply(data, {"mechanism.bodies.coupler.points.B": 0.28}), "x", {})
    assert spec.mechanism.body("coupler").point("B") == (0.28, 0.0)


# ---- the study: in-process, on a cluster, killed and resumed -------------------------------
def test_two_local_workers_give_the_in_process_table(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    text, data = _spec(FOURBAR)
    st = load_study(str(LHS), data)
    a = run_study(st, text, str(FOURBAR), tmp_path / "a")
    b = run_study(st, text, str(FOURBAR), tmp_path / "b", workers=2)
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=1, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
    ) as cluster:  # an existing cluster, reached by its (loopback) address
        c = run_study(st, text, str(FOURBAR), tmp_path / "c", scheduler=cluster.scheduler_address)
    assert a.where == "in-process" and "2 workers" in b.where and "scheduler" in c.where
    ta, tb = a.table.read_bytes(), b.table.read_bytes()
    assert ta == tb == c.table.read_bytes()
    rows = read_rows(ta.decode())
    assert len(rows) == 24
    bad = [r for r in rows if r["feasible"] == "0"]
    assert bad and all("Grashof" in r["reason"] for r in bad)  # recorded, with the reason
    good = [r for r in rows if r["feasible"] == "1"]
    assert good and all(float(r["force_ratio"]) < 1e-9 for r in good)
    meta = json.loads((tmp_path / "a" / "table.columns.json").read_text())
    # the column names carry the unit, and the metadata lists exactly the table's columns
    assert meta["columns"]["coupler_length_m"] == {
        "unit": "m",
        "quantity": "coupler_length",
        "description": meta["columns"]["coupler_length_m"]["description"],
    }
    assert meta["columns"]["peak_input_torque_Nm"]["unit"] == "N m"
    assert list(meta["columns"]) == ta.decode().splitlines()[0].split(",")
    assert a.figures
    for png in a.figures:
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_killed_study_resumes_to_the_uninterrupted_table(tmp_path: Path) -> None:
    text, data = _spec(RRR)
    st = load_study(str(RESUME), data)
    whole = run_study(st, text, str(RRR), tmp_path / "whole")
    out = tmp_path / "killed"
    proc = subprocess.Popen(
        [sys.executable, "-m", "compiler.cli", "study", str(RRR), str(RESUME), "-o", str(out)],
        env=_env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if len(list((out / "parts").glob("batch-*.csv"))) >= 2:
            break
        time.sleep(0.02)
    assert proc.poll() is None, "the study ended before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = len(list((out / "parts").glob("batch-*.csv")))
    assert 2 <= done < 4 and not (out / "table.csv").exists()
    resumed = run_study(st, text, str(RRR), out)
    assert resumed.resumed_batches == done
    assert resumed.table.read_bytes() == whole.table.read_bytes()


def test_study_points_agree_with_drakes_check_from_the_files(tmp_path: Path) -> None:
    """The study's exact check is the kinematics engine's: for two points, Drake's check of
    the emitted files (verify) gives the same peak input torques and passes the claims."""
    from compiler.design_space.evaluate import evaluate_point
    from compiler.emit import artifacts
    from compiler.output import manifest_text, write_atomically
    from compiler.verify.report import verify_directory

    text, data = _spec(FOURBAR)
    for k, values in enumerate(
        (
            {"mechanism.bodies.coupler.points.B": 0.262, "mechanism.bodies.crank.mass": 1.7},
            {"mechanism.bodies.coupler.points.B": 0.291, "mechanism.bodies.crank.mass": 0.6},
        )
    ):
        figs, feasible, balanced, _ = evaluate_point(data, str(FOURBAR), {}, values)
        assert feasible and balanced
        result = compile_spec(load_data(apply(data, values), str(FOURBAR), {}))
        files = artifacts(result)
        d = tmp_path / f"p{k}"
        write_atomically(d / "model", files, manifest_text("test", files))
        rep = verify_directory(d / "model", d / "report", compiled=result, dynamic=False)
        assert rep.passed
        for model, key in (
            ("balanced", "peak_input_torque"),
            ("original", "peak_input_torque_original"),
        ):
            assert math.isclose(rep.torque_peak(model), figs[key], rel_tol=1e-6)
        assert rep.force_ratio < 1e-9 and figs["force_ratio"] < 1e-9


# ---- tolerance -----------------------------------------------------------------------------
def test_batched_copies_are_the_engine_on_each_copy() -> None:
    from compiler.design_space.batched import batch_mechanism, items, shaking
    from compiler.kinematics import solve
    from compiler.model.dynamics import inertial

    mech = shipped.result("fourbar_rrr").balanced
    its = items(mech, 5e-5, 0.01, 1e-4)
    th = mech.input.angle0 + np.linspace(0, 2 * math.pi, 90, endpoint=False)
    d = np.random.default_rng(1).uniform(-1, 1, (3, len(its))) * [i.half_width for i in its]
    f, m = shaking(batch_mechanism(mech, its, d), th)
    for s in range(3):
        one = batch_mechanism(mech, its, d[s : s + 1])
        bodies = []
        for b in one.bodies:  # the same copy as a plain Mechanism of floats
            cws = tuple(
                replace(
                    c,
                    mass=float(np.ravel(c.mass)[0]),
                    inertia=float(np.ravel(c.inertia)[0]),
                    position=(float(np.ravel(c.position[0])[0]), float(np.ravel(c.position[1])[0])),
                )
                for c in b.counterweights
            )
            pts = tuple(
                (n, (float(np.ravel(p[0])[0]), float(np.ravel(p[1])[0]))) for n, p in b.points
            )
            bodies.append(
                replace(
                    b,
                    points=pts,
                    mass=float(np.ravel(b.mass)[0]),
                    inertia=float(np.ravel(b.inertia)[0]),
                    counterweights=cws,
                )
            )
        plain = replace(mech, bodies=tuple(bodies))
        ref = inertial(plain, solve(plain, th))
        assert np.max(np.abs(f[s] - ref.force)) < 1e-9 * np.max(np.abs(ref.force))
        assert np.max(np.abs(m[s] - ref.moment)) < 1e-9 * np.max(np.abs(ref.moment))
        assert np.max(np.abs(ref.force)) > 1.0  # a real residual, not a balanced copy


def test_tolerance_first_order_agrees_within_its_stated_error(tmp_path: Path) -> None:
    from compiler.design_space.tolerance_run import run_tolerance

    result = shipped.result("fourbar_rrr")
    tol = replace(default_tolerance(), samples=1000)
    doc = run_tolerance(result, tol, tmp_path / "t")
    half = run_tolerance(
        result,
        replace(
            tol,
            lengths=tol.lengths / 2,
            masses=tol.masses / 2,
            counterweight_positions=tol.counterweight_positions / 2,
        ),
        tmp_path / "h",
    )
    for q in ("force", "moment"):
        x = doc[q]["cross_check"]
        assert x["holds"] and x["samples_within_stated_error"] == 1000
        assert x["largest_sample_difference_ratio"] <= x["stated_error_ratio"]
        # the bound is second order: a tenth of the residual at most, a quarter when halved
        assert x["stated_error_ratio"] < 0.1 * doc[q]["residual_ratio"]["median"]
        h = half[q]["cross_check"]["stated_error_ratio"]
        assert 0.2 < h / x["stated_error_ratio"] < 0.3
        # the residual is first order: it halves with the tolerances (same seeded draws)
        r = half[q]["residual_ratio"]["p95"] / doc[q]["residual_ratio"]["p95"]
        assert abs(r - 0.5) < 0.01
        assert doc[q]["residual_ratio"]["median"] < doc[q]["residual_ratio"]["p95"]
    assert doc["force"]["largest_contributor"]["item"].endswith("mass")
    assert doc["nominal"]["force_ratio"] < 1e-9
    assert (tmp_path / "t" / "tolerance.png").read_bytes()[:4] == b"\x89PNG"


def test_tolerance_cli_prints_the_distribution_as_json(tmp_path: Path) -> None:
    """In-process, with dask and distributed made unimportable: the same command runs
    without them (and --workers says what it needs)."""
    blocked = tmp_path / "blocked"
    for mod in ("dask", "distributed"):
        (blocked / mod).mkdir(parents=True)
        (blocked / mod / "__init__.py").write_text("raise ImportError('blocked by the test')\n")
    env = _env()
    env["PYTHONPATH"] = os.pathsep.join([str(blocked), env["PYTHONPATH"]])
    out = tmp_path / "t"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "compiler.cli",
            "tolerance",
            str(FOURBAR),
            "-o",
            str(tmp_path / "w"),
            "--workers",
            "2",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and "need dask and distributed" in proc.stderr, proc.stderr
    cmd = ["study", str(FOURBAR), str(LHS), "-o", str(tmp_path / "s"), "--workers", "2"]
    proc = subprocess.run(
        [sys.executable, "-m", "compiler.cli", *cmd], env=env, capture_output=True, text=True
    )
    assert proc.returncode == 2 and "need dask and distributed" in proc.stderr, proc.stderr
    assert not (tmp_path / "s").exists() and not (tmp_path / "w").exists()
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "compiler.cli",
            "tolerance",
            str(FOURBAR),
            "-o",
            str(out),
            "--json",
            "--samples",
            "500",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["samples"] == 500
    assert set(doc["force"]["residual_ratio"]) == {"median", "p95", "p99", "max"}
    assert doc["force"]["cross_check"]["holds"]
    assert json.loads((out / "tolerance.json").read_text())["samples"] == 500


def test_copies_that_do_not_assemble_are_counted_and_a_design_at_its_limit_is_an_error() -> None:
    """fourbar_force passes Grashof by 20 mm: with lengths +-5 mm some copies cannot turn
    their crank (counted, left out of the distribution); at +-20 mm a copy one tolerance
    step off does not assemble, which is a located design error, not a traceback."""
    from compiler.design_space.tolerance import report
    from compiler.design_space.tolerance_run import monte_carlo

    result = shipped.result("fourbar_force")
    tol = replace(default_tolerance(), samples=500, lengths=5e-3)
    s, res, sec, where = monte_carlo(result, tol)
    doc = report(s, tol, res, sec, where)
    assert 0 < doc["not_assembled"] < 50
    assert doc["force"]["cross_check"]["samples_compared"] == 500 - doc["not_assembled"]
    with pytest.raises(CompilerError) as e:
        monte_carlo(result, replace(tol, lengths=2e-2))
    assert "limit of assembly" in str(e.value) and "fourbar_force.yaml:" in str(e.value)
