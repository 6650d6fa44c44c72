"""Spec file -> `LoadedSpec`: parse, validate, check references, lower to the IR.

1. YAML: `yaml.compose` with the SafeLoader (nothing is constructed, nothing evaluated);
   the node tree is walked here into plain values (dict, list, str, int, float, bool,
   None) while a source map `dotted.path -> (line, column)` is recorded (1-based; a
   mapping entry is located at its key, a list item `path.N` at the item). Plain scalars
   are resolved with the YAML 1.2 core schema (so `1e-4` is a number and `no` or `on` are
   strings, unlike PyYAML's YAML 1.1 rules). Duplicate keys, unsupported tags, complex
   keys and recursive aliases are errors (compiler/spec/yaml_source.py).
2. Schema: `compiler.spec.model.SpecV1`; every pydantic error becomes a located
   `Diagnostic` worded for spec authors (compiler/spec/validation.py).
3. References: joints name existing points, the input joint is revolute to ground, ...
4. Lowering: `Mechanism` (dyads empty: the topology pass decomposes it), the balance and
   verify settings, and the spec as plain SI data (`LoadedSpec.inputs`).

All problems of a stage are collected and raised as one `SpecError`; stage 3 runs only
on a spec that passed stages 1 and 2.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, replace
from typing import TYPE_CHECKING, Any, TypeVar, Union

from pydantic import BaseModel

from compiler.errors import Diagnostic, SpecError, diagnostic
from compiler.ir.config import (
    AddedLink,
    AnyMotionConfig,
    AssurGroupConfig,
    BalanceConfig,
    CounterweightRequest,
    LoadedSpec,
    RandomStates,
    Tolerances,
    VerifyConfig,
)
from compiler.ir.mechanism import GROUND, AssemblyHint, Body, InputMotion, Joint, Mechanism
from compiler.ir.names import model_name_problems
from compiler.spec.balance_model import MomentumBalance
from compiler.spec.counter_rotation import check_counter_rotations, lower_counter_rotations
from compiler.spec.drive_law import check_laws, drive_law
from compiler.spec.model import (
    AssurRRPBalance,
    AssurRRRBalance,
    BodySpec,
    CounterRotationBalance,
    DecoupledBalance,
    GivenCounterweightSpec,
    PlanarLinkage,
    PrismaticJoint,
    RRRGroupSpec,
    SerialArmSpec,
    SpecV1,
)
from compiler.spec.momentum import check_momentum, lower_momentum
from compiler.spec.pose_drive import check_drive, lower_drive
from compiler.spec.rules import check_rules, lower_rules, with_rules
from compiler.spec.source import read_spec
from compiler.spec.sugar import expand, relabel
from compiler.spec.units import show
from compiler.spec.validation import _validate, validate_document  # noqa: F401 (re-exported)
from compiler.spec.yaml_source import _parse, field_path  # noqa: F401 (re-exported)

if TYPE_CHECKING:
    from compiler.ir.arm_config import LoadedArmSpec

AnySpec = Union[LoadedSpec, "LoadedArmSpec"]
M = TypeVar("M", bound=BaseModel)

__all__ = [
    "load_spec",
    "load_text",
    "load_data",
    "parse_document",
    "field_path",
    "validate_document",
]


# ---- stage 3: references ------------------------------------------------------------------
def _names(names: Any) -> str:
    return ", ".join(names) if names else "none"


def _check(spec: SpecV1, file: str, smap: dict[str, tuple[int, int]]) -> list[Diagnostic]:
    diags: list[Diagnostic] = []

    def err(fld: str, message: str) -> None:
        diags.append(diagnostic(file, smap, fld, message))

    mech = spec.mechanism
    assert isinstance(mech, PlanarLinkage) and not isinstance(spec.balance, DecoupledBalance)
    bodies: dict[str, Any] = {GROUND: mech.bodies.ground, **mech.bodies.moving()}
    for jname, joint in mech.joints.items():
        base = f"mechanism.joints.{jname}.connects"
        ends = []
        for i, ref in enumerate(joint.connects):
            bname, _, pname = ref.partition(".")
            ends.append(bname)
            body = bodies.get(bname)
            if body is None:
                err(f"{base}.{i}", f"unknown body {show(bname)} (bodies: {_names(bodies)})")
            elif pname not in body.points:
                err(
                    f"{base}.{i}",
                    f"body {show(bname)} has no point {show(pname)} "
                    f"(its points: {_names(body.points)})",
                )
        if ends[0] == ends[1]:
            err(base, f"a joint must connect two different bodies, got {show(ends[0])} twice")
    joints = mech.joints
    for mid, hint in mech.assembly.items():
        base = f"mechanism.assembly.{mid}"
        if mid not in joints:
            err(base, f"unknown joint {show(mid)} (joints: {_names(joints)})")
        if hint.left_of is not None:
            for i, jn in enumerate(hint.left_of):
                if jn not in joints:
                    err(
                        f"{base}.left_of.{i}",
                        f"unknown joint {show(jn)} (joints: {_names(joints)})",
                    )
                elif jn == mid:
                    err(f"{base}.left_of.{i}", f"the line must join two other joints than {mid}")
            if hint.left_of[0] == hint.left_of[1]:
                err(
                    f"{base}.left_of",
                    f"must name two different joints, got {show(hint.left_of[0])} twice",
                )
    seen: dict[str, str] = {}
    for fld, inp in mech.drives:
        driver = joints.get(inp.joint)
        if driver is None:
            err(f"{fld}.joint", f"unknown joint {show(inp.joint)} (joints: {_names(joints)})")
            continue
        if inp.joint in seen:
            err(f"{fld}.joint", f"joint {inp.joint} is already driven by {seen[inp.joint]}")
        seen[inp.joint] = fld
        ends = [r.partition(".")[0] for r in driver.connects]
        if driver.type != "revolute":
            err(
                f"{fld}.joint",
                f"the input joint must be revolute, {inp.joint} is {driver.type}",
            )
        elif GROUND not in ends:
            err(
                f"{fld}.joint",
                f"the input joint must connect ground, "
                f"{inp.joint} connects {ends[0]} and {ends[1]}",
            )
    check_laws(mech, err)
    check_drive(mech, bodies, err)
    _check_balance(spec.balance, "balance", bodies, joints, err)
    # discs may sit on the links the structural rules add, at their joints
    xbodies, xjoints = with_rules(spec.balance, mech, bodies, joints)
    xmech = mech.model_copy(update={"joints": xjoints}) if xjoints != joints else mech
    if isinstance(spec.balance, MomentumBalance):
        check_momentum(spec.balance, xmech, xbodies, err)
    if isinstance(spec.balance, CounterRotationBalance):
        check_counter_rotations(spec.balance, xmech, xbodies, err)
        for label, alt in spec.balance.compare.items():
            _check_balance(alt, f"balance.compare.{label}", bodies, joints, err)
    return diags


def _check_balance(
    balance: Any,
    at: str,
    bodies: dict[str, Any],
    joints: dict[str, Any],
    err: Callable[[str, str], None],
) -> None:
    """The balance section's references to bodies (`at`: its field path)."""
    added: dict[str, str] = {}  # bodies the strategy adds -> field that names them
    if at == "balance":
        added.update(check_rules(balance, bodies, joints, err))
    if isinstance(balance, AssurRRRBalance | AssurRRPBalance):
        g = balance.group
        if g.attach_to == GROUND or g.attach_to not in bodies:
            err(
                f"{at}.group.attach_to",
                f"unknown moving body {show(g.attach_to)} (bodies: {_names(bodies)})",
            )
        new = (
            ((g.coupler.name, "coupler"), (g.rocker.name, "rocker"))
            if isinstance(g, RRRGroupSpec)
            else ((g.link.name, "link"), (g.slider.name, "slider"))
        )
        for name, key in new:
            fld = f"{at}.group.{key}.name"
            if name == GROUND or name in bodies or name in added:
                err(fld, f"{show(name)} is already a body: the added links need new names")
            added[name] = fld
        am = balance.any_motion
        if am is not None:
            ground_points = bodies[GROUND].points
            if am.disc.at is not None and am.disc.at not in ground_points:
                err(
                    f"{at}.any_motion.disc.at",
                    f"unknown ground point {show(am.disc.at)} "
                    f"(ground points: {_names(ground_points)})",
                )
            if am.disc.name == GROUND or am.disc.name in bodies or am.disc.name in added:
                err(f"{at}.any_motion.disc.name", f"{show(am.disc.name)} is already a body")
    links = [(n, f"mechanism.bodies.{n}") for n in bodies]
    links += [(n, fld) for n, fld in added.items() if n != GROUND and n not in bodies]
    rails = [
        (
            jname,
            f"mechanism.joints.{jname}",
            [
                (b, pn, f"mechanism.bodies.{b}.points.{pn}")
                for b in {r.partition(".")[0] for r in j.connects}
                if b in bodies
                for pn in bodies[b].points
            ],
        )
        for jname, j in joints.items()
        if isinstance(j, PrismaticJoint)
    ]
    cw_bodies = [b for b in balance.counterweights if b != GROUND]
    joint_names = [(n, f"mechanism.joints.{n}") for n in joints]
    for fld, message in model_name_problems(links, joint_names, cw_bodies, rails):
        err(fld, message)
    known = set(bodies) | set(added)
    for bname in balance.counterweights:
        fld = f"{at}.counterweights.{bname}"
        if bname == GROUND:
            err(fld, "ground is fixed: it cannot carry a counterweight")
        elif bname not in known:
            err(fld, f"unknown body {show(bname)} (bodies: {', '.join([*bodies, *added])})")
    for bname in balance.references.counterweights:
        fld = f"{at}.references.counterweights.{bname}"
        if bname not in balance.counterweights:
            err(fld, f"no counterweight is asked for on {show(bname)}")
    if not isinstance(balance, AssurRRRBalance | AssurRRPBalance):
        for key in ("alpha_optimum", "peak_torque_ratio"):
            if getattr(balance.references, key) is not None:
                err(
                    f"{at}.references.{key}",
                    "only the assur-rrr and assur-rrp strategies have a free angle alpha",
                )


