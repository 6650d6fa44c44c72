"""Drake checks of the claim `decoupled_dynamics` (serial arms), from the files alone.

Both SDFormat models of a compiled directory are parsed strictly into MultibodyPlants. The
coupling matrix C comes from the file's own `drake:mimic` elements (q_follower =
multiplier * q_leader + offset, chains followed), the independent coordinates are the
arm's joints (design.json's verification.joints). At seeded random configurations and
velocities of those joints (the followers set through C):
- the reduced mass matrix C^T M C (CalcMassMatrix): its largest off-diagonal entry over
  its smallest diagonal one, and the variation of its diagonal over the samples;
- the reduced bias C^T (C(q, v) v) (CalcBiasTerm), over max_i k_i * max|q'|^2;
- the reduced gravity forces C^T tau_g (CalcGravityGeneralizedForces): their variation
  over the samples, over m g times the arm's reach (a constant load is allowed and
  reported: a prismatic joint along gravity), and the loads against design.json's.
The emitted plant.py is then run (a step in one joint under PD loops per joint): the other
joints' largest excursion over the step.
"""

from __future__ import annotations

import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.errors import CompilerError
from compiler.verify.files import is_file
from compiler.verify.plan import VerifyInputError, claims_of, load_plan

R = NDArray[np.float64]
MODELS = ("original", "balanced")
_DRAKE = "{http://drake.mit.edu}"


@dataclass(frozen=True)
class ArmPlan:
    directory: Path
    name: str
    strategy: str
    claims: tuple[str, ...]
    joints: tuple[str, ...]
    samples: int
    seed: int
    tolerance: float
    gravity: tuple[float, float, float]
    loads: dict[str, float]
    k: dict[str, float]
    models: dict[str, str]


def load_arm_plan(directory: Path, doc: dict[str, Any]) -> ArmPlan:
    """The serial arm's check plan, its design.json bounded as its spec is
    (compiler.verify.record.ArmRecord: located exit 2 on a field out of bounds)."""
    from compiler.verify.record import ArmRecord, validated

    path = directory / "design.json"
    rec = validated(ArmRecord, doc, path)
    ver, design = rec.verification, rec.design
    for m in MODELS:
        if m not in ver.models:
            raise VerifyInputError(path, f"verification.models.{m}", "missing")
    for j in ver.joints:
        if j not in design.decoupled:
            raise VerifyInputError(path, f"design.decoupled.{j}", "missing (a joint's k)")
    plan = ArmPlan(
        directory=directory,
        name=rec.spec.name,
        strategy=design.strategy,
        claims=tuple(design.claims),
        joints=tuple(ver.joints),
        samples=ver.samples,
        seed=ver.seed,
        tolerance=ver.tolerance,
        gravity=(ver.gravity[0], ver.gravity[1], ver.gravity[2]),
        loads=dict(ver.constant_loads),
        k={j: d.k for j, d in design.decoupled.items()},
        models={m: ver.models[m] for m in MODELS},
    )
    for m in MODELS:
        name = plan.models[m]
        if not is_file(directory / name):
            raise VerifyInputError(path, f"verification.models.{m}", f"no file {name!r} here")
    return plan


def mimic_couplings(sdf_text: str) -> dict[str, tuple[str, float, float]]:
    """follower joint -> (leader, multiplier, offset), from the file's drake:mimic."""
    root = ET.fromstring(sdf_text)
    out = {}
    for joint in root.iter("joint"):
        m = joint.find(f"{_DRAKE}mimic")
        if m is not None:
            out[joint.attrib["name"]] = (
                m.attrib["joint"],
                float(m.attrib.get("multiplier", "1")),
                float(m.attrib.get("offset", "0")),
            )
    return out


@dataclass(frozen=True)
class ModelFigures:
    model: str
    off_diagonal: float  # max |C^T M C|_ij (i != j) / min diagonal
    variation: float  # max |diag - diag(sample 0)| / diag
    bias: float  # max |C^T b| / (max k * max qd^2)
    gravity_variation: float  # max |g' - g'(sample 0)| / (m g reach)
    diagonal: tuple[float, ...]  # at sample 0
    loads: tuple[float, ...]  # g' at sample 0 (the constant load where it is constant)
    seconds: float

    def as_dict(self) -> dict[str, Any]:
        return {
            "model": self.model,
            "off_diagonal": self.off_diagonal,
            "variation": self.variation,
            "bias": self.bias,
            "gravity_variation": self.gravity_variation,
            "diagonal": list(self.diagonal),
            "loads": list(self.loads),
            "seconds": self.seconds,
        }


