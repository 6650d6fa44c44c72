"""The motion `balance view` animates, from a compiled directory's files alone.

Every design stage's SDFormat (original first, balanced last, any stage between) is
parsed strictly into a plant, and every joint state along one cycle of the drive that
design.json records is closed from the file's own constraints (compiler.verify.closure).
At each frame:

- the shaking force and moment, the wrench the mechanism applies to its frame: minus the
  time derivative of Drake's linear and angular momentum about the world origin
  (compiler.verify.file_check, autodiff: exact to round-off);
- the centre of mass of the whole mechanism (`CalcCenterOfMassPositionInWorld`).

Linkages (design.json's verification.drive: one turn of the first input; under a servo
law the frames are evenly spaced in the crank angle) and planar parallel robots (the
tabulated trajectory) are read. A serial arm's record carries no drive: every arm joint
then swings through a cosine of a quarter turn (or a quarter of the arm's reach for a
slide), the gear followers closed from the file's couplings.
pydrake is imported lazily.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.verify.plan import VerifyInputError, read_record

R = NDArray[np.float64]
FRAMES = 120  # frames over one cycle


@dataclass(frozen=True)
class StageMotion:
    stage: str  # design stage: original, counterweights, ..., balanced
    sdf: str  # the file's text
    q: R  # (n, nq) joint positions of the plant parsed from `sdf`
    com: R  # (n, 3) centre of mass of the whole mechanism (m)
    force: R  # (n, 3) shaking force on the frame (N)
    moment: R  # (n, 3) shaking moment on the frame about the world origin (N m)
    mass: float  # total mass (kg)

    @property
    def peak_force(self) -> float:
        return float(np.max(np.linalg.norm(self.force, axis=1)))

    @property
    def peak_moment(self) -> float:
        return float(np.max(np.linalg.norm(self.moment, axis=1)))

    @property
    def com_travel(self) -> float:
        """The largest distance of the centre of mass from its mean over the cycle (m)."""
        return float(np.max(np.linalg.norm(self.com - self.com.mean(axis=0), axis=1)))


@dataclass(frozen=True)
class ViewMotion:
    name: str
    kind: str  # linkage, robot, arm
    t: R  # (n,) the drive's time at each frame (s)
    motion: str  # the drive, in words
    stages: tuple[StageMotion, ...]


def _read(directory: Path) -> dict[str, Any]:
    path = directory / "design.json"
    doc = read_record(directory)
    if not isinstance(doc, dict):
        raise VerifyInputError(path, "", "not a design record (expected a JSON object)")
    return doc


def _stage_files(directory: Path, doc: dict[str, Any]) -> dict[str, str]:
    """Stage -> SDFormat text, in the record's order."""
    path = directory / "design.json"
    models = (doc.get("verification") or {}).get("models")
    if not isinstance(models, dict) or "original" not in models or "balanced" not in models:
        raise VerifyInputError(path, "verification.models", "missing the original and balanced")
    out = {}
    for stage, name in models.items():
        if not isinstance(name, str) or Path(name).name != name:
            raise VerifyInputError(path, f"verification.models.{stage}", f"bad file {name!r}")
        try:
            out[str(stage)] = (directory / name).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise VerifyInputError(
                directory / name, "", f"cannot read the model: {getattr(e, 'strerror', e)}"
            ) from None
    return out


def load_motion(directory: Path, frames: int = FRAMES) -> ViewMotion:
    """The motion of every stage of the compiled design in `directory` (read only)."""
    directory = Path(directory)
    doc = _read(directory)
    from compiler.verify.plan import claims_of

    if "decoupled_dynamics" in claims_of(doc):
        return _arm_motion(directory, doc, frames)
    if doc.get("kind") == "scott-russell-block":
        return _robot_motion(directory, doc)
    return _linkage_motion(directory, frames)


def _linkage_motion(directory: Path, frames: int) -> ViewMotion:
    from compiler.verify.plan import load_plan

    plan = load_plan(directory)
    drive = replace(plan.drive, samples=frames)
    if drive.law is not None:
        t, theta, _, q_in, v_in, a_in = drive.law_run()
        inp = drive.law
        words = inp.motion.describe(inp.speed) + "; frames evenly spaced in the crank angle"
    else:
        t, theta = drive.times(), drive.input_angles()
        q_in, v_in, a_in = drive.states()
        words = f"constant speed, one turn in {drive.duration:.4g} s"
    texts = {m: plan.sdf_text(m) for m in plan.models}
    stages = tuple(
        _stage(directory / plan.models[m], m, texts[m], drive.joints, t, theta, q_in, v_in, a_in)
        for m in plan.models
    )
    return ViewMotion(plan.name, "linkage", t, words, stages)