# ---- stage 4: lowering ------------------------------------------------------------------------
def _vec(p: list[float]) -> tuple[float, float]:
    return (float(p[0]), float(p[1]))


def _body(name: str, b: BodySpec) -> Body:
    if b.inertia is not None:
        inertia = b.inertia
    else:
        k = b.radius_of_gyration or 0.0
        inertia = b.mass * k * k
    points = tuple((n, _vec(p)) for n, p in b.points.items())
    return Body(name, b.mass, _vec(b.com), inertia, points)


def _lower(
    spec: SpecV1, raw: dict[str, Any], file: str, smap: dict[str, tuple[int, int]]
) -> LoadedSpec:
    mech = spec.mechanism
    assert isinstance(mech, PlanarLinkage) and not isinstance(spec.balance, DecoupledBalance)
    moving = mech.bodies.moving()
    ground = Body(
        GROUND,
        0.0,
        (0.0, 0.0),
        0.0,
        tuple((n, _vec(p)) for n, p in mech.bodies.ground.points.items()),
    )
    bodies = [ground if name == GROUND else _body(name, moving[name]) for name in _order(raw)]
    joints = []
    for jname, j in mech.joints.items():
        (ba, _, pa), (bb, _, pb) = (r.partition(".") for r in j.connects)
        rng = None if j.range is None else (j.range[0], j.range[1])
        if isinstance(j, PrismaticJoint):
            joints.append(Joint(jname, "prismatic", ba, pa, bb, pb, j.axis, rng))
        else:
            joints.append(Joint(jname, "revolute", ba, pa, bb, pb, range=rng))
    actuated, pose_drive = lower_drive(mech)
    inputs = list(actuated)
    for _, inp in mech.drives:
        ends = [r.partition(".")[0] for r in mech.joints[inp.joint].connects]
        driven = ends[1] if ends[0] == GROUND else ends[0]
        inputs.append(InputMotion(inp.joint, driven, inp.angle, inp.speed, drive_law(inp)))
    hints = []
    for mid, h in mech.assembly.items():
        if h.left_of is not None:
            hints.append(AssemblyHint(mid, 1, (h.left_of[0], h.left_of[1])))
        else:
            hints.append(AssemblyHint(mid, 1 if h.along_guide == "ahead" else -1))
    mechanism = Mechanism(
        name=spec.name,
        bodies=tuple(bodies),
        joints=tuple(joints),
        inputs=tuple(inputs),
        assembly=tuple(hints),
        drive=pose_drive,
        source_file=file,
        source_map=smap,
    )
    balance = _balance_config(spec.balance)
    tol = spec.verify.tolerances
    defaults = Tolerances()
    tolerances = Tolerances(
        **{
            f: (getattr(tol, f) if getattr(tol, f) is not None else getattr(defaults, f))
            for f in type(tol).model_fields
        }
    )
    verify = VerifyConfig(spec.verify.cycles, spec.verify.samples, tolerances, _random_states(spec))
    return LoadedSpec(
        path=file,
        name=spec.name,
        description=spec.description,
        mechanism=mechanism,
        balance=balance,
        verify=verify,
        source_map=smap,
        inputs=_inputs(spec, raw, tolerances),
    )


