"""Planar symbolic back end: the complex-form model of a planar mechanism built from the IR.

Every body frame is written in complex form (x + i y): a body point p is at
z + p e in the world, where z is the frame origin and e = exp(i theta) the unit vector of
the body's orientation. Links pivoted to ground and slider travels on ground guides are the
independent quantities; each class-two Assur group's loop closure expresses the orientation
of one of its links through them. Symbols are built from IR names (identifiers), never
from spec text.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import sympy as sp

from compiler.errors import DesignError, PassOrderError
from compiler.ir.derivation import Equation, SymbolInfo
from compiler.ir.mechanism import GROUND, Mechanism
from compiler.ir.texnames import latex_symbol


class Symbols:
    """Symbols for one mechanism, created once per name, with their LaTeX and values."""

    def __init__(self, keep: frozenset[str] = frozenset()) -> None:
        self.info: dict[str, SymbolInfo] = {}
        self.keep = keep  # names kept symbolic even where their value is zero

    def get(
        self, name: str, latex: str, meaning: str, value: float | None, unit: str, real: bool = True
    ) -> sp.Symbol:
        if name not in self.info:
            sym = sp.Symbol(name, real=True) if real else sp.Symbol(name)
            self.info[name] = SymbolInfo(sym, latex, meaning, value, unit)
        return self.info[name].symbol

    def coord(self, value: float, name: str, latex: str, meaning: str) -> sp.Expr:
        """A body-frame coordinate: a symbol where it is nonzero, exactly 0 otherwise."""
        if value == 0.0 and name not in self.keep:
            return sp.Integer(0)
        return self.get(name, latex, meaning, value, "m")

    def planar(
        self, xy: tuple[float, float], stem: str, latex: tuple[str, str], meaning: str
    ) -> sp.Expr:
        """x + i y of a body-frame point: symbols `x<stem>`, `y<stem>` (LaTeX `latex`),
        meaning "x of <meaning>" and "y of <meaning>"; a zero coordinate is exactly 0."""
        return self.coord(xy[0], f"x{stem}", latex[0], f"x of {meaning}") + sp.I * self.coord(
            xy[1], f"y{stem}", latex[1], f"y of {meaning}"
        )

    def values(self) -> dict[sp.Symbol, float]:
        return {i.symbol: i.value for i in self.info.values() if i.value is not None}


@dataclass
class PlanarModel:
    """Complex-form pose of every body: world point = origin + p * orient."""

    origin: dict[str, sp.Expr]
    orient: dict[str, sp.Expr]
    independent: list[tuple[sp.Symbol, str]]  # (variable, plain-text description)
    closures: list[Equation]
    # body -> its point at the joint that places it (on ground, or on a body placed before
    # it): a mass there loads only the bodies placed before, never the body's own terms
    pivot: dict[str, str] = field(default_factory=dict)


def body_point(sy: Symbols, mech: Mechanism, body: str, point: str) -> sp.Expr:
    return sy.planar(
        mech.body(body).point(point),
        f"_{point}_{body}",
        (
            latex_symbol(f"x^{{{tex_name(point)}}}", body),
            latex_symbol(f"y^{{{tex_name(point)}}}", body),
        ),
        f"point {point} in the frame of {body}",
    )


def guide_direction(sy: Symbols, joint: str, angle: float) -> sp.Expr:
    """exp(i angle) of a guide fixed to the ground: exact along the axes (1, i, -1, -i),
    else cos + i sin of a named constant angle (a float cosine would be rewritten by
    sympy into surds and powers that neither print nor evaluate well)."""
    quarter = angle / (math.pi / 2)
    if abs(quarter - round(quarter)) < 1e-12:
        return sp.I ** (round(quarter) % 4)
    phi = sy.get(
        f"phi_{joint}",
        latex_symbol("\\varphi", joint),
        f"direction of guide {joint} in the ground frame",
        angle,
        "rad",
    )
    return sp.cos(phi) + sp.I * sp.sin(phi)


def tex_name(name: str) -> str:
    from compiler.ir.texnames import latex_escape

    return r"\mathrm{" + latex_escape(name) + "}"


def build_model(mech: Mechanism, sy: Symbols) -> PlanarModel:
    origin: dict[str, sp.Expr] = {GROUND: sp.Integer(0)}
    orient: dict[str, sp.Expr] = {GROUND: sp.Integer(1)}
    independent: list[tuple[sp.Symbol, str]] = []
    closures: list[Equation] = []
    pivots: dict[str, str] = {}

    def world(body: str, point: str) -> sp.Expr:
        return origin[body] + body_point(sy, mech, body, point) * orient[body]

    def pivot(body: str, joint: str) -> None:
        """Body pinned to a known body at `joint`: its orientation is an independent unit
        vector if the known body is the ground."""
        j = mech.joint(joint)
        known = j.other(body)
        e = sy.get(
            f"e_{body}",
            latex_symbol(r"\mathbf{e}", body),
            f"unit vector `exp(i theta)` of the orientation of {body}",
            None,
            "",
            real=False,
        )
        if known != GROUND:
            raise PassOrderError("pivot() is for ground-pivoted bodies")
        independent.append((e, f"orientation of {body} (pivoted to ground at {joint})"))
        orient[body] = e
        pivots[body] = j.point_on(body)
        origin[body] = (
            world(known, j.point_on(known)) - body_point(sy, mech, body, j.point_on(body)) * e
        )

    for im in mech.inputs:
        pivot(im.body, im.joint)
    for d in mech.dyads:
        jl, jm, jo = mech.joint(d.joint_link), mech.joint(d.middle), mech.joint(d.joint_other)
        if d.kind == "RRR":
            # Keep the orientation of the link pivoted to ground (the paper's choice: the
            # rocker); eliminate the other one through the loop closure at the middle joint.
            keep, drop = (d.other, d.link)
            jk, jd = jo, jl
            if jo.other(d.other) != GROUND and jl.other(d.link) == GROUND:
                keep, drop, jk, jd = d.link, d.other, jl, jo
            if jk.other(keep) == GROUND:
                pivot(keep, jk.name)
            else:
                e = sy.get(
                    f"e_{keep}",
                    latex_symbol(r"\mathbf{e}", keep),
                    f"unit vector of the orientation of {keep}",
                    None,
                    "",
                    real=False,
                )
                independent.append((e, f"orientation of {keep}"))
                orient[keep] = e
                kb = jk.other(keep)
                pivots[keep] = jk.point_on(keep)
                origin[keep] = (
                    world(kb, jk.point_on(kb)) - body_point(sy, mech, keep, jk.point_on(keep)) * e
                )
            kd = jd.other(drop)
            outer_world = world(kd, jd.point_on(kd))
            middle_world = world(keep, jm.point_on(keep))
            rel = body_point(sy, mech, drop, jm.point_on(drop)) - body_point(
                sy, mech, drop, jd.point_on(drop)
            )
            e_drop = orientation_symbol(sy, drop)
            closures.append(
                Equation(
                    outer_world + rel * e_drop, middle_world, f"loop closure at joint {d.middle}"
                )
            )
            orient[drop] = (middle_world - outer_world) / rel
            pivots[drop] = jd.point_on(drop)
            origin[drop] = (
                outer_world - body_point(sy, mech, drop, jd.point_on(drop)) * orient[drop]
            )
        elif d.kind == "RPR":
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.joints.{d.middle}",
                        f"the RPR group closed at the prismatic joint {d.middle} (bodies "
                        f"{d.link}, {d.other}) is solved by the kinematics, but the "
                        "balancing model (complex form) has no RPR group yet: the "
                        "counterweight and Assur strategies take RRR and RRP groups only",
                    )
                ]
            )
        else:  # RRP: slider on a ground guide, link pinned to a known body
            u_s = guide_direction(sy, jo.name, jo.axis_angle)
            s = sy.get(
                f"s_{jo.name}",
                latex_symbol("s", jo.name),
                f"travel of the slider {d.other} along guide {jo.name}",
                None,
                "m",
            )
            independent.append((s, f"travel of slider {d.other} along {jo.name}"))
            orient[d.other] = u_s
            pivots[d.other] = jo.point_b
            p_g = world(GROUND, jo.point_a)
            origin[d.other] = p_g + (s - body_point(sy, mech, d.other, jo.point_b)) * u_s
            middle_world = world(d.other, jm.point_on(d.other))
            ko = jl.other(d.link)
            outer_world = world(ko, jl.point_on(ko))
            rel = body_point(sy, mech, d.link, jm.point_on(d.link)) - body_point(
                sy, mech, d.link, jl.point_on(d.link)
            )
            closures.append(
                Equation(
                    outer_world + rel * orientation_symbol(sy, d.link),
                    middle_world,
                    f"loop closure at joint {d.middle}",
                )
            )
            orient[d.link] = (middle_world - outer_world) / rel
            pivots[d.link] = jl.point_on(d.link)
            origin[d.link] = (
                outer_world - body_point(sy, mech, d.link, jl.point_on(d.link)) * orient[d.link]
            )
    return PlanarModel(origin, orient, independent, closures, pivots)


def orientation_symbol(sy: Symbols, body: str) -> sp.Symbol:
    return sy.get(
        f"e_{body}",
        latex_symbol(r"\mathbf{e}", body),
        f"unit vector `exp(i theta)` of the orientation of {body}",
        None,
        "",
        real=False,
    )
