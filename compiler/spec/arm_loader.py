"""Stages 3 and 4 of the loader for a `serial-arm` spec: references, then the arm IR.

Links given by pose: a joint's parent is the previous link (`world` for the first), its
axis is not the zero vector; DH rows expand into such links (compiler/spec/sugar/dh.py).
References: a disc's carrier is a link; a belt names a joint; a gear names another disc;
gears form no cycle; a counterweight names a link; the stepped joint is a joint; every
name (links, joints, discs and what the compiler generates from them: counterweight
links and welds, disc axles) is distinct and not reserved in SDFormat. Gravity and a
disc's axis must not be the zero vector.
"""

from __future__ import annotations

import math
from typing import Any

from compiler.errors import Diagnostic, diagnostic
from compiler.ir import names
from compiler.ir.arm import ArmLink, CounterweightSpec, DHRow, Disc, SerialArm
from compiler.ir.arm_config import ArmVerifyConfig, LoadedArmSpec
from compiler.ir.multibody import WORLD
from compiler.spec.arm_model import (
    ArmBeltDrive,
    ArmLinkSpec,
    DecoupledBalance,
    DHSpec,
    SerialArmSpec,
)
from compiler.spec.model import SpecV1
from compiler.spec.sugar.dh import expand_dh, expanded_data
from compiler.spec.units import show


def check_arm(spec: SpecV1, file: str, smap: dict[str, tuple[int, int]]) -> list[Diagnostic]:
    diags: list[Diagnostic] = []

    def err(fld: str, message: str) -> None:
        diags.append(diagnostic(file, smap, fld, message))

    arm = spec.mechanism
    assert isinstance(arm, SerialArmSpec) and isinstance(spec.balance, DecoupledBalance)
    links = list(arm.links)
    joints = {lk.joint.name: n for n, lk in arm.links.items()}
    taken: dict[str, str] = {}

    def claim(name: str, fld: str) -> None:
        if names.is_reserved(name):
            err(fld, f"{show(name)} is reserved in SDFormat ({names.RESERVED_RULE})")
        elif name in taken:
            err(fld, f"{show(name)} is already the name of {taken[name]}: names must differ")
        else:
            taken[name] = fld

    for n in arm.links:
        claim(n, f"mechanism.links.{n}")
    for n, lk in arm.links.items():
        claim(lk.joint.name, f"mechanism.links.{n}.joint.name")
    for n in arm.discs:
        claim(n, f"mechanism.discs.{n}")
        claim(names.disc_axle(n), f"mechanism.discs.{n}")
    for n in spec.balance.counterweights:
        cw = names.counterweight_link(n)
        claim(cw, f"balance.counterweights.{n}")
        claim(names.counterweight_weld(cw), f"balance.counterweights.{n}")
    _check_joints(err, arm)
    if not any(arm.gravity):
        err("mechanism.gravity", "gravity must not be the zero vector (give the base frame's g)")
    for n, lk in arm.links.items():
        _triangle(
            err, f"mechanism.links.{n}.inertia", (lk.inertia.Jx, lk.inertia.Jy, lk.inertia.Jz)
        )
    for n, d in arm.discs.items():
        base = f"mechanism.discs.{n}"
        jz = d.inertia.Jz
        jx = d.inertia.Jx if d.inertia.Jx is not None else jz / 2
        jy = d.inertia.Jy if d.inertia.Jy is not None else jz / 2
        _triangle(err, f"{base}.inertia", (jx, jy, jz))
        if d.carrier not in arm.links:
            err(f"{base}.carrier", f"unknown link {show(d.carrier)} (links: {', '.join(links)})")
        if not any(d.axis):
            err(f"{base}.axis", "the axle direction must not be the zero vector")
        if isinstance(d.drive, ArmBeltDrive):
            if d.drive.belt not in joints:
                err(
                    f"{base}.drive.belt",
                    f"unknown joint {show(d.drive.belt)} (joints: {', '.join(joints)})",
                )
        elif d.drive.gear not in arm.discs or d.drive.gear == n:
            others = ", ".join(x for x in arm.discs if x != n) or "none"
            err(f"{base}.drive.gear", f"unknown disc {show(d.drive.gear)} (other discs: {others})")
    for n, d in arm.discs.items():  # gear chains end at a belt
        seen, cur = {n}, d
        while not isinstance(cur.drive, ArmBeltDrive) and cur.drive.gear in arm.discs:
            if cur.drive.gear in seen:
                err(f"mechanism.discs.{n}.drive.gear", "gears form a cycle: one must be a belt")
                break
            seen.add(cur.drive.gear)
            cur = arm.discs[cur.drive.gear]
    for n in spec.balance.counterweights:
        if n not in arm.links:
            err(
                f"balance.counterweights.{n}", f"unknown link {show(n)} (links: {', '.join(links)})"
            )
    step = spec.verify.step
    if step is not None and step.joint not in joints:
        err("verify.step.joint", f"unknown joint {show(step.joint)} (joints: {', '.join(joints)})")
    return diags


