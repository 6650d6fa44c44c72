"""What `balance verify DIR` checks, read from the compiled directory's design.json alone.

design.json's "verification" block carries the drive of the input joints (their SDFormat
names, law, rates as exact doubles), the number of samples, the tolerances and the random-
state parameters; its "design" block the claims. Nothing else of the compiler is needed to
run the checks on the files: the compiler's own kinematics are a separate comparison.

A directory that is not a compiled design (no design.json, or one without these fields)
is a `VerifyInputError`: one located line, exit 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.ir.claims import ALL_CLAIMS, LEGACY_CLAIMS, Claim
from compiler.ir.drive_law import CONSTANT, DriveLaw
from compiler.verify.record import VerifyInputError

R = NDArray[np.float64]
DESIGN = "design.json"
MODELS = ("original", "balanced")
TABULATED = "tabulated"  # the law of a pose drive's actuated joints (their motion tabulated)


class VerificationError(Exception):
    """The files cannot be checked along their drive (a loop that does not close): the
    verification fails (exit code 1), with the file and the sample named."""


@dataclass(frozen=True)
class DriveInput:
    joint: str  # the SDFormat joint name
    kind: str  # revolute or prismatic
    law: str  # constant_speed, servo, start_up, braking
    position0: float  # joint coordinate at t = 0
    rate: float  # joint coordinate rate (rad/s or m/s) at the reference speed
    angle0: float  # the spec's input angle at t = 0 (reported)
    speed: float  # the spec's input speed (the law's reference speed)
    motion: DriveLaw = CONSTANT  # the law, rebuilt from its record

    def law_states(self, n: int) -> tuple[R, R, R, R, R]:
        """(t, spec angle, joint q, qdot, qddot) at the law's n check samples."""
        t, theta, omega, alpha = self.motion.samples(self.angle0, self.speed, n)
        sign = self.rate / self.speed
        q = self.position0 + sign * (theta - self.angle0)
        return t, theta, q, sign * omega, sign * alpha


@dataclass(frozen=True)
class Table:
    """A pose drive's actuated joints, tabulated along the trajectory (design.json's
    verification.drive.tabulated): times from its start, and per sample and input the
    joint coordinate (zero at the start), rate and acceleration."""

    t: R  # (n,)
    position: R  # (n, m)
    rate: R
    acceleration: R


@dataclass(frozen=True)
class Drive:
    inputs: tuple[DriveInput, ...]
    duration: float  # s, the sampled span (one turn of the first input, or the trajectory)
    samples: int
    table: Table | None = None  # a pose drive: the inputs' motion, tabulated

    @property
    def joints(self) -> tuple[str, ...]:
        return tuple(i.joint for i in self.inputs)

    def times(self) -> R:
        if self.table is not None:
            return self.table.t
        return np.linspace(0.0, self.duration, self.samples, endpoint=False)

    def states(self) -> tuple[R, R, R]:
        """Input joint positions, velocities, accelerations, each (samples, inputs)."""
        if self.table is not None:
            tab = self.table
            return tab.position.copy(), tab.rate.copy(), tab.acceleration.copy()
        t = self.times()[:, None]
        rate = np.array([i.rate for i in self.inputs])[None, :]
        q0 = np.array([i.position0 for i in self.inputs])[None, :]
        q = q0 + rate * t
        return q, np.broadcast_to(rate, q.shape).copy(), np.zeros_like(q)

    @property
    def law(self) -> DriveInput | None:
        """The input that runs a law other than constant speed (one-input designs)."""
        laws = [i for i in self.inputs if not i.motion.constant]
        return laws[0] if laws else None

    def law_run(self) -> tuple[R, R, R, R, R, R]:
        """(t, spec angle, crank acceleration, q, v, vdot) of the inputs under the law."""
        inp = self.law
        assert inp is not None and len(self.inputs) == 1
        t, theta, q, v, a = inp.law_states(self.samples)
        alpha = a * (inp.rate / inp.speed)
        return t, theta, alpha, q[:, None], v[:, None], a[:, None]

    def input_angles(self) -> R:
        """The first input's spec angle (rad) at the samples: the report's x axis (a pose
        drive: the first actuated joint's coordinate)."""
        first = self.inputs[0]
        if self.table is not None:
            return first.angle0 + self.table.position[:, 0]
        return first.angle0 + first.speed * self.times()


@dataclass(frozen=True)
class RandomStates:
    seed: int
    draws: int
    min_accepted: int
    spread: float  # fraction of each input's range of motion