def check_model(sdf_text: str, model: str, plan: ArmPlan) -> ModelFigures:
    from pydrake.all import MultibodyPlant, Parser

    t0 = time.perf_counter()
    plant = MultibodyPlant(time_step=1e-3)
    parser = Parser(plant)
    parser.SetStrictParsing()
    parser.AddModelsFromString(sdf_text, "sdf")
    plant.mutable_gravity_field().set_gravity_vector(np.array(plan.gravity, dtype=float))  # type: ignore[arg-type]
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    nq, nv = plant.num_positions(), plant.num_velocities()
    couplings = mimic_couplings(sdf_text)
    col = {j: i for i, j in enumerate(plan.joints)}
    C = np.zeros((nv, len(plan.joints)))
    c0 = np.zeros(nq)
    kinds = []
    for j in plan.joints:
        kinds.append(plant.GetJointByName(j).type_name())
    for index in plant.GetJointIndices():
        joint = plant.get_joint(index)
        if joint.num_velocities() != 1:
            continue
        name, mult, off, cur = joint.name(), 1.0, 0.0, joint.name()
        while cur in couplings:
            leader, m, o = couplings[cur]
            off += mult * o
            mult *= m
            cur = leader
        if cur not in col:
            raise VerifyInputError(
                plan.directory / plan.models[model], name, f"joint {name} follows no arm joint"
            )
        C[joint.velocity_start(), col[cur]] = mult
        c0[joint.position_start()] = off
    rng = np.random.default_rng(plan.seed)
    span = np.array([np.pi if "revolute" in k else 0.3 for k in kinds])
    diag0 = loads0 = None
    off_d = var = bias = gvar = 0.0
    weight = max(
        plant.CalcTotalMass(ctx) * float(np.linalg.norm(plant.gravity_field().gravity_vector())),
        1e-300,
    )
    reach = _reach(plant, ctx)
    k_max = max(plan.k.values()) if plan.k else 1.0
    for _ in range(plan.samples):
        qi = rng.uniform(-1.0, 1.0, len(plan.joints)) * span
        vi = rng.uniform(-2.0, 2.0, len(plan.joints))
        plant.SetPositions(ctx, C @ qi + c0)  # one position per velocity on these joints
        plant.SetVelocities(ctx, C @ vi)  # type: ignore[arg-type]
        Mr = C.T @ plant.CalcMassMatrix(ctx) @ C
        d = np.diag(Mr).copy()
        off = Mr - np.diag(d)
        gr = -(C.T @ plant.CalcGravityGeneralizedForces(ctx))  # g' of M q'' + v + g = u
        br = C.T @ plant.CalcBiasTerm(ctx)
        if diag0 is None:
            diag0, loads0 = d, gr
        off_d = max(off_d, float(np.max(np.abs(off))) / float(np.min(np.abs(d))))
        var = max(var, float(np.max(np.abs(d - diag0) / np.abs(diag0))))
        bias = max(bias, float(np.max(np.abs(br))) / (k_max * float(np.max(vi**2))))
        gvar = max(gvar, float(np.max(np.abs(gr - loads0))) / (weight * reach))
    assert diag0 is not None and loads0 is not None
    return ModelFigures(
        model,
        off_d,
        var,
        bias,
        gvar,
        tuple(map(float, diag0)),
        tuple(map(float, loads0)),
        time.perf_counter() - t0,
    )


def _reach(plant: Any, ctx: Any) -> float:
    """Largest distance of a body origin from the world origin at q = 0 (m)."""
    from pydrake.all import BodyIndex

    far = 1e-300
    for i in range(plant.num_bodies()):
        p = plant.get_body(BodyIndex(i)).EvalPoseInWorld(ctx).translation()
        far = max(far, float(np.linalg.norm(p)))
    return far


@dataclass(frozen=True)
class StepFigures:
    """plant.py's step: per model, the other joints' largest excursion over the step."""

    joint: str
    step: float
    disturbance: dict[str, float]  # model -> max over other joints (rad or m)
    excursions: dict[str, dict[str, float]]
    seconds: float


def check_step(directory: Path) -> StepFigures:
    from compiler.verify.plant_run import Call, PlantError, run_plant

    t0 = time.perf_counter()
    calls = [Call("simulate", ({"file": f"{m}.sdf"},), then="excursions") for m in MODELS]
    plant = run_plant(directory, [f"{m}.sdf" for m in MODELS], ["STEP_JOINT", "STEP"], calls)
    ex: dict[str, dict[str, float]] = dict(zip(MODELS, plant.results, strict=True))
    joint = str(plant.constants["STEP_JOINT"])
    try:
        step = float(plant.constants["STEP"])
    except ValueError:
        raise PlantError(directory / "plant.py", "STEP must be a number") from None
    dist = {m: max((v for j, v in ex[m].items() if j != joint), default=0.0) for m in MODELS}
    return StepFigures(joint, step, dist, ex, time.perf_counter() - t0)


def read_design(directory: Path) -> dict[str, Any] | None:
    """design.json as data, or None when it cannot be read (the linkage plan loader then
    reports why)."""
    from compiler.verify.plan import read_record

    try:
        doc = read_record(directory)
    except CompilerError:  # unreadable or refused: the linkage plan loader reports why
        return None
    return doc if isinstance(doc, dict) else None


def design_name(directory: Path) -> str:
    """The design's name, once its record is known readable: from the plan of its claims
    (a serial arm's claim decoupled_dynamics has its own plan, here; every other claim's
    is compiler.verify.plan's)."""
    doc = read_design(directory)
    if doc is not None and "decoupled_dynamics" in claims_of(doc):
        return load_arm_plan(directory, doc).name
    return load_plan(directory).name
