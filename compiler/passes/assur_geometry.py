"""The geometry of the Assur-group strategies: the six-bar with the added group at a given
alpha on the base four-bar (compiler/kinematics/four_bar.py; RRR: the crossed
anti-parallelogram C-P2-P2'-P3; RRP: the Scott-Russell branch with E away from C)."""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, replace

import numpy as np

from compiler.errors import DesignError
from compiler.ir.config import AssurGroupConfig
from compiler.ir.mechanism import GROUND, AssemblyHint, Body, Joint, Mechanism
from compiler.ir.names import fresh
from compiler.kinematics import drive, solve
from compiler.kinematics.four_bar import FourBar, four_bar
from compiler.passes.topology import decompose


@dataclass(frozen=True)
class GroupNames:
    attach_point: str  # P2 (RRR) or D (RRP), on the rocker
    middle: str  # P2' or E
    ground_point: str  # P3 or the guide point (at C)
    joint_attach: str
    joint_middle: str
    joint_ground: str


def insert_group(
    mech: Mechanism,
    fb: FourBar,
    cfg: AssurGroupConfig,
    alpha: float,
    inertia: dict[str, float] | None = None,
) -> tuple[Mechanism, GroupNames]:
    """The six-bar: `mech` plus the Assur group at `alpha`, decomposed. Radii of gyration of
    the added links come from `inertia` (body -> kg m^2, default 0 until solved)."""
    link, rrr = cfg.link, cfg.kind == "RRR"
    names = _group_names(mech, fb, rrr, cfg.link.name, cfg.other.name)
    arm = cfg.other.length if rrr else link.length  # l3' = l5 (eq. 12) or l3' = l4 (eq. 38)
    p2 = fb.p_c + arm * fb.u_cb * cmath.exp(1j * alpha)
    bodies = []
    for b in mech.bodies:
        if b.name == fb.rocker:
            b = replace(b, points=b.points + ((names.attach_point, (p2.real, p2.imag)),))
        if b.is_ground:
            g = fb.c_world + (link.length * fb.u_base if rrr else 0)
            b = replace(b, points=b.points + ((names.ground_point, (g.real, g.imag)),))
        bodies.append(b)
    guide_dir = cmath.phase(fb.u_base) + cfg.guide_angle
    added, joints = _group_links(fb, cfg, names, inertia or {}, guide_dir)
    six = replace(
        mech,
        bodies=(*bodies, *added),
        joints=mech.joints + joints,
        dyads=(),
        assembly=mech.assembly + (_closure_hint(mech, fb, cfg, names, p2, guide_dir),),
    )
    return decompose(six), names


def _group_names(mech: Mechanism, fb: FourBar, rrr: bool, link: str, other: str) -> GroupNames:
    """Fresh names of the group's points and joints (links and joints share one SDFormat
    namespace: the new joints avoid both)."""
    jnames = {j.name for j in mech.joints} | {b.name for b in mech.bodies} | {link, other}
    pnames_r = {n for n, _ in mech.body(fb.rocker).points}
    pnames_g = {n for n, _ in mech.body(GROUND).points}
    return GroupNames(
        attach_point=fresh(pnames_r, "P2" if rrr else "D"),
        middle="P2p" if rrr else "E",
        ground_point=fresh(pnames_g, "P3" if rrr else "G5"),
        joint_attach=fresh(jnames, "P2" if rrr else "D"),
        joint_middle=fresh(jnames, "P2p" if rrr else "E"),
        joint_ground=fresh(jnames, "P3" if rrr else "guide5"),
    )