def _balance_config(b: Any) -> BalanceConfig:
    return BalanceConfig(
        strategy=b.strategy,
        counterweights=()
        if isinstance(b, MomentumBalance)
        else tuple(_request(body, c) for body, c in b.counterweights.items()),
        assur=_assur(b),
        references=_references(b.references),
        printed_references=b.references.printed,
        counter_rotation=lower_counter_rotations(b, _balance_config),
        any_motion=_any_motion(b),
        momentum=lower_momentum(b),
        rules=lower_rules(b),
    )


def _any_motion(b: Any) -> AnyMotionConfig | None:
    am = getattr(b, "any_motion", None)
    if am is None:
        return None
    d = am.disc
    return AnyMotionConfig(d.name, d.at, d.ratio, d.inertia, d.mass)


def _request(body: str, c: Any) -> CounterweightRequest:
    if isinstance(c, GivenCounterweightSpec):
        return CounterweightRequest(body, None, c.mass, c.radius_of_gyration, _vec(c.position))
    return CounterweightRequest(body, c.radius, c.mass, c.radius_of_gyration)


def _references(refs: Any) -> dict[str, float]:
    """Published values by the name of the design value they compare with, in its unit."""
    out = {f"counterweight.{b}.mass": v for b, v in refs.counterweights.items()}
    if refs.alpha_optimum is not None:
        out["alpha.optimum"] = math.degrees(refs.alpha_optimum % (2 * math.pi))
    if refs.peak_torque_ratio is not None:
        out["alpha.peak_torque_ratio"] = refs.peak_torque_ratio
    return out


