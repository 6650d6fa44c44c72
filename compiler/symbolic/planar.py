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
from compiler.ir.mechanism import GROUND, Dyad, Joint, Mechanism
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
    """Every body's origin and orientation in complex form: the inputs pivoted to ground,
    then each dyad in solving order (its loop closure kept as an equation)."""
    b = _ModelBuilder(mech, sy)
    for im in mech.inputs:
        b.pivot(im.body, im.joint)
    for d in mech.dyads:
        if d.kind == "RRR":
            b.rrr(d)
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
        else:
            b.rrp(d)
    return PlanarModel(b.origin, b.orient, b.independent, b.closures, b.pivots)


@dataclass
class _ModelBuilder:
    """The model as `build_model` fills it, body by body."""

    mech: Mechanism
    sy: Symbols
    origin: dict[str, sp.Expr] = field(default_factory=lambda: {GROUND: sp.Integer(0)})
    orient: dict[str, sp.Expr] = field(default_factory=lambda: {GROUND: sp.Integer(1)})
    independent: list[tuple[sp.Symbol, str]] = field(default_factory=list)
    closures: list[Equation] = field(default_factory=list)
    pivots: dict[str, str] = field(default_factory=dict)

    def point(self, body: str, point: str) -> sp.Expr:
        return body_point(self.sy, self.mech, body, point)

    def world(self, body: str, point: str) -> sp.Expr:
        return self.origin[body] + self.point(body, point) * self.orient[body]

    def pivot(self, body: str, joint: str) -> None:
        """Body pinned to a known body at `joint`: its orientation is an independent unit
        vector if the known body is the ground."""
        j = self.mech.joint(joint)
        known = j.other(body)
        e = self.sy.get(
            f"e_{body}",
            latex_symbol(r"\mathbf{e}", body),
            f"unit vector `exp(i theta)` of the orientation of {body}",
            None,
            "",
            real=False,
        )
        if known != GROUND:
            raise PassOrderError("pivot() is for ground-pivoted bodies")
        self.independent.append((e, f"orientation of {body} (pivoted to ground at {joint})"))
        self.orient[body] = e
        self.pivots[body] = j.point_on(body)
        self.origin[body] = (
            self.world(known, j.point_on(known)) - self.point(body, j.point_on(body)) * e
        )

    def _free(self, keep: str, jk: Joint) -> None:
        """A kept body pinned to a moving known body: its orientation independent."""
        e = self.sy.get(
            f"e_{keep}",
            latex_symbol(r"\mathbf{e}", keep),
            f"unit vector of the orientation of {keep}",
            None,
            "",
            real=False,
        )
        self.independent.append((e, f"orientation of {keep}"))
        self.orient[keep] = e
        kb = jk.other(keep)
        self.pivots[keep] = jk.point_on(keep)
        self.origin[keep] = (
            self.world(kb, jk.point_on(kb)) - self.point(keep, jk.point_on(keep)) * e
        )

    def _close(
        self, body: str, outer: Joint, middle: Joint, outer_world: sp.Expr, middle_world: sp.Expr
    ) -> None:
        """`body` pinned at `outer` (at `outer_world`) to a known body, its orientation
        eliminated through the loop closure at `middle` (kept as an equation)."""
        rel = self.point(body, middle.point_on(body)) - self.point(body, outer.point_on(body))
        self.closures.append(
            Equation(
                outer_world + rel * orientation_symbol(self.sy, body),
                middle_world,
                f"loop closure at joint {middle.name}",
            )
        )
        self.orient[body] = (middle_world - outer_world) / rel
        self.pivots[body] = outer.point_on(body)
        self.origin[body] = outer_world - self.point(body, outer.point_on(body)) * self.orient[body]

    def rrr(self, d: Dyad) -> None:
        """Keep the orientation of the link pivoted to ground (the paper's choice: the
        rocker); eliminate the other one through the loop closure at the middle joint."""
        mech = self.mech
        jl, jm, jo = mech.joint(d.joint_link), mech.joint(d.middle), mech.joint(d.joint_other)
        keep, drop = (d.other, d.link)
        jk, jd = jo, jl
        if jo.other(d.other) != GROUND and jl.other(d.link) == GROUND:
            keep, drop, jk, jd = d.link, d.other, jl, jo
        if jk.other(keep) == GROUND:
            self.pivot(keep, jk.name)
        else:
            self._free(keep, jk)
        kd = jd.other(drop)
        outer_world = self.world(kd, jd.point_on(kd))
        self._close(drop, jd, jm, outer_world, self.world(keep, jm.point_on(keep)))

    def rrp(self, d: Dyad) -> None:
        """A slider on a ground guide (its travel independent), the link pinned to a known
        body and closed at the middle joint."""
        mech, sy = self.mech, self.sy
        jl, jm, jo = mech.joint(d.joint_link), mech.joint(d.middle), mech.joint(d.joint_other)
        u_s = guide_direction(sy, jo.name, jo.axis_angle)
        s = sy.get(
            f"s_{jo.name}",
            latex_symbol("s", jo.name),
            f"travel of the slider {d.other} along guide {jo.name}",
            None,
            "m",
        )
        self.independent.append((s, f"travel of slider {d.other} along {jo.name}"))
        self.orient[d.other] = u_s
        self.pivots[d.other] = jo.point_b
        p_g = self.world(GROUND, jo.point_a)
        self.origin[d.other] = p_g + (s - self.point(d.other, jo.point_b)) * u_s
        middle_world = self.world(d.other, jm.point_on(d.other))
        ko = jl.other(d.link)
        self._close(d.link, jl, jm, self.world(ko, jl.point_on(ko)), middle_world)


def orientation_symbol(sy: Symbols, body: str) -> sp.Symbol:
    return sy.get(
        f"e_{body}",
        latex_symbol(r"\mathbf{e}", body),
        f"unit vector `exp(i theta)` of the orientation of {body}",
        None,
        "",
        real=False,
    )
