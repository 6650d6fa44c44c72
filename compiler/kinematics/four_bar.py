"""The base four-bar of the Assur-group strategies as the paper names it, located in a
decomposed IR: crank 1 (O-A), coupler 2 (A-B), rocker 3 (C-B), their joints and the
geometry the group's conditions use (the coupler as a physical pendulum, eq. 28). The
passes that insert the group (compiler/passes/assur_geometry.py), its moment model
(compiler/symbolic/group_moment.py) and the free-angle study read it from here."""

from __future__ import annotations

from dataclasses import dataclass

from compiler.errors import DesignError
from compiler.ir.mechanism import GROUND, Mechanism


def as_complex(p: tuple[float, float]) -> complex:
    return complex(p[0], p[1])


@dataclass(frozen=True)
class FourBar:
    """The base four-bar as the paper names it: crank 1 (O-A), coupler 2 (A-B), rocker 3
    (C-B), located in the IR."""

    crank: str
    coupler: str
    rocker: str
    joint_o: str
    joint_a: str
    joint_b: str
    joint_c: str
    c_world: complex  # C in the ground frame
    p_c: complex  # C in the rocker frame
    u_cb: complex  # unit C->B in the rocker frame
    u_base: complex  # unit O->C in the ground frame
    l2: float
    r2: float
    l3: float


def four_bar(mech: Mechanism, rocker: str) -> FourBar:
    if len(mech.dyads) != 1 or mech.dyads[0].kind != "RRR":
        raise DesignError(
            [
                mech.diagnostic(
                    "balance.strategy",
                    "the assur-* strategies balance an in-line four-bar: expected "
                    "one crank and one RRR loop (crank, coupler, rocker)",
                )
            ]
        )
    d = mech.dyads[0]
    jo = mech.joint(d.joint_other)
    if d.other != rocker or jo.other(rocker) != GROUND:
        raise DesignError(
            [
                mech.diagnostic(
                    "balance.group.attach_to",
                    f"must name the rocker of the four-bar ({d.other}), got {rocker}",
                )
            ]
        )
    coupler = mech.body(d.link)
    rk = mech.body(rocker)
    ground = mech.body(GROUND)
    a = as_complex(coupler.point(mech.joint(d.joint_link).point_on(d.link)))
    b = as_complex(coupler.point(mech.joint(d.middle).point_on(d.link)))
    l2 = abs(b - a)
    r2_vec = (as_complex(coupler.com) - a) * (b - a).conjugate() / l2
    if abs(r2_vec.imag) > 1e-12 * l2:
        raise DesignError(
            [
                mech.diagnostic(
                    f"mechanism.bodies.{d.link}.com",
                    "the coupler's centre of mass must lie on the "
                    "line A-B for the physical-pendulum condition (eq. 28)",
                )
            ]
        )
    p_c = as_complex(rk.point(jo.point_on(rocker)))
    p_b = as_complex(rk.point(mech.joint(d.middle).point_on(rocker)))
    inp = mech.joint(mech.input.joint)
    o = as_complex(ground.point(inp.point_on(GROUND)))
    c = as_complex(ground.point(jo.point_on(GROUND)))
    if abs(c - o) == 0:
        raise DesignError([mech.diagnostic("mechanism.bodies.ground", "O and C coincide")])
    return FourBar(
        crank=mech.input.body,
        coupler=d.link,
        rocker=rocker,
        joint_o=inp.name,
        joint_a=d.joint_link,
        joint_b=d.middle,
        joint_c=jo.name,
        c_world=c,
        p_c=p_c,
        u_cb=(p_b - p_c) / abs(p_b - p_c),
        u_base=(c - o) / abs(c - o),
        l2=l2,
        r2=r2_vec.real,
        l3=abs(p_b - p_c),
    )