@dataclass(frozen=True)
class VerifyPlan:
    directory: Path
    name: str
    strategy: str
    claims: tuple[Claim, ...]
    drive: Drive
    cycles: int
    tolerances: dict[str, float]
    random: RandomStates
    models: dict[str, str]  # design stage -> file name in the directory, in stage order
    spec_inputs: dict[str, Any]  # the spec as recorded (to recompile for the comparison)

    def sdf_text(self, model: str) -> str:
        from compiler.verify.files import model_text

        path = self.directory / self.models[model]
        try:
            return model_text(path)
        except (OSError, UnicodeDecodeError) as e:  # not UTF-8 (view showed a traceback)
            raise VerifyInputError(path, "", f"cannot read the model: {_reason(e)}") from None


def _get(doc: Any, path: str, kind: type | tuple[type, ...], where: Path) -> Any:
    cur = doc
    for part in path.split("."):
        if not isinstance(cur, dict) or part not in cur:
            raise VerifyInputError(where, path, "missing (not a design.json of this compiler?)")
        cur = cur[part]
    if isinstance(cur, bool) and kind is not bool or not isinstance(cur, kind):
        raise VerifyInputError(where, path, f"expected {_kind(kind)}, got {cur!r}")
    return cur


def _kind(kind: type | tuple[type, ...]) -> str:
    kinds = kind if isinstance(kind, tuple) else (kind,)
    return " or ".join(k.__name__ for k in kinds)


def _number(doc: Any, path: str, where: Path, positive: bool = False) -> float:
    x = float(_get(doc, path, (int, float), where))
    if not math.isfinite(x) or (positive and x <= 0):
        raise VerifyInputError(where, path, f"must be a finite{' positive' * positive} number")
    return x


def _motion(item: Any, path: Path, base: str) -> DriveLaw:
    """The motion law of `item["x"]` from its record (design_json._law)."""
    rec = _get(item, "x.motion_law", dict, path)
    kind = _get(rec, "kind", str, path)
    if kind not in ("servo", "start_up", "braking"):
        raise VerifyInputError(path, f"{base}.motion_law.kind", f"unknown law {kind!r}")
    if kind != "servo":
        return DriveLaw(kind, ramp_time=_number(rec, "ramp_time", path, positive=True))  # type: ignore[arg-type]
    harmonics = []
    listed = _get(rec, "harmonics", list, path)
    if not 1 <= len(listed) <= 64:
        raise VerifyInputError(path, f"{base}.motion_law.harmonics", "1 to 64 harmonics")
    for k, h in enumerate(listed):
        h = {"h": h}
        order = _get(h, "h.order", int, path)
        if not 1 <= order <= 64:
            raise VerifyInputError(path, f"{base}.motion_law.harmonics[{k}].order", "1 to 64")
        harmonics.append((order, _number(h, "h.cos", path), _number(h, "h.sin", path)))
    law = DriveLaw("servo", _number(rec, "a0", path), tuple(harmonics))
    if law.ratio_range()[0] <= 0:
        raise VerifyInputError(path, f"{base}.motion_law", "the speed ratio is not positive")
    return law


def _table(doc: Any, m: int, path: Path) -> Table | None:
    """verification.drive.tabulated, if the record has one (a pose drive)."""
    drive = _get(doc, "verification.drive", dict, path)
    if "tabulated" not in drive:
        return None
    base = "verification.drive.tabulated"
    rec = _get(doc, base, dict, path)
    t = np.array([float(x) for x in _get(rec, "t", list, path)], dtype=float)
    if t.shape[0] < 2 or not (np.all(np.isfinite(t)) and np.all(np.diff(t) > 0)):
        raise VerifyInputError(path, f"{base}.t", "expected at least two increasing times")
    cols = []
    for key in ("position", "rate", "acceleration"):
        rows = _get(rec, key, list, path)
        try:
            arr = np.array(rows, dtype=float)
        except (TypeError, ValueError):
            arr = np.zeros(0)
        if arr.shape != (t.shape[0], m) or not np.all(np.isfinite(arr)):
            raise VerifyInputError(
                path, f"{base}.{key}", f"expected {t.shape[0]} rows of {m} finite numbers"
            )
        cols.append(arr)
    return Table(t, cols[0], cols[1], cols[2])


def read_record(directory: Path) -> Any:
    """The compiled directory's design.json as JSON data (VerifyInputError, located, when
    it is missing, unreadable, not a regular file of the directory, larger than its
    limit, nested deeper than MAX_JSON_DEPTH or without a design name that is an
    identifier: compiler.verify.files, compiler.limits, compiler.verify.record). Every
    verifier and `balance view` read it through here."""
    from compiler.limits import loads_json
    from compiler.verify.files import read_bytes
    from compiler.verify.record import Header, validated

    path = directory / DESIGN
    try:
        doc = loads_json(read_bytes(path))
    except FileNotFoundError:
        raise VerifyInputError(path, "", "no design.json: not a compiled directory") from None
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise VerifyInputError(path, "", f"cannot read: {_reason(e)}") from None
    if not isinstance(doc, dict):
        raise VerifyInputError(path, "", "not a design record (expected a JSON object)")
    validated(Header, doc, path)
    return doc


