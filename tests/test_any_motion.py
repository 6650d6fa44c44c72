"""Reactionless at every speed: motion laws, the claims they are checked against, and the
disc that turns a constant-speed moment balance (H = c * crank speed) into H = 0."""

from __future__ import annotations

import json
import math
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from compiler.ir.drive_law import DriveLaw, from_harmonics, from_table
from tests.test_cli import GENERATED, REPO, balance, no_traceback

SERVO = GENERATED / "fourbar_rrr_servo"
NO_DISC = REPO / "tests" / "data" / "fourbar_rrr_servo_no_disc.yaml"


# ---- the laws -------------------------------------------------------------------------
@pytest.mark.parametrize(
    "law",
    [
        from_harmonics(((1, 0.2, 0.0),)),
        from_harmonics(((1, 0.15, 0.7), (3, 0.05, -1.0))),
        from_table((1.0, 1.3, 0.9, 0.8, 1.1)),
        DriveLaw("start_up", ramp_time=0.3),
        DriveLaw("braking", ramp_time=0.3),
    ],
)
def test_law_speed_and_acceleration_are_the_time_derivatives(law: DriveLaw) -> None:
    """omega = d theta/dt and alpha = d omega/dt (central differences of the law's own
    theta(t), omega(t)), inside its span."""
    w, th0 = -40.0, 0.4
    span = law.duration(w)
    t = np.linspace(0.05 * span, 0.95 * span, 57)
    h = 1e-6 * span
    th, om, al = law.at_times(th0, w, t)
    thp, omp, _ = law.at_times(th0, w, t + h)
    thm, omm, _ = law.at_times(th0, w, t - h)
    assert np.max(np.abs((thp - thm) / (2 * h) - om)) < 1e-6 * abs(w)
    assert np.max(np.abs((omp - omm) / (2 * h) - al)) < 1e-5 * np.max(np.abs(al))


def test_servo_turn_and_table_interpolant() -> None:
    law = from_harmonics(((1, 0.2, 0.0),))
    w = 10.0
    # one turn takes int dx / (w (1 + 0.2 cos x)) = 2 pi / (w sqrt(1 - 0.04))
    assert law.duration(w) == pytest.approx(2 * math.pi / (w * math.sqrt(0.96)), rel=1e-13)
    th, om, _ = law.at_times(0.0, w, np.array([law.duration(w)]))
    assert th[0] == pytest.approx(2 * math.pi, rel=1e-13)
    assert om[0] == pytest.approx(1.2 * w, rel=1e-13)
    table = (1.0, 1.3, 0.9, 0.8, 1.1, 1.05)
    t_law = from_table(table)
    x = 2 * math.pi * np.arange(len(table)) / len(table)
    assert np.max(np.abs(t_law.ratio(x)[0] - np.array(table))) < 1e-14


def test_a_servo_law_that_stops_the_crank_is_a_located_error(tmp_path: Path) -> None:
    text = NO_DISC.read_text(encoding="utf-8").replace("amplitude: 0.2", "amplitude: 1.2")
    spec = tmp_path / "stops.yaml"
    spec.write_text(text, encoding="utf-8")
    proc = balance("check", spec)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    no_traceback(proc)
    assert "mechanism.input.law.servo: the speed ratio falls to -0.2" in proc.stderr


# ---- the claims -----------------------------------------------------------------------
def test_claims_follow_the_design() -> None:
    def claims(name: str) -> list[str]:
        doc = json.loads((GENERATED / name / "design.json").read_text(encoding="utf-8"))
        return list(doc["design"]["claims"])

    assert claims("fourbar_rrr") == ["shaking_force", "shaking_moment_constant_speed"]
    assert claims("fourbar_rrp") == ["shaking_force", "shaking_moment_constant_speed"]
    assert "shaking_moment_any_motion" in claims("fourbar_rrr_servo")
    assert "shaking_moment_any_motion" in claims("fourbar_counter_rotation")


def _values(directory: Path) -> dict[str, float]:
    doc = json.loads((directory / "design.json").read_text(encoding="utf-8"))
    return {v["name"]: v["value"] for v in doc["design"]["values"]}


