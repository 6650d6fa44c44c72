"""Linear and angular momentum of a planar mechanism, built from the IR (complex form).

Angular momentum about the world origin, H = sum m Im(conj(z) dz/dt) + I omega over every
mass of the design (link centres of mass, counterweights, counter-rotation discs), in
terms of the body orientations e_b = exp(i theta_b) and angular velocities omega_b, with
the design's numbers and unknowns as symbols. The positions are written so that the loop
closures are used exactly, without square roots:

- the bodies carried by a revolute joint from ground (the input link, the link of each
  Assur group that the planar model keeps) form a tree; a point p of a tree body is at
  z_J + (p - p_J) e_b, where J is its joint towards ground;
- the other link of an RRR group (the coupler: both its joints on moving bodies) is
  *split*: a point of it is the affine combination (1 - lambda) z_1 + lambda z_2 of its
  two joints, each taken on the body on the far side (so the closure holds by
  construction). For lambda real (the point on the line of the joints) the identity
  m Im(conj(z) z') = m (1 - lambda) h_1 + m lambda h_2 - m lambda (1 - lambda) l^2 omega,
  h_k = Im(conj(z_k) z_k'), is exact (checked symbolically by `split_identity_residual`);
  the split link's own omega stays a symbol of its own;
- a slider on a ground guide is *lumped* at its pin on the link of its group: it
  translates, so a point of it at its pin moves exactly as that pin.

H is then linear in the angular velocities: H = sum_k C_k omega_k. For a force-balanced
mechanism every C_k is a constant (the parts that depend on the configuration carry the
mass moment of a subtree about its joint, which the counterweights cancel); a disc adds
its axial inertia times its own angular velocity, carrier omega + ratio * (drive's
relative angular velocity).

Linear momentum: the complex mass moment of `compiler.symbolic.planar`, differentiated in
time (d e_b/dt = i omega_b e_b, d s/dt = sdot).
"""

from __future__ import annotations

import cmath
import random
from collections.abc import Mapping
from dataclasses import dataclass, field

import sympy as sp

from compiler.errors import DesignError
from compiler.ir.mechanism import GROUND, Body, CounterRotation, Counterweight, Mechanism
from compiler.ir.texnames import latex_symbol
from compiler.model.momentum import BodyInertia, BodyMass, DiscInertia, DiscMass, Term
from compiler.symbolic.planar import (
    PlanarModel,
    Symbols,
    body_point,
    guide_direction,
    orientation_symbol,
)


@dataclass(frozen=True)
class Tree:
    """How each moving body's motion is written (see the module docstring)."""

    parent: dict[str, tuple[str, str]]  # tree body -> (body towards ground, joint)
    split: dict[str, tuple[str, str]]  # split link -> (outer joint, middle joint)
    lumped: dict[str, tuple[str, str, str]]  # slider -> (link it is pinned to, pin, guide)


def structure(mech: Mechanism) -> Tree:
    parent: dict[str, tuple[str, str]] = {}
    split: dict[str, tuple[str, str]] = {}
    lumped: dict[str, tuple[str, str, str]] = {}
    for im in mech.inputs:
        parent[im.body] = (GROUND, im.joint)
    for d in mech.dyads:
        jl, jo = mech.joint(d.joint_link), mech.joint(d.joint_other)
        if d.kind == "RRR":
            keep, drop, jk, jd = d.other, d.link, jo, jl
            if jo.other(d.other) != GROUND and jl.other(d.link) == GROUND:
                keep, drop, jk, jd = d.link, d.other, jl, jo
            parent[keep] = (jk.other(keep), jk.name)
            split[drop] = (jd.name, d.middle)
        else:
            parent[d.link] = (jl.other(d.link), jl.name)
            lumped[d.other] = (d.link, d.middle, d.joint_other)
    for b, (p, _) in parent.items():
        if p != GROUND and p not in parent:
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.bodies.{b}",
                        f"the angular momentum of {b} is not supported: it hangs from {p}, "
                        "which is not carried by a chain of revolute joints from ground",
                    )
                ]
            )
    for b, (j1, _) in split.items():
        k1 = mech.joint(j1).other(b)
        if k1 != GROUND and k1 not in parent:
            raise DesignError(
                [
                    mech.diagnostic(
                        f"mechanism.bodies.{b}",
                        f"the angular momentum of {b} is not supported: its joint {j1} is on "
                        f"{k1}, which is not carried by revolute joints from ground",
                    )
                ]
            )
    return Tree(parent, split, lumped)