def _reason(e: Exception) -> str:
    from compiler.errors import printable

    return printable(e.strerror if isinstance(e, OSError) and e.strerror else e)


def _duration(drive: Drive, path: Path) -> None:
    """The sampled span must cover one turn of the slowest input (the drive's period, at
    least: compiler.kinematics.drive.period) and at most 10^6 turns of the fastest."""
    slow = min(abs(i.rate) for i in drive.inputs)
    fast = max(abs(i.rate) for i in drive.inputs)
    turn = 2 * math.pi / slow if slow > 0 else math.inf
    if not (turn * (1 - 1e-9) <= drive.duration <= 1e6 * 2 * math.pi / fast):
        raise VerifyInputError(
            path,
            "verification.drive.duration",
            f"must span one turn of the slowest input ({turn:.9g} s) to 10^6 turns, "
            f"got {drive.duration!r}",
        )


def load_plan(directory: Path) -> VerifyPlan:
    """The verification plan of the compiled directory (design.json, read only)."""
    from compiler.verify.files import is_file
    from compiler.verify.record import LinkageRecord, validated

    path = directory / DESIGN
    doc = read_record(directory)
    rec = validated(LinkageRecord, doc, path)
    ver = rec.verification
    claims: list[Any] = [LEGACY_CLAIMS.get(c, c) for c in rec.design.claims]
    for c in claims:
        if c not in ALL_CLAIMS:
            raise VerifyInputError(path, "design.claims", f"unknown claim {c!r}")
    if not claims:
        raise VerifyInputError(path, "design.claims", "the design claims nothing to verify")
    inputs = []
    for i, (raw, inp) in enumerate(
        zip(doc["verification"]["drive"]["inputs"], ver.drive.inputs, strict=True)
    ):
        base = f"verification.drive.inputs[{i}]"
        tabulated = inp.law == TABULATED and ver.drive.tabulated is not None
        if inp.law == TABULATED and not tabulated:
            raise VerifyInputError(path, f"{base}.law", "tabulated, but no drive.tabulated")
        motion = (
            CONSTANT
            if inp.law == "constant_speed" or tabulated
            else _motion({"x": raw}, path, base)
        )
        if motion.kind != inp.law and not tabulated:
            raise VerifyInputError(path, f"{base}.motion_law.kind", f"is not {inp.law!r}")
        if not tabulated and (inp.rate == 0 or inp.speed == 0):
            raise VerifyInputError(path, f"{base}.rate", "the input does not move (rate 0)")
        inputs.append(
            DriveInput(
                inp.joint, inp.kind, inp.law, inp.position0, inp.rate, inp.angle0, inp.speed, motion
            )
        )
    if len(inputs) > 1 and any(not i.motion.constant for i in inputs):
        raise VerifyInputError(path, "verification.drive.inputs", "a law needs one input")
    table = _table(doc, len(inputs), path)
    drive = Drive(
        tuple(inputs),
        ver.drive.duration,
        ver.samples if table is None else table.t.shape[0],
        table,
    )
    if table is None:
        _duration(drive, path)
    stages = list(ver.models)
    if stages[0] != MODELS[0] or stages[-1] != MODELS[-1]:
        raise VerifyInputError(
            path, "verification.models", f"design stages {stages}: original first, balanced last"
        )
    for m, name in ver.models.items():
        if not is_file(directory / name):
            raise VerifyInputError(path, f"verification.models.{m}", f"no file {name!r} here")
    rnd = ver.random_states
    if rnd.min_accepted > rnd.draws:
        raise VerifyInputError(
            path, "verification.random_states.min_accepted", f"more than the {rnd.draws} draws"
        )
    return VerifyPlan(
        directory=directory,
        name=rec.spec.name,
        strategy=rec.design.strategy,
        claims=tuple(claims),
        drive=drive,
        cycles=ver.cycles,
        tolerances=ver.tolerances.model_dump(),
        random=RandomStates(rnd.seed, rnd.draws, rnd.min_accepted, rnd.spread),
        models=dict(ver.models),
        spec_inputs=_get(doc, "spec.inputs", dict, path),
    )


def claims_of(doc: Any) -> tuple[str, ...]:
    """The claims a record makes, to choose its verifier (its own validation then says
    what is wrong with a list that is not a list of names)."""
    design = doc.get("design") if isinstance(doc, dict) else None
    claims = design.get("claims") if isinstance(design, dict) else None
    return tuple(c for c in claims if isinstance(c, str)) if isinstance(claims, list) else ()