def test_c_of_the_shipped_assur_designs() -> None:
    """H = c * crank speed, c from the momentum builder (symbolic, evaluated): the same
    for both shipped Assur designs, the crank with its counterweight a part of it."""
    for name in ("fourbar_rrr", "fourbar_rrp"):
        v = _values(GENERATED / name)
        assert v["angular_momentum.c"] == pytest.approx(0.053136, rel=1e-9)
        assert v["angular_momentum.c_crank"] == pytest.approx(0.033136, rel=1e-9)
    v = _values(SERVO)
    assert v["any_motion.disc.ratio"] == -1.0
    assert v["any_motion.disc.inertia"] == pytest.approx(v["angular_momentum.c"], rel=1e-15)
    assert v["law.residual_moment"] == pytest.approx(
        v["angular_momentum.c"] * v["law.max_crank_acceleration"], rel=1e-10
    )  # design.json's values: 12 significant digits


# ---- Drake, from the SDF files alone ------------------------------------------------------
def _actuated_joint(sdf_text: str) -> str:
    """The one actuated joint of an emitted model (its input), read from the SDFormat."""
    root = ET.fromstring(sdf_text)
    names = [
        j.get("name")
        for j in root.iter("joint")
        if (a := j.find("axis")) is not None
        and (lim := a.find("limit")) is not None
        and lim.find("effort") is not None
        and float(lim.findtext("effort") or 0) != 0
    ]
    assert len(names) == 1, names
    return str(names[0])


def _peaks_from_sdf(directory: Path, v_in: float, a_in: float) -> dict[str, tuple[float, float]]:
    """Peak |shaking force| and |moment| of each model over a turn of its input, every
    joint closed from the SDF file (no design.json, no compiler), at input speed v_in and
    acceleration a_in."""
    from compiler.verify.file_check import FileModel

    out = {}
    for model in ("original", "balanced"):
        text = (directory / f"{model}.sdf").read_text(encoding="utf-8")
        fm = FileModel(text, (_actuated_joint(text),))
        n = 180
        q = (2 * math.pi * np.arange(n) / n)[:, None]
        closed = fm.closure.close(q, np.full_like(q, v_in), np.full_like(q, a_in))
        assert closed.residual < 1e-12
        _, _, dlin, dang = fm.momentum(closed.q, closed.v, closed.vdot)
        out[model] = (
            float(np.max(np.linalg.norm(dlin, axis=1))),
            float(np.max(np.linalg.norm(dang, axis=1))),
        )
    return out


def _sdf_only(tmp_path: Path, source: Path) -> Path:
    target = tmp_path / "sdf_only" / source.name
    target.mkdir(parents=True)
    for m in ("original", "balanced"):
        shutil.copy(source / f"{m}.sdf", target / f"{m}.sdf")
    return target


@pytest.mark.parametrize("state", [(1.0, 0.0), (0.0, 1.0)], ids=["unit_speed", "unit_accel"])
def test_servo_design_is_reactionless_from_the_sdf_files(
    tmp_path: Path, state: tuple[float, float]
) -> None:
    """Acceptance: the balanced fourbar_rrr_servo's peak shaking force and moment stay
    below 1e-9 of the original's at unit crank speed and at zero speed with unit crank
    acceleration, from the two SDF files only."""
    p = _peaks_from_sdf(_sdf_only(tmp_path, SERVO), *state)
    (fo, mo), (fb, mb) = p["original"], p["balanced"]
    assert fo > 0.1 and mo > 0.01
    assert fb / fo < 1e-9
    assert mb / mo < 1e-9


def test_without_the_disc_the_unit_acceleration_leaves_c(tmp_path: Path) -> None:
    """The same design without the disc: at zero speed and unit crank acceleration the
    frame receives c (the compiler's, from its design.json) as a moment, per Drake from
    the files; at unit speed none."""
    out = tmp_path / "no_disc"
    proc = balance("compile", NO_DISC, "-o", out)
    assert proc.returncode == 0, proc.stderr
    c = _values(out)["angular_momentum.c"]
    acc = _peaks_from_sdf(_sdf_only(tmp_path, out), 0.0, 1.0)
    assert acc["balanced"][1] == pytest.approx(c, rel=1e-9)
    assert acc["balanced"][0] / acc["original"][0] < 1e-9
    speed = _peaks_from_sdf(out, 1.0, 0.0)
    assert speed["balanced"][1] / speed["original"][1] < 1e-9


