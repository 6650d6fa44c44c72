"""Serial arms end to end: spec errors (located, exit 2), the compiled design checked in
Drake from the files (the claim decoupled_dynamics), a tampered file failing (exit 1), the
originals visibly coupled, the fourth arm (not in the paper) from its spec alone, the
emitted plant.py's step test, and the speed of the derivation."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from compiler.emit import artifacts
from compiler.output import VERIFY_FILES
from compiler.pipeline import ArmCompileResult
from tests import shipped
from tests.clirun import balance  # in this process (typer's CliRunner)

REPO = Path(__file__).resolve().parents[1]
ARMS = ("serial_rrr_planar", "serial_rrr_spatial", "scara_rrp", "serial_rrrr_planar")


def write_spec(tmp_path: Path, name: str, edit: tuple[str, str]) -> Path:
    text = (REPO / "specs" / f"{name}.yaml").read_text()
    assert edit[0] in text
    path = tmp_path / f"{name}.yaml"
    path.write_text(text.replace(edit[0], edit[1], 1))
    return path


@pytest.mark.parametrize(
    ("name", "edit", "field", "words"),
    [
        (
            "serial_rrr_planar",
            (
                "carrier: link1\n      position: [0, 0, 50 mm]",
                "carrier: link9\n      position: [0, 0, 50 mm]",
            ),
            "mechanism.discs.disc4.carrier",
            "unknown link",
        ),
        (
            "serial_rrr_planar",
            ("drive: {belt: joint2}", "drive: {belt: joint7}"),
            "mechanism.discs.disc4.drive.belt",
            "unknown joint",
        ),
        (
            "serial_rrr_planar",
            ("drive: {gear: disc4, ratio: solve}", "drive: {gear: disc5, ratio: solve}"),
            "mechanism.discs.disc5.drive.gear",
            "unknown disc",
        ),
        (
            "serial_rrr_spatial",
            (
                "Jx: 0.002 kg m^2, Jy: 0.45 kg m^2, Jz: 0.45 kg m^2",
                "Jx: 0.002 kg m^2, Jy: 0.45 kg m^2, Jz: 0.9 kg m^2",
            ),
            "mechanism.links.link3.inertia",
            "exceeds the sum",
        ),
        (
            "scara_rrp",
            ("strategy: decoupled-dynamics", "strategy: counterweights"),
            "balance",
            "",
        ),
        (
            "serial_rrr_planar",
            ("  samples: 200", "  cycles: 2"),
            "verify.cycles",
            "not a setting",
        ),
    ],
)
def test_bad_arm_specs_are_located(
    tmp_path: Path, name: str, edit: tuple[str, str], field: str, words: str
) -> None:
    spec = write_spec(tmp_path, name, edit)
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert re.search(rf"{re.escape(str(spec))}:\d+:\d+: {re.escape(field)}", proc.stderr), (
        proc.stderr
    )
    assert words in proc.stderr
    assert not out.exists()


def test_missing_counterweight_is_an_infeasible_design(tmp_path: Path) -> None:
    spec = write_spec(
        tmp_path, "serial_rrr_planar", ("    link3: {mass: 1 kg, radius: 0.03 m}\n", "")
    )
    proc = balance("check", spec)
    assert proc.returncode == 2
    assert "mechanism.links.link3.com" in proc.stderr
    assert "balance.counterweights.link3.mass" in proc.stderr


def test_impossible_inertia_requirement_names_the_parameter(tmp_path: Path) -> None:
    """Link 2 of the spatial RRR as a slender bar: J_x2 = J_y2 + m3 l2^2 (1 + m3/m2) cannot
    be built (triangle inequality): exit 2 naming the link's inertia."""
    spec = write_spec(
        tmp_path,
        "serial_rrr_spatial",
        (
            "Jx: 2.3 kg m^2, Jy: 0.2 kg m^2, Jz: 2.4 kg m^2",
            "Jx: 0.01 kg m^2, Jy: 0.2 kg m^2, Jz: 0.2 kg m^2",
        ),
    )
    proc = balance("check", spec)
    assert proc.returncode == 2
    assert "mechanism.links.link2.inertia" in proc.stderr
    assert "no mass distribution" in proc.stderr


@pytest.mark.parametrize("name", ARMS)
def test_verify_passes_and_originals_are_coupled(tmp_path: Path, name: str) -> None:
    from compiler.verify.arm_check import read_design
    from compiler.verify.arm_report import verify_arm_directory

    directory = REPO / "generated" / name
    doc = read_design(directory)
    assert doc is not None
    report = verify_arm_directory(directory, tmp_path, doc, dynamic=False)
    assert report.passed, report.table()
    b, o = report.figures["balanced"], report.figures["original"]
    for fig in (b.off_diagonal, b.variation, b.bias, b.gravity_variation):
        assert fig < 1e-9
    assert max(o.off_diagonal, o.variation) > 0.1  # visibly coupled
    assert o.bias > 1e-3


def test_tampered_gear_ratio_fails_verification(tmp_path: Path) -> None:
    """A gear ratio edited in balanced.sdf: verify DIR exits 1 (M' no longer diagonal)."""
    d = tmp_path / "arm"
    shutil.copytree(REPO / "generated" / "scara_rrp", d)
    sdf = d / "balanced.sdf"
    text = sdf.read_text()
    m = re.search(r'multiplier="(-[0-9.]+)"', text)
    assert m is not None
    sdf.write_text(text.replace(m.group(0), f'multiplier="{float(m.group(1)) * 1.01!r}"'))
    proc = balance("verify", d, "--no-dynamic", "--detail", "-o", tmp_path / "report")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "FAIL  reduced_mass_off_diagonal" in proc.stdout


