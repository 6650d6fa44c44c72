"""`balance compile|verify` of the robot specs (mechanism specs: specs/rpr3_idler.yaml,
specs/rpr3_scott_russell.yaml) and the Scott-Russell block spec from the command line: end
to end, located errors, a hand-edited model fails, determinism (their times:
benchmarks/robots.py; the robots' design values and design errors: tests/test_robot_specs.py)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.clirun import balance, balance_process

REPO = Path(__file__).resolve().parent.parent
ROBOTS = [
    REPO / "specs" / f"{n}.yaml" for n in ("rpr3_idler", "rpr3_scott_russell", "scott_russell")
]


def _run(*args: str, seed: str | None = None) -> subprocess.CompletedProcess[str]:
    """`balance ARGS` from the repository: in this process, or under PYTHONHASHSEED=seed in
    a fresh interpreter."""
    if seed is None:
        return balance(*args)
    return balance_process(*args, PYTHONHASHSEED=seed)


@pytest.mark.parametrize("spec", ROBOTS, ids=lambda p: p.stem)
def test_compile_verify_and_check(spec: Path, tmp_path: Path) -> None:
    out = tmp_path / spec.stem
    r = _run("compile", str(spec), "-o", str(out))
    assert r.returncode == 0, r.stderr
    import json

    doc = json.loads((out / "design.json").read_text())
    stages = list(doc["verification"]["models"])
    assert stages[0] == "original" and stages[-1] == "balanced"
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [".balance-manifest.json", "design.json", "derivation.tex", "plant.py"]
        + [f"{s}.sdf" for s in stages]
    )
    v = _run("verify", "--detail", "--no-dynamic", str(out), "-o", str(tmp_path / "report"))
    report = (tmp_path / "report").iterdir()
    assert sorted(p.name for p in report if not p.name.startswith(".")) == [
        f"verify_{spec.stem}.csv",
        f"verify_{spec.stem}.json",
        f"verify_{spec.stem}.png",
    ]
    assert v.returncode == 0, v.stdout + v.stderr
    assert "verdict: PASS" in v.stdout
    ratios = dict(re.findall(r"PASS  (\w+_ratio): ([0-9.e+-]+)", v.stdout))
    assert len(ratios) >= 4 and max(float(x) for x in ratios.values()) < 1e-9, ratios
    if spec.stem != "scott_russell":  # the robots: a mechanism's criteria
        assert {"exact_force_ratio", "exact_moment_ratio", "random_moment_ratio"} <= set(ratios)
    # the committed output is what the spec compiles to, under another hash seed too
    c = _run("compile", "--check", str(spec), seed="12345")
    assert c.returncode == 0, c.stderr


def test_edited_counterweight_fails_verify(tmp_path: Path) -> None:
    out = tmp_path / "rpr3_idler"
    shutil.copytree(REPO / "generated" / "rpr3_idler", out)
    sdf = out / "balanced.sdf"
    text = sdf.read_text()
    from compiler.ir import names

    link = names.counterweight_link("link6", 0)
    m = re.search(rf"(<link name=\"{link}\">.*?<mass>)([0-9.e+-]+)(</mass>)", text, re.S)
    assert m is not None
    text = text[: m.start(2)] + repr(float(m.group(2)) * 1.1) + text[m.end(2) :]
    sdf.write_text(text)
    v = _run("verify", "--detail", "--no-dynamic", str(out), "-o", str(tmp_path / "report"))
    assert v.returncode == 1
    assert "FAIL  exact_force_ratio" in v.stdout, v.stdout


def _spec_with(tmp_path: Path, old: str, new: str) -> Path:
    text = (REPO / "specs" / "rpr3_idler.yaml").read_text()
    assert old in text
    p = tmp_path / "bad.yaml"
    p.write_text(text.replace(old, new))
    return p


def test_singular_start_is_a_located_error(tmp_path: Path) -> None:
    """The paper's start (phi = 0) is singular: exit 2, located, nothing written."""
    p = _spec_with(tmp_path, "phi: 15 deg}", "phi: 0 deg}")
    r = _run("compile", str(p), "-o", str(tmp_path / "out"))
    assert r.returncode == 2
    assert re.search(
        r"bad\.yaml:\d+:\d+: mechanism\.drive\.waypoints\.0: singular pose at t = 0 s", r.stderr
    ), r.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("spec", ["rpr3_idler", "scott_russell"])