def _robot_motion(directory: Path, doc: dict[str, Any]) -> ViewMotion:
    path = directory / "design.json"
    try:
        ver = doc["verification"]
        d = ver["drive"]
        t = np.array(d["t"], dtype=float)
        q, v, a = (np.array(d[k], dtype=float) for k in ("position", "rate", "acceleration"))
        joints = tuple(str(j) for j in ver["inputs"])
        name = str(doc["spec"]["name"])
    except (KeyError, TypeError, ValueError) as e:
        raise VerifyInputError(path, "verification.drive", f"not a robot drive: {e}") from None
    if q.ndim != 2 or q.shape != v.shape or q.shape != a.shape or q.shape != (t.size, len(joints)):
        raise VerifyInputError(path, "verification.drive", "inconsistent trajectory shapes")
    texts = _stage_files(directory, doc)
    stages = tuple(
        _stage(directory / ver["models"][s], s, texts[s], joints, t, t, q, v, a) for s in texts
    )
    words = f"the design's trajectory, {t[-1] - t[0]:.4g} s"
    return ViewMotion(name, "robot", t, words, stages)


def _arm_motion(directory: Path, doc: dict[str, Any], frames: int) -> ViewMotion:
    """A serial arm: each arm joint swings q_j(t) = A_j (1 - cos(2 pi t / T)) / 2 with
    its own phase, T = 1 s (the arm's record carries no drive of its own)."""
    path = directory / "design.json"
    try:
        ver = doc["verification"]
        joints = tuple(str(j) for j in ver["joints"])
        name = str(doc["spec"]["name"])
    except (KeyError, TypeError, ValueError) as e:
        raise VerifyInputError(path, "verification.joints", f"not an arm record: {e}") from None
    texts = _stage_files(directory, doc)
    kinds = _joint_kinds(texts["original"])
    period = 1.0
    t = np.arange(frames) / frames * period
    w = 2.0 * math.pi / period
    n = len(joints)
    q_in, v_in, a_in = (np.zeros((frames, n)) for _ in range(3))
    for j, joint in enumerate(joints):
        amp = 0.25 * math.pi if kinds.get(joint) != "prismatic" else 0.1
        ph = 2.0 * math.pi * j / max(n, 1)
        q_in[:, j] = amp * (1.0 - np.cos(w * t + ph)) / 2.0 - amp * (1.0 - math.cos(ph)) / 2.0
        v_in[:, j] = amp * w * np.sin(w * t + ph) / 2.0
        a_in[:, j] = amp * w * w * np.cos(w * t + ph) / 2.0
    stages = tuple(
        _stage(directory / ver["models"][s], s, texts[s], joints, t, t, q_in, v_in, a_in)
        for s in texts
    )
    words = "every arm joint swinging by a quarter turn (a slide by 0.1 m) in 1 s"
    return ViewMotion(name, "arm", t, words, stages)


def _joint_kinds(sdf_text: str) -> dict[str, str]:
    import xml.etree.ElementTree as ET

    try:
        root = ET.fromstring(sdf_text)
    except ET.ParseError:
        return {}
    return {j.get("name", ""): j.get("type", "") for j in root.iter("joint")}


def _stage(
    path: Path,
    stage: str,
    sdf: str,
    joints: tuple[str, ...],
    t: R,
    angle: R,
    q_in: R,
    v_in: R,
    a_in: R,
) -> StageMotion:
    from compiler.verify.closure import ClosureError
    from compiler.verify.file_check import FileModel, check_states

    try:
        fm = FileModel(sdf, joints)
    except (RuntimeError, ValueError) as e:
        msg = " ".join(str(e).split())
        raise VerifyInputError(path, "", f"cannot load the model: {msg}") from None
    try:
        chk = check_states(fm, stage, t, angle, q_in, v_in, a_in)
    except ClosureError as e:
        raise VerifyInputError(path, "", f"along the drive: {e}") from None
    plant, ctx = fm.plant, fm.ctx
    com = np.zeros((t.size, 3))
    for k in range(t.size):
        plant.SetPositions(ctx, chk.closed.q[k])
        com[k] = plant.CalcCenterOfMassPositionInWorld(ctx)
    mass = float(plant.CalcTotalMass(ctx))
    return StageMotion(stage, sdf, chk.closed.q, com, -chk.force, -chk.moment, mass)