def _group_links(
    fb: FourBar,
    cfg: AssurGroupConfig,
    names: GroupNames,
    inertia: dict[str, float],
    guide_dir: float,
) -> tuple[tuple[Body, Body], tuple[Joint, Joint, Joint]]:
    """The group's two links and three joints: to the rocker, between the links, and to
    the ground (revolute for RRR, the guide for RRP)."""
    link, other = cfg.link, cfg.other
    attach = Joint(
        names.joint_attach, "revolute", fb.rocker, names.attach_point, link.name, names.attach_point
    )
    middle = Joint(
        names.joint_middle, "revolute", link.name, names.middle, other.name, names.middle
    )
    first = Body(
        link.name,
        link.mass,
        (link.com, 0.0),
        inertia.get(link.name, 0.0),
        ((names.attach_point, (0.0, 0.0)), (names.middle, (link.length, 0.0))),
    )
    if cfg.kind == "RRR":
        second = Body(
            other.name,
            other.mass,
            (other.com, 0.0),
            inertia.get(other.name, 0.0),
            ((names.ground_point, (0.0, 0.0)), (names.middle, (other.length, 0.0))),
        )
        ground = Joint(
            names.joint_ground,
            "revolute",
            GROUND,
            names.ground_point,
            other.name,
            names.ground_point,
        )
    else:
        second = Body(
            other.name,
            other.mass,
            (0.0, 0.0),
            inertia.get(other.name, 0.0),
            ((names.middle, (0.0, 0.0)),),
        )
        ground = Joint(
            names.joint_ground,
            "prismatic",
            GROUND,
            names.ground_point,
            other.name,
            names.middle,
            guide_dir,
        )
    return (first, second), (attach, middle, ground)


def _closure_hint(
    mech: Mechanism,
    fb: FourBar,
    cfg: AssurGroupConfig,
    names: GroupNames,
    p2: complex,
    guide_dir: float,
) -> AssemblyHint:
    """Closure of the added loop at the initial configuration: the crossed assembly for RRR
    (docs/papers.md, R1), the Scott-Russell branch (E away from C) for RRP."""
    base = solve(mech, drive.initial(mech))
    p2w = complex(base[fb.rocker].point(p2)[0][0])
    if cfg.kind == "RRR":
        p3w = fb.c_world + cfg.link.length * fb.u_base
        parallel = p2w + (p3w - fb.c_world)
        side_par = np.sign((np.conj(p3w - p2w) * (parallel - p2w)).imag)
        return AssemblyHint(
            names.joint_middle, int(-side_par) or 1, (names.joint_attach, names.joint_ground)
        )
    u = cmath.exp(1j * guide_dir)
    along = ((p2w - fb.c_world) * u.conjugate()).real
    return AssemblyHint(names.joint_middle, 1 if along >= 0 else -1)


def prepare_four_bar(mech: Mechanism, cfg: AssurGroupConfig) -> Mechanism:
    """The four-bar with its coupler a physical pendulum (eq. 28): set, or required."""
    if cfg.coupler_pendulum == "set":
        fb = four_bar(mech, cfg.attach_to)
        if not 0 < fb.r2 < fb.l2:
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.bodies.{fb.coupler}.com",
                        "the coupler cannot be a physical pendulum "
                        "(eq. 28: k2^2 = r2 (l2 - r2)) with its centre of mass at "
                        f"r2 = {fb.r2:.6g} m outside A-B "
                        f"(l2 = {fb.l2:.6g} m)",
                    )
                ]
            )
        k2sq = fb.r2 * (fb.l2 - fb.r2)
        bodies = tuple(
            replace(b, inertia=b.mass * k2sq) if b.name == fb.coupler else b for b in mech.bodies
        )
        mech = replace(mech, bodies=bodies)
    else:
        fb = four_bar(mech, cfg.attach_to)
        c = mech.body(fb.coupler)
        need = fb.r2 * (fb.l2 - fb.r2)
        if not math.isclose(c.inertia / c.mass, need, rel_tol=1e-9, abs_tol=1e-15 * fb.l2**2):
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.bodies.{fb.coupler}",
                        f"the coupler is not a physical pendulum (eq. 28): k2^2 = "
                        f"{c.inertia / c.mass:.6g} m^2, needs r2 (l2 - r2) = {need:.6g} m^2 "
                        f"(k2 = {math.sqrt(max(need, 0)):.6g} m)",
                    )
                ]
            )
    return mech