# ---- verify under the spec's law ------------------------------------------------------
def test_verify_passes_the_servo_design_under_its_law(tmp_path: Path) -> None:
    model = tmp_path / "model"  # a copy: verify writes its verdict into the directory
    shutil.copytree(SERVO, model)
    proc = balance("verify", model, "--no-dynamic", "--json", "-o", tmp_path / "r")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    rep = json.loads(proc.stdout)["specs"][0]["report"]
    crit = {c["name"]: c for c in rep["criteria"]}
    for name in ("law_force_ratio", "law_moment_ratio", "random_moment_ratio"):
        assert crit[name]["passed"] and crit[name]["value"] < 1e-9, crit[name]
    assert rep["law"]["max_crank_acceleration"] > 500.0


def test_verify_of_the_design_without_the_disc_names_the_residual(tmp_path: Path) -> None:
    proc = balance("verify", NO_DISC, "--no-dynamic", "--detail", "-o", tmp_path / "r")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    no_traceback(proc)
    line = next(x for x in proc.stdout.splitlines() if "law_moment_ratio" in x)
    assert line.startswith("FAIL")
    assert "moment balanced at constant speed only: 42.8 N m at 805 rad/s^2" in line
    assert "PASS  exact_moment_ratio" in proc.stdout  # at constant speed it holds


def test_inertia_given_solves_the_ratio(tmp_path: Path) -> None:
    text = (REPO / "specs" / "fourbar_rrr_servo.yaml").read_text(encoding="utf-8")
    spec = tmp_path / "given_inertia.yaml"
    spec.write_text(text.replace("disc: {ratio: -1}", "disc: {inertia: 0.0132840 kg m^2}"))
    out = tmp_path / "out"
    proc = balance("compile", spec, "-o", out)
    assert proc.returncode == 0, proc.stderr
    v = _values(out)
    assert v["any_motion.disc.ratio"] == pytest.approx(-v["angular_momentum.c"] / 0.013284)
    acc = _peaks_from_sdf(out, 0.0, 1.0)
    assert acc["balanced"][1] / acc["original"][1] < 1e-9


def _ramp_spec(tmp_path: Path, law: str, disc: bool) -> Path:
    text = (REPO / "specs" / "fourbar_rrr_servo.yaml").read_text(encoding="utf-8")
    text = text.replace(
        "      servo:\n        harmonics:\n          - {order: 1, amplitude: 0.2}\n",
        f"      {law}: {{duration: 0.2 s}}\n",
    )
    if not disc:
        text = text.replace("  any_motion:\n", "").replace("    disc: {ratio: -1}", "#")
    assert f"{law}:" in text
    spec = tmp_path / f"{law}_{disc}.yaml"
    spec.write_text(text, encoding="utf-8")
    return spec


@pytest.mark.parametrize("law", ["start_up", "braking"])
def test_ramps_verify_under_their_law(tmp_path: Path, law: str) -> None:
    """Start-up from rest and braking to rest (0.2 s half-cosine ramps, up to
    pi w / (2 T) = 494 rad/s^2): with the disc the claim holds under the ramp; without it
    verify fails naming the residual c * 494 rad/s^2 = 26.2 N m."""
    ok = balance(
        "verify", _ramp_spec(tmp_path, law, True), "--no-dynamic", "-d", "-o", tmp_path / "a"
    )
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert "PASS  law_moment_ratio" in ok.stdout
    bad = balance(
        "verify", _ramp_spec(tmp_path, law, False), "--no-dynamic", "-d", "-o", tmp_path / "b"
    )
    assert bad.returncode == 1, bad.stdout + bad.stderr
    assert "moment balanced at constant speed only: 26.2 N m at 493 rad/s^2" in bad.stdout