def test_fourth_arm_from_its_spec_alone() -> None:
    """The planar RRRR is no case of the passes: three ratios solved, no requirement left,
    four decoupled constants, the balanced system diagonal to round-off."""
    result = shipped.result("serial_rrrr_planar")
    assert isinstance(result, ArmCompileResult)
    dec = result.state.need_decoupling()
    assert set(dec.ratios) == {"elbow_gear", "wrist_gear", "knuckle_gear"}
    assert all(v < 0 for v in dec.ratio_values.values())  # counter-rotating
    assert not dec.requirements
    assert len(dec.k_values) == 4 and all(k > 0 for k in dec.k_values)
    check = result.state.design.check  # type: ignore[union-attr]
    assert check.off_diagonal < 1e-9 and check.variation < 1e-9
    files = artifacts(result)
    assert files["balanced.sdf"].count("drake:mimic") == 6
    assert files["balanced.sdf"].count("__cw") >= 4


def test_compile_is_deterministic_and_matches_generated() -> None:
    for name in ARMS:
        a = shipped.artifacts(name)  # compiled in this session, in this process
        committed = {p.name for p in (REPO / "generated" / name).iterdir()}
        assert set(a) == committed - {".balance-manifest.json", *VERIFY_FILES}, name
        for fname, text in a.items():
            assert (REPO / "generated" / name / fname).read_text() == text, (name, fname)


def test_plant_step_shows_decoupling(tmp_path: Path) -> None:
    proc = subprocess.run(
        [
            sys.executable,
            str(REPO / "generated" / "serial_rrr_planar" / "plant.py"),
            "--duration",
            "1",
            "--out",
            str(tmp_path / "sim"),
        ],
        capture_output=True,
        text=True,
        timeout=600,
        env={"MPLBACKEND": "Agg", "PATH": ""},
    )
    assert proc.returncode == 0, proc.stderr
    lines = dict(line.split(": ", 1) for line in proc.stdout.splitlines() if ": " in line)

    def others(model: str) -> float:
        figs = dict(re.findall(r"(joint\d) ([0-9.e+-]+)", lines[model]))
        return max(float(figs["joint2"]), float(figs["joint3"]))

    assert others("balanced") < 1e-3 * 0.5
    assert others("original") > 10 * others("balanced")
    assert (tmp_path / "sim" / "step.png").is_file()
    header = (tmp_path / "sim" / "step_balanced.csv").read_text().splitlines()[0]
    assert header == "t_s,joint1_rad,joint2_rad,joint3_rad"  # every column with its unit


def _scaled(spec: object, mass: float, length: float) -> object:
    """The arm with every mass x `mass`, length x `length`, inertia x mass length^2."""
    from dataclasses import replace

    arm = spec.arm  # type: ignore[attr-defined]
    inertia = mass * length**2

    def v(x: tuple[float, ...]) -> tuple[float, float, float]:
        return (x[0] * length, x[1] * length, x[2] * length)

    links = tuple(
        replace(
            lk,
            position=v(lk.position),
            joint_at=v(lk.joint_at),
            dh=None if lk.dh is None else replace(lk.dh, a=lk.dh.a * length, d=lk.dh.d * length),
            mass=lk.mass * mass,
            com=v(lk.com),
            moments=tuple(j * inertia for j in lk.moments),
        )
        for lk in arm.links
    )
    discs = tuple(
        replace(
            d,
            position=v(d.position),
            mass=d.mass * mass,
            moments=tuple(j * inertia for j in d.moments),
        )
        for d in arm.discs
    )
    cws = tuple(
        replace(c, mass=c.mass * mass, radius=c.radius * length) for c in arm.counterweights
    )
    return replace(spec, arm=replace(arm, links=links, discs=discs, counterweights=cws))


@pytest.mark.parametrize("name", ARMS)
@pytest.mark.parametrize(("mass", "length"), [(1e8, 1.0), (1e-20, 1.0), (1.0, 1e-5), (1e3, 1e4)])
def test_arms_balance_at_any_scale(name: str, mass: float, length: float) -> None:
    """Ratios are dimensionless, k_i scale by m l^2 (revolute) or m (prismatic), the
    counterweights' positions by l, and the built arm stays decoupled."""
    from compiler.pipeline import compile_arm
    from compiler.spec.loader import load_spec

    spec = load_spec(str(REPO / "specs" / f"{name}.yaml"))
    ref = compile_arm(spec)  # type: ignore[arg-type]
    got = compile_arm(_scaled(spec, mass, length))  # type: ignore[arg-type]
    d0, d1 = ref.state.need_decoupling(), got.state.need_decoupling()
    assert set(d1.ratio_values) == set(d0.ratio_values)
    for disc, r in d0.ratio_values.items():
        assert abs(d1.ratio_values[disc] - r) <= 1e-9 * abs(r)
    for lk, k0, k1 in zip(spec.arm.links, d0.k_values, d1.k_values, strict=True):  # type: ignore[attr-defined]
        unit = mass * length**2 if lk.kind == "revolute" else mass
        assert abs(k1 - k0 * unit) <= 1e-9 * abs(k0 * unit)
    for c0, c1 in zip(d0.counterweights, d1.counterweights, strict=True):
        for a, b in zip(c0.position, c1.position, strict=True):
            assert abs(b - a * length) <= 1e-9 * length * max(1.0, abs(a))
    assert [r.practicality for r in d0.requirements] == [r.practicality for r in d1.requirements]
    check = got.state.design.check  # type: ignore[union-attr]
    assert max(check.off_diagonal, check.variation, check.gravity_variation) < 1e-9
    artifacts(got)