def test_robot_and_block_headers_are_checked_as_the_linkage_specs(
    spec: str, tmp_path: Path
) -> None:
    """name and spec_version use the linkage format's types: an identifier in its words, and
    `spec_version: true` refused (it used to pass as the literal 1)."""
    text = (REPO / "specs" / f"{spec}.yaml").read_text(encoding="utf-8")
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        text.replace(f"name: {spec}\n", "name: 9bad-name\n").replace(
            "spec_version: 1\n", "spec_version: true\n"
        ),
        encoding="utf-8",
    )
    r = _run("check", str(bad))
    assert r.returncode == 2
    assert re.search(
        r"bad\.yaml:\d+:1: name: must be an ASCII identifier, got '9bad-name'", r.stderr
    )
    assert re.search(r"bad\.yaml:\d+:1: spec_version: expected an integer, got true", r.stderr)


def test_scott_russell_block_record() -> None:
    import json

    doc = json.loads((REPO / "generated" / "scott_russell" / "design.json").read_text())
    v = doc["design"]["values"]
    assert v["m_cw1"] == pytest.approx(5.87) and v["m_cw2"] == pytest.approx(0.92)
    assert doc["design"]["counter_rotation_count"] == 0
    assert len(doc["conventional"]["counter_rotations"]) == 2
    assert doc["conventional"]["gear_pairs"] == 2


@pytest.mark.parametrize("spec", ["rpr3_idler", "rpr3_scott_russell"])
def test_robot_verify_with_the_dynamic_check(spec: str, tmp_path: Path) -> None:
    """`balance verify DIR` with the dynamic check (plant.py, SAP at dt and dt/2) passes on
    the committed robots; the time step is the spec's verify.tolerances.dynamic_time_step
    (recorded in design.json), as for every mechanism."""
    import json

    out = tmp_path / "report"
    v = _run("verify", f"generated/{spec}", "-o", str(out))
    assert v.returncode == 0, v.stdout + v.stderr
    doc = json.loads((out / f"verify_{spec}.json").read_text())
    crit = {c["name"]: c for c in doc["criteria"]}
    for name in ("dynamic_force_ratio", "extrapolated_force_ratio"):
        assert crit[name]["passed"] and crit[name]["value"] < crit[name]["limit"], crit[name]
    record = json.loads((REPO / "generated" / spec / "design.json").read_text())
    assert record["verification"]["tolerances"]["dynamic_time_step"] == 1e-4


def test_robot_model_names_come_from_the_names_module() -> None:
    """Counterweight links and welds, disc axles and the ground weld of the committed robot
    models are named by compiler.ir.names, as the linkages' are."""
    from compiler.ir import names

    models = cws = axles = 0
    for spec in ROBOTS:
        for sdf in (REPO / "generated" / spec.stem).glob("*.sdf"):
            models += 1
            text = sdf.read_text()
            links = set(re.findall(r'<link name="([^"]+)"', text))
            joints = set(re.findall(r'<joint name="([^"]+)"', text))
            assert names.WELD_JOINT in joints
            for ln in links:
                if ln.endswith("__cw") or "__cw" in ln:
                    cws += 1
                    assert names.counterweight_weld(ln) in joints, (sdf, ln)
            for j in joints:
                if j.endswith("_axle") or "axle" in j:
                    axles += 1
                    assert any(names.disc_axle(d) == j for d in links), (sdf, j)
    # the committed models have counterweights and discs whose names were checked
    assert models >= 2 * len(ROBOTS) and cws > 0 and axles > 0, (models, cws, axles)