def _check_joints(err: Any, arm: SerialArmSpec) -> None:
    """A joint given by point and axis: its parent is the previous link (`world` for the
    first), its axis not the zero vector."""
    previous = WORLD
    for n, lk in arm.links.items():
        base = f"mechanism.links.{n}.joint"
        if lk.joint.parent is not None and lk.joint.parent != previous:
            err(
                f"{base}.parent",
                f"the parent of {n} must be {show(previous)} (a serial arm's joint connects "
                f"a link to the previous one), got {show(lk.joint.parent)}",
            )
        if lk.joint.axis is not None and not any(lk.joint.axis):
            err(f"{base}.axis", "the joint axis must not be the zero vector")
        previous = n


def _triangle(err: Any, fld: str, j: tuple[float, float, float]) -> None:
    for i, axis in enumerate("xyz"):
        if j[i] > sum(j) - j[i] + 1e-12 * max(j):
            err(
                fld,
                f"J{axis} = {j[i]:g} kg m^2 exceeds the sum of the other two principal "
                f"inertias ({sum(j) - j[i]:g}): no mass distribution has these inertias",
            )
            return


def _unit(v: list[float]) -> tuple[float, float, float]:
    n = math.sqrt(sum(x * x for x in v))
    return (v[0] / n, v[1] / n, v[2] / n)


def _v3(v: list[float]) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _link(name: str, lk: ArmLinkSpec, row: DHSpec | None, previous: str) -> ArmLink:
    """A link of the expanded spec (pose, joint point and axis) as the IR's; its joint's
    parent defaults to the previous link (`world` for the first)."""
    assert lk.pose is not None and lk.joint.at is not None and lk.joint.axis is not None
    return ArmLink(
        name=name,
        joint=lk.joint.name,
        kind=lk.joint.type,
        parent=lk.joint.parent or previous,
        position=_v3(lk.pose.position),
        rpy=_v3(lk.pose.rpy),
        joint_at=_v3(lk.joint.at),
        joint_axis=_unit(lk.joint.axis),
        mass=lk.mass,
        com=_v3(lk.com),
        moments=(lk.inertia.Jx, lk.inertia.Jy, lk.inertia.Jz),
        effort_limit=lk.joint.effort_limit,
        dh=None if row is None else DHRow(row.a, row.alpha, row.d, row.theta),
    )


def lower_arm(
    spec: SpecV1, raw: dict[str, Any], file: str, smap: dict[str, tuple[int, int]]
) -> LoadedArmSpec:
    arm = spec.mechanism
    balance = spec.balance
    assert isinstance(arm, SerialArmSpec) and isinstance(balance, DecoupledBalance)
    expanded, rows = expand_dh(arm)
    names_ = [WORLD, *expanded.links]
    links = tuple(
        _link(n, lk, rows.get(n), names_[i]) for i, (n, lk) in enumerate(expanded.links.items())
    )
    discs = []
    for n, d in arm.discs.items():
        jz = d.inertia.Jz
        jx = d.inertia.Jx if d.inertia.Jx is not None else jz / 2
        jy = d.inertia.Jy if d.inertia.Jy is not None else jz / 2
        belt = d.drive.belt if isinstance(d.drive, ArmBeltDrive) else None
        gear = None if isinstance(d.drive, ArmBeltDrive) else d.drive.gear
        ratio = None
        if not isinstance(d.drive, ArmBeltDrive) and d.drive.ratio != "solve":
            ratio = float(d.drive.ratio)
        discs.append(
            Disc(
                n,
                d.carrier,
                _v3(d.position),
                _unit(d.axis),
                d.mass,
                (jx, jy, jz),
                belt,
                gear,
                ratio,
            )
        )
    cws = tuple(CounterweightSpec(n, c.mass, c.radius) for n, c in balance.counterweights.items())
    ir = SerialArm(spec.name, links, tuple(discs), cws, _v3(arm.gravity), file, smap)
    joints = [lk.joint for lk in links]
    v = spec.verify
    step = v.step
    config = ArmVerifyConfig(
        samples=v.samples if "samples" in v.model_fields_set else 200,
        seed=v.seed or 0,
        step_joint=joints.index(step.joint) if step is not None else 0,
        step=step.size if step is not None else 0.2,
        duration=step.duration if step is not None else 2.0,
    )
    data = spec.model_dump(mode="python", exclude_none=True)
    return LoadedArmSpec(
        path=file,
        name=spec.name,
        description=spec.description,
        arm=ir,
        strategy=balance.strategy,
        verify=config,
        source_map=smap,
        inputs=data,
        expanded=expanded_data(raw, arm),
    )