def omega_symbol(sy: Symbols, body: str) -> sp.Symbol:
    return sy.get(
        f"omega_{body}",
        latex_symbol(r"\omega", body),
        f"angular velocity of {body}",
        None,
        "rad/s",
    )


def _conj(expr: sp.Expr, evars: list[sp.Symbol]) -> sp.Expr:
    """Complex conjugate of a Laurent polynomial in unit vectors e (conj e = 1/e) with
    real symbols and i."""
    rep: dict[sp.Basic, sp.Basic] = {e: 1 / e for e in evars}
    rep[sp.I] = -sp.I
    return expr.xreplace(rep)


def im_conj_mul(z: sp.Expr, zd: sp.Expr, evars: list[sp.Symbol]) -> sp.Expr:
    """Im(conj(z) zd), expanded."""
    w = sp.expand(_conj(z, evars) * zd)
    # a sum of monomials: Im term by term (sympy's Add collects the like terms)
    half = sp.I / 2
    return sp.Add(
        *(t * -half for t in sp.Add.make_args(w)),
        *(_conj(t, evars) * half for t in sp.Add.make_args(w)),
    )


def split_identity_residual() -> sp.Expr:
    """The split-link identity with generic symbols (0 when it holds): z = A + lambda (B -
    A) with B - A = l e rigid (e = exp(i theta), conj e = 1/e), lambda real."""
    ax, ay, vx, vy, lam, ln, w = sp.symbols("ax ay vx vy lam l w", real=True)
    e = sp.Symbol("e")
    a, va = ax + sp.I * ay, vx + sp.I * vy
    b, vb = a + ln * e, va + sp.I * w * ln * e
    z, zd = a + lam * (b - a), va + lam * (vb - va)
    lhs = im_conj_mul(z, zd, [e])
    rhs = (1 - lam) * im_conj_mul(a, va, [e]) + lam * im_conj_mul(b, vb, [e])
    return sp.expand(lhs - rhs + lam * (1 - lam) * ln**2 * w)


@dataclass
class MassItem:
    """A mass of the design: `mass` at `position` (frame of `body`), own inertia about its
    centre `inertia`, turning at `spin` (an expression in the omegas)."""

    label: str
    body: str
    position: sp.Expr
    mass: sp.Expr
    inertia: sp.Expr
    spin: sp.Expr


@dataclass
class AngularMomentum:
    tree: Tree
    omegas: dict[str, sp.Symbol]  # body with an angular velocity of its own -> symbol
    evars: list[sp.Symbol]
    total: sp.Expr  # H about the world origin
    coefficients: dict[str, sp.Expr]  # body -> constant part of C_k
    varying: dict[str, sp.Expr]  # body -> configuration-dependent part of C_k
    disc_spin: dict[str, sp.Expr] = field(default_factory=dict)  # disc -> omega expression