def _assur(balance: Any) -> AssurGroupConfig | None:
    if not isinstance(balance, AssurRRRBalance | AssurRRPBalance):
        return None
    g = balance.group
    alpha = g.alpha % (2 * math.pi) if isinstance(g.alpha, float) else None
    optimize = None if isinstance(g.alpha, float) else g.alpha.optimize
    if isinstance(g, RRRGroupSpec):
        link = AddedLink(g.coupler.name, g.coupler.length, g.coupler.com, g.coupler.mass)
        other = AddedLink(g.rocker.name, g.rocker.length, g.rocker.com, g.rocker.mass)
        return AssurGroupConfig(
            "RRR",
            g.attach_to,
            link,
            other,
            alpha,
            optimize,
            coupler_pendulum=g.coupler_pendulum,
            sweep_points=balance.sweep_points,
            singularity_margin=g.singularity_margin,
        )
    link = AddedLink(g.link.name, g.link.length, g.link.com, g.link.mass)
    slider = AddedLink(g.slider.name, 0.0, 0.0, g.slider.mass)
    return AssurGroupConfig(
        "RRP",
        g.attach_to,
        link,
        slider,
        alpha,
        optimize,
        guide_angle=g.guide_angle,
        coupler_pendulum=g.coupler_pendulum,
        sweep_points=balance.sweep_points,
        singularity_margin=g.singularity_margin,
    )