def test_verify_a_robot_spec_with_a_linkage_and_the_dynamic_check(tmp_path: Path) -> None:
    """One `balance verify` takes a block spec and a linkage spec (one registry of document
    formats, compiler/documents.py); the block's plant.py is simulated (SAP, dt and dt/2)
    as the linkage's is, and the JSON report carries both ratios."""

    v = _run(
        "verify",
        "specs/scott_russell.yaml",
        "specs/slider_crank_force.yaml",
        "--json",
        seed="7",
    )
    assert v.returncode == 0, v.stdout + v.stderr
    from tests.test_cli_conventions import valid

    env = valid("verify", v.stdout)  # the documented schema (docs/cli-json.md)
    assert env["command"] == "verify" and env["passed"] is True
    docs = [s["report"] for s in env["specs"]]  # type: ignore[attr-defined]
    assert [d["name"] for d in docs] == ["scott_russell", "slider_crank_force"]
    crit = {c["name"]: c for c in docs[0]["criteria"]}
    for name in ("dynamic_force_ratio", "extrapolated_force_ratio", "dynamic_moment_ratio"):
        assert crit[name]["passed"] and crit[name]["value"] < crit[name]["limit"], crit[name]
    dyn = docs[0]["dynamic"]
    assert 1.5 < dyn["force_ratio"] / dyn["force_ratio_half_dt"] < 2.5  # first order in dt
    assert crit["force_ratio"]["value"] < 1e-9 and crit["moment_ratio"]["value"] < 1e-9


def test_the_schema_takes_every_document_format() -> None:
    jsonschema = pytest.importorskip("jsonschema")
    import copy
    import json

    import yaml

    schema = json.loads((REPO / "specs" / "schema.json").read_text())
    validator = jsonschema.Draft202012Validator(schema)
    for spec in ROBOTS:
        data = yaml.safe_load(spec.read_text())
        assert list(validator.iter_errors(data)) == [], spec
        bad = copy.deepcopy(data)
        bad["verify"] = {**(bad.get("verify") or {}), "seed": "one"}
        assert list(validator.iter_errors(bad)), spec
        both = {**data, "mechanism": {"kind": "planar-linkage"}}
        assert list(validator.iter_errors(both)), spec


def test_verify_one_line_per_robot(tmp_path: Path) -> None:
    v = _run("verify", "--no-dynamic", "generated/rpr3_scott_russell", "-o", str(tmp_path / "r"))
    assert v.returncode == 0, v.stderr
    (line,) = v.stdout.splitlines()
    assert re.match(
        r"generated/rpr3_scott_russell: PASS rpr3_scott_russell \(momentum\): force "
        r"ratio [0-9.e-]+, moment ratio [0-9.e-]+, peak input force [0-9.e+]+ -> [0-9.e+]+ N; ",
        line,
    ), line  # prismatic actuators: a force in N, not a torque in N m


def test_linkage_only_commands_name_the_block_spec() -> None:
    args = ("tolerance", "specs/scott_russell.yaml")
    r = _run(*args)
    assert r.returncode == 2, r.stderr
    assert re.search(
        rf"^error: {re.escape(args[1])}:\d+:1: block: {args[0]} takes a "
        r"planar-linkage spec, not a block spec$",
        r.stderr,
        re.M,
    ), r.stderr
    # a robot is a mechanism spec driven by a platform trajectory: located at the drive
    r = _run("sweep", "specs/rpr3_idler.yaml", "alpha")
    assert r.returncode == 2
    assert re.search(
        r"rpr3_idler\.yaml:\d+:\d+: mechanism\.drive: sweep takes a linkage driven by input "
        r"joints",
        r.stderr,
    ), r.stderr


def test_a_foreign_block_record_is_bad_input(tmp_path: Path) -> None:
    """A design.json of the block's kind without its verification block: exit 2 naming the
    record, not an internal error."""
    import json

    d = tmp_path / "d"
    d.mkdir()
    for doc, fld in (
        ({"kind": "scott-russell-block"}, "spec"),
        ({"kind": "scott-russell-block", "spec": {}}, "spec.name"),
        ({"kind": "scott-russell-block", "spec": {"name": "x"}}, "verification"),
    ):
        (d / "design.json").write_text(json.dumps(doc))
        r = _run("verify", str(d), "-o", str(tmp_path / "r"))
        assert r.returncode == 2, r.stdout + r.stderr
        assert f"design.json:1:1: {fld}: " in r.stderr, r.stderr


def test_the_python_api_takes_block_documents(tmp_path: Path) -> None:
    from compiler import api

    spec = api.load(REPO / "specs" / "scott_russell.yaml")
    result = api.compile(spec)
    files = api.artifacts(result)
    assert files == {k: (REPO / "generated" / "scott_russell" / k).read_text() for k in files}, (
        "the API renders what balance compile committed"
    )
    report = api.verify(result, tmp_path / "v")
    assert report.passed and report.ratio("force") < 1e-9 and report.ratio("moment") < 1e-9