class _Builder:
    def __init__(self, mech: Mechanism, sy: Symbols, tree: Tree):
        self.mech, self.sy, self.tree = mech, sy, tree
        self.omegas = {b: omega_symbol(sy, b) for b in (*tree.parent, *tree.split)}
        self.evars = [orientation_symbol(sy, b) for b in tree.parent]

    def omega(self, body: str) -> sp.Expr:
        """Absolute angular velocity of a body (ground and sliders on ground guides: 0)."""
        return self.omegas.get(body, sp.Integer(0))

    def tree_point(self, body: str, p: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
        """World position and velocity of point p (frame of tree body or ground)."""
        if body == GROUND:
            return p, sp.Integer(0)
        up, jn = self.tree.parent[body]
        j = self.mech.joint(jn)
        zp, vp = self.tree_point(up, body_point(self.sy, self.mech, up, j.point_on(up)))
        q = p - body_point(self.sy, self.mech, body, j.point_on(body))
        e = orientation_symbol(self.sy, body)
        return zp + q * e, vp + sp.I * self.omegas[body] * q * e

    def joint_world(self, joint: str, on: str) -> tuple[sp.Expr, sp.Expr]:
        return self.tree_point(
            on, body_point(self.sy, self.mech, on, self.mech.joint(joint).point_on(on))
        )

    def item_momentum(self, it: MassItem) -> sp.Expr:
        """m Im(conj z z') + I spin of one mass item."""
        own = it.inertia * it.spin
        if it.body == GROUND:
            return own
        if it.body in self.tree.split:
            j1, j2 = self.tree.split[it.body]
            p1 = body_point(self.sy, self.mech, it.body, self.mech.joint(j1).point_on(it.body))
            p2 = body_point(self.sy, self.mech, it.body, self.mech.joint(j2).point_on(it.body))
            d = p2 - p1
            dc = _conj(d, [])
            l2 = sp.expand(d * dc)
            lam = sp.expand((it.position - p1) * dc + _conj(it.position - p1, []) * d) / (2 * l2)
            k1 = self.mech.joint(j1).other(it.body)
            k2 = self.mech.joint(j2).other(it.body)
            h1 = im_conj_mul(*self.joint_world(j1, k1), self.evars)
            h2 = im_conj_mul(*self.joint_world(j2, k2), self.evars)
            w = self.omegas[it.body]
            return it.mass * ((1 - lam) * h1 + lam * h2 - lam * (1 - lam) * l2 * w) + own
        if it.body in self.tree.lumped:
            link, jn, jg = self.tree.lumped[it.body]
            z, zd = self.joint_world(jn, link)
            # the slider translates: its point p moves as its pin plus a constant offset
            pin = body_point(self.sy, self.mech, it.body, self.mech.joint(jn).point_on(it.body))
            u = guide_direction(self.sy, jg, self.mech.joint(jg).axis_angle)
            off = (it.position - pin) * u
            return it.mass * im_conj_mul(z + off, zd, self.evars) + own
        z, zd = self.tree_point(it.body, it.position)
        return it.mass * im_conj_mul(z, zd, self.evars) + own

    def drive_rate(self, d: CounterRotation) -> sp.Expr:
        if d.drive_joint is not None:
            j = self.mech.joint(d.drive_joint)
            return self.omega(j.body_b) - self.omega(j.body_a)
        assert d.drive_disc is not None
        drv = self.mech.counter_rotation(d.drive_disc)
        return drv.ratio * self.drive_rate(drv)

    def disc_spin(self, d: CounterRotation, ratio: sp.Expr) -> sp.Expr:
        return self.omega(d.carrier) + ratio * self.drive_rate(d)


def mass_items(
    mech: Mechanism,
    sy: Symbols,
    builder: _Builder,
    unknowns: Mapping[Term, sp.Expr],
) -> list[MassItem]:
    """Every mass of the design as a symbolic item (numbers as symbols with values; a
    parameter named in `unknowns` is that expression instead): each moving body followed
    by its counterweights, then the discs."""
    kinds = BodyMass | BodyInertia | DiscMass | DiscInertia
    bad = [t for t in unknowns if not isinstance(t, kinds)]
    if bad:
        raise ValueError(f"not a parameter of the planar symbolic model: {bad[0]!r}")
    items: list[MassItem] = []
    for b in mech.moving_bodies:
        spin = builder.omega(b.name)
        items.append(_body_item(sy, b, spin, unknowns))
        items.extend(_counterweight_item(sy, b.name, c, spin) for c in b.counterweights)
    for d in mech.counter_rotations:
        items.append(_disc_item(sy, builder, d, unknowns))
    return items


def _body_item(sy: Symbols, b: Body, spin: sp.Expr, unknowns: Mapping[Term, sp.Expr]) -> MassItem:
    """A moving body; its mass and inertia are the unknowns' expressions where given."""
    n = b.name
    return MassItem(
        n,
        n,
        sy.planar(
            b.com,
            f"S_{n}",
            (latex_symbol("x^{S}", n), latex_symbol("y^{S}", n)),
            f"the centre of mass of {n} (body frame)",
        ),
        unknowns.get(BodyMass(n))
        or sy.get(f"m_{n}", latex_symbol("m", n), f"mass of {n}", b.mass, "kg"),
        unknowns.get(BodyInertia(n))
        or sy.get(
            f"I_{n}",
            latex_symbol("I", n),
            f"inertia of {n} about its centre of mass",
            b.inertia,
            "kg m^2",
        ),
        spin,
    )


def _counterweight_item(sy: Symbols, n: str, c: Counterweight, spin: sp.Expr) -> MassItem:
    return MassItem(
        c.name,
        n,
        sy.planar(
            c.position,
            f"cw_{n}",
            (latex_symbol("x^{cw}", n), latex_symbol("y^{cw}", n)),
            f"the counterweight on {n}",
        ),
        sy.get(
            f"mcw_{n}",
            latex_symbol("m^{cw}", n),
            f"mass of the counterweight on {n}",
            c.mass,
            "kg",
        ),
        sy.get(
            f"Icw_{n}",
            latex_symbol("I^{cw}", n),
            f"inertia of the counterweight on {n} about its centre",
            c.inertia,
            "kg m^2",
        ),
        spin,
    )


def _disc_item(
    sy: Symbols, builder: _Builder, d: CounterRotation, unknowns: Mapping[Term, sp.Expr]
) -> MassItem:
    """A disc on its carrier, spinning at the carrier's rate plus ratio x its drive's; its
    mass and axial inertia are the unknowns' expressions where given."""
    ratio = sy.get(
        f"rho_{d.name}",
        latex_symbol(r"\rho", d.name),
        f"gear ratio of disc {d.name}",
        d.ratio,
        "",
    )
    return MassItem(
        d.name,
        d.carrier,
        sy.planar(
            d.position,
            f"D_{d.name}",
            (latex_symbol("x^{D}", d.name), latex_symbol("y^{D}", d.name)),
            f"the axle of disc {d.name} (carrier frame)",
        ),
        unknowns.get(DiscMass(d.name))
        or sy.get(f"m_{d.name}", latex_symbol("m", d.name), f"mass of disc {d.name}", d.mass, "kg"),
        unknowns.get(DiscInertia(d.name))
        or sy.get(
            f"I_{d.name}",
            latex_symbol("I", d.name),
            f"axial inertia of disc {d.name}",
            d.inertia,
            "kg m^2",
        ),
        builder.disc_spin(d, ratio),
    )


def angular_momentum(
    mech: Mechanism, sy: Symbols, unknowns: Mapping[Term, sp.Expr] | None = None
) -> AngularMomentum:
    """H about the world origin of the design `mech` (bodies, counterweights, discs);
    `unknowns` replaces parameters by expressions (e.g. unknown symbols), in the momentum
    model's vocabulary (compiler/model/momentum.py): BodyMass, BodyInertia, DiscMass,
    DiscInertia."""
    tree = structure(mech)
    bld = _Builder(mech, sy, tree)
    items = mass_items(mech, sy, bld, unknowns or {})
    total = sp.expand(sp.Add(*(bld.item_momentum(it) for it in items)))
    coefficients: dict[str, sp.Expr] = {}
    varying: dict[str, sp.Expr] = {}
    # the expanded total is a sum of monomials, each linear in exactly one omega
    which = {w: b for b, w in bld.omegas.items()}
    const_terms: dict[str, list[sp.Expr]] = {b: [] for b in bld.omegas}
    vary_terms: dict[str, list[sp.Expr]] = {b: [] for b in bld.omegas}
    evars = set(bld.evars)
    for t in sp.Add.make_args(total):
        if t == 0:
            continue
        ws = [w for w in t.free_symbols if w in which]
        if len(ws) != 1 or t.as_powers_dict().get(ws[0]) != 1:
            raise AssertionError("angular momentum is not linear in the angular velocities")
        c = t.xreplace({ws[0]: sp.Integer(1)})
        b = which[ws[0]]
        (vary_terms if c.free_symbols & evars else const_terms)[b].append(c)
    for b in bld.omegas:
        coefficients[b] = sp.Add(*const_terms[b])
        varying[b] = sp.Add(*vary_terms[b])
    spins = {
        it.label: it.spin for it in items if it.label in {d.name for d in mech.counter_rotations}
    }
    return AngularMomentum(tree, bld.omegas, bld.evars, total, coefficients, varying, spins)


def largest_varying(
    am: AngularMomentum, values: dict[sp.Symbol, sp.Expr], samples: int = 3, seed: int = 1
) -> dict[str, float]:
    """Per body: the largest |configuration-dependent part of C_k| at a few random
    orientations (0 for a force-balanced mechanism, to round-off)."""
    rng = random.Random(seed)
    out: dict[str, float] = {}
    for b, v in am.varying.items():
        if v == 0:
            out[b] = 0.0
            continue
        num = v.xreplace(values)
        worst = 0.0
        for _ in range(samples):
            rep = {
                e: sp.Float(1) * complex(cmath.exp(1j * rng.uniform(0, 6.283))) for e in am.evars
            }
            worst = max(worst, abs(complex(num.xreplace(rep))))
        out[b] = worst
    return out


def mass_moment(mech: Mechanism, sy: Symbols, model: PlanarModel) -> sp.Expr:
    """Total complex mass moment M r_G of bodies, counterweights and disc masses, in the
    independent quantities of the planar model."""
    terms = []
    for b in mech.moving_bodies:
        n = b.name
        com = sy.planar(
            b.com,
            f"S_{n}",
            (latex_symbol("x^{S}", n), latex_symbol("y^{S}", n)),
            f"the centre of mass of {n} (body frame)",
        )
        m = sy.get(f"m_{n}", latex_symbol("m", n), f"mass of {n}", b.mass, "kg")
        terms.append(m * (model.origin[n] + com * model.orient[n]))
        for c in b.counterweights:
            mc = sy.get(
                f"mcw_{n}",
                latex_symbol("m^{cw}", n),
                f"mass of the counterweight on {n}",
                c.mass,
                "kg",
            )
            pos = sy.planar(
                c.position,
                f"cw_{n}",
                (latex_symbol("x^{cw}", n), latex_symbol("y^{cw}", n)),
                f"the counterweight on {n}",
            )
            terms.append(mc * (model.origin[n] + pos * model.orient[n]))
    for d in mech.counter_rotations:
        if d.carrier == GROUND or d.mass == 0:
            continue
        md = sy.get(
            f"m_{d.name}", latex_symbol("m", d.name), f"mass of disc {d.name}", d.mass, "kg"
        )
        pos = sy.planar(
            d.position,
            f"D_{d.name}",
            (latex_symbol("x^{D}", d.name), latex_symbol("y^{D}", d.name)),
            f"the axle of disc {d.name} (carrier frame)",
        )
        terms.append(md * (model.origin[d.carrier] + pos * model.orient[d.carrier]))
    return sp.expand(sp.Add(*terms))


def linear_momentum(mech: Mechanism, sy: Symbols, model: PlanarModel) -> sp.Expr:
    """L = d(M r_G)/dt in the independent quantities and their rates: omega_b for a link
    pivoted to ground (d e_b/dt = i omega_b e_b), sdot_j for a slider travel s_j."""
    total = mass_moment(mech, sy, model)
    out = sp.Integer(0)
    for v, _ in model.independent:
        name = str(v)
        if name.startswith("e_"):
            rate = sp.I * omega_symbol(sy, name[2:]) * v
        else:
            rate = sy.get(
                f"sdot_{name[2:]}",
                latex_symbol(r"\dot{s}", name[2:]),
                f"rate of {name}",
                None,
                "m/s",
            )
        out += sp.diff(total, v) * rate
    return sp.expand(out)