def _order(raw: dict[str, Any]) -> list[str]:
    """Body names in file order (ground is a declared field, the others are extras)."""
    return list(raw["mechanism"]["bodies"])


def _inputs(spec: SpecV1, raw: dict[str, Any], tolerances: Tolerances) -> dict[str, Any]:
    """The spec as plain data: quantities as SI floats, defaults filled in, absent
    optional fields left out, mappings in file order."""
    data = spec.model_dump(mode="python", exclude_none=True)
    bodies = data["mechanism"]["bodies"]
    data["mechanism"]["bodies"] = {name: bodies[name] for name in _order(raw)}
    data["verify"]["tolerances"] = {
        f: getattr(tolerances, f) for f in type(spec.verify.tolerances).model_fields
    }
    if spec.verify.random_states is not None:  # (absent: the records stay as before)
        data["verify"]["random_states"] = asdict(_random_states(spec))
    return data


def _random_states(spec: SpecV1) -> RandomStates:
    rs, default = spec.verify.random_states, RandomStates()
    if rs is None:
        return default
    return RandomStates(
        **{
            f: getattr(rs if getattr(rs, f) is not None else default, f)
            for f in type(rs).model_fields
        }
    )


# ---- entry points -------------------------------------------------------------------------------
def _sorted(diags: list[Diagnostic]) -> list[Diagnostic]:
    return sorted(diags, key=lambda d: (d.line, d.column))


def load_text(text: str, path: str) -> AnySpec:
    """Load a spec from its text; `path` names it in diagnostics. Raises `SpecError`
    (all problems found, one diagnostic each) and nothing else on a bad spec."""
    data, walker = _parse(text, path)
    try:
        ex = expand(data, walker.smap, path)
    except SpecError as e:
        raise SpecError(_sorted(walker.diags + list(e.diagnostics))) from None
    data, smap = ex.data, ex.smap
    spec, diags = _validate(data, path, smap, walker.bad)
    diags = walker.diags + relabel(diags, ex.origins)
    if diags or spec is None:
        raise SpecError(_sorted(diags) or [Diagnostic(path, 1, 1, "", "invalid spec")])
    if isinstance(spec.mechanism, SerialArmSpec):
        from compiler.spec.arm_loader import check_arm, lower_arm

        problems = check_arm(spec, path, smap)
        if problems:
            raise SpecError(_sorted(problems))
        return lower_arm(spec, data, path, smap)
    problems = relabel(_check(spec, path, smap), ex.origins)
    if problems:
        raise SpecError(_sorted(problems))
    return replace(_lower(spec, data, path, smap), origins=ex.origins)


def parse_document(text: str, path: str) -> tuple[Any, dict[str, tuple[int, int]]]:
    """Stage 1 alone: YAML text -> plain data and its source map (`SpecError` on bad YAML).
    Used by the study files (compiler/design_space/), which share the spec's YAML rules."""
    data, walker = _parse(text, path)
    if walker.diags:
        raise SpecError(_sorted(walker.diags))
    return data, walker.smap


def load_data(data: Any, path: str, smap: dict[str, tuple[int, int]]) -> LoadedSpec:
    """Stages 2-4 on plain data (a parsed planar-linkage spec with some values replaced by
    a study): the same checks and diagnostics as `load_text`, located with `smap`."""
    ex = expand(data, smap, path)
    data, smap = ex.data, ex.smap
    spec, diags = _validate(data, path, smap, [])
    diags = relabel(diags, ex.origins)
    if diags or spec is None:
        raise SpecError(_sorted(diags) or [Diagnostic(path, 1, 1, "", "invalid spec")])
    if isinstance(spec.mechanism, SerialArmSpec):
        raise SpecError(
            [diagnostic(path, smap, "mechanism.kind", "studies take a planar-linkage spec")]
        )
    problems = relabel(_check(spec, path, smap), ex.origins)
    if problems:
        raise SpecError(_sorted(problems))
    return replace(_lower(spec, data, path, smap), origins=ex.origins)


def load_spec(path: str) -> AnySpec:
    """Load the spec file at `path` (UTF-8)."""
    return load_text(read_spec(path), path)
