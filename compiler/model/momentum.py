"""The momentum of a planar mechanism, linear in its design unknowns (a momentum regressor).

Conventions (those of compiler/ir/mechanism.py): plane x-y, angles counter-clockwise about
+z, SI units; a planar vector is a complex number x + i y; body b has pose (z_b, phi_b),
its frame origin's velocity v_b = dz_b/dt and its angular velocity w_b; a body point p
(body frame) is at z_b + e_b p in the world, e_b = exp(i phi_b). Momenta are about the
world origin O:

    L = sum m v_c                 (linear momentum, complex: L_x + i L_y)
    H = sum (m r_c x v_c + I w)   (angular momentum about O, z component H_z)

over every mass of the mechanism: each moving body, each counterweight (a mass on a body,
with its own inertia about its centre), each counter-rotation disc (its mass at its axle
on the carrier, its axial inertia at the disc's own angular velocity, compiler/kinematics/
discs.py). `a x b` is Im(conj(a) b).

Body parameters. The momentum of a rigid body is linear in its four inertial parameters
about its frame origin, pi = (m, h_x, h_y, J): mass, first moment h = m c (c its centre of
mass, body frame) and inertia about the frame origin J = I_c + m |c|^2. With E = e_b h:

    L = m v_b + i w_b E
    H = m (z_b x v_b) + z_b x (i w_b E) + E x v_b + J w_b

(the derivative of L by h_x is i w_b e_b, by h_y is -w_b e_b; of H by h_x is
z_b x (i w_b e_b) + e_b x v_b, by h_y is z_b x (-w_b e_b) + (i e_b) x v_b). A point mass m
at body point p has pi = m (1, p_x, p_y, |p|^2); a body's own inertia about its centre of
mass adds (0, 0, 0, 1) per kg m^2. A disc of axial inertia I_d spinning at w_d adds
H = I_d w_d.

Design unknowns. Each unknown is a typed term (or a tuple of terms sharing one value: the
same counterweight on every leg of a robot) contributing a column of

    L = L0 + Y_L x,   H = H0 + Y_H x

at every sample of a solved Motion (any number of samples, any velocities: momentum is
linear in the velocities, so unit input speeds span every motion). L0 and H0 are the
momenta of everything known: the mechanism with each unknown parameter taken out (a
counterweight mass, a disc's inertia or mass, a body's inertia or mass), so that x holds
the parameters' full values. Pure numpy, vectorised over samples.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from compiler.ir.mechanism import GROUND, Body, CounterRotation, Mechanism, Vec2
from compiler.kinematics.discs import disc_motion
from compiler.kinematics.motion import C, Motion, R, vec


@dataclass(frozen=True)
class CounterweightMass:
    """An unknown point mass at `position` (body frame) of `body` (its own inertia 0)."""

    body: str
    position: Vec2
    unit = "kg"


@dataclass(frozen=True)
class DiscInertia:
    """The axial inertia of the counter-rotation disc `disc` of the mechanism (its value
    in the IR is ignored): H gains I_d w_d."""

    disc: str
    unit = "kg m^2"


@dataclass(frozen=True)
class DiscMass:
    """The mass of the disc `disc`, a point mass at its axle on the carrier."""

    disc: str
    unit = "kg"


@dataclass(frozen=True)
class BodyInertia:
    """The inertia of `body` about its centre of mass (the inertia it must have)."""

    body: str
    unit = "kg m^2"


@dataclass(frozen=True)
class BodyMass:
    """The mass of `body`, at its centre of mass (its inertia about that centre known)."""

    body: str
    unit = "kg"


@dataclass(frozen=True)
class FirstMoment:
    """The first moment of `body` about its frame origin, component `axis` ("x" or "y"),
    at unchanged mass and inertia about the origin: moving its centre of mass (a
    diagnosis candidate more than a design element)."""

    body: str
    axis: str
    unit = "kg m"


Term = CounterweightMass | DiscInertia | DiscMass | BodyInertia | BodyMass | FirstMoment


@dataclass(frozen=True)
class Unknown:
    """One design unknown: a name and the terms that share its value."""

    name: str
    terms: tuple[Term, ...]

    @property
    def unit(self) -> str:
        return self.terms[0].unit


@dataclass(frozen=True)
class Regressor:
    """L = L0 + Y_L x (complex, shape (n,) and (n, k)), H = H0 + Y_H x (real)."""

    unknowns: tuple[Unknown, ...]
    L0: C
    H0: R
    Y_L: C
    Y_H: R

    def momentum(self, x: R) -> tuple[C, R]:
        """(L, H) at the unknowns' values x."""
        x = np.asarray(x, dtype=float)
        return self.L0 + self.Y_L @ x, self.H0 + self.Y_H @ x


def body_columns(motion: Motion, body: str) -> tuple[C, R]:
    """dL/dpi (n, 4) and dH/dpi (n, 4) of body `body` for pi = (m, h_x, h_y, J)."""
    bm = motion[body]
    z, v, w = bm.origin, bm.velocity, bm.omega
    e = np.exp(1j * bm.angle)
    n = np.shape(z)[0]
    dl = np.zeros((n, 4), dtype=np.complex128)
    dh = np.zeros((n, 4))
    dl[:, 0] = v
    dl[:, 1] = 1j * w * e
    dl[:, 2] = -w * e
    dh[:, 0] = _cross(z, v)
    dh[:, 1] = _cross(z, 1j * w * e) + _cross(e, v)
    dh[:, 2] = _cross(z, -w * e) + _cross(1j * e, v)
    dh[:, 3] = w
    return dl, dh


def _cross(a: C, b: C) -> R:
    return np.imag(np.conj(a) * b)


def point_params(mass: float, p: Vec2, inertia: float = 0.0) -> R:
    """pi of a mass at body point p with its own inertia about p."""
    x, y = p
    return np.array([mass, mass * x, mass * y, mass * (x * x + y * y) + inertia])


def body_params(b: Body) -> R:
    return point_params(b.mass, b.com, b.inertia)


def _term_column(mech: Mechanism, motion: Motion, t: Term) -> tuple[C, R]:
    if isinstance(t, DiscInertia):
        w = disc_motion(mech, motion)[t.disc].omega
        return np.zeros(np.shape(w), dtype=np.complex128), np.asarray(w, dtype=float)
    if isinstance(t, DiscMass):
        d = mech.counter_rotation(t.disc)
        body, pi = d.carrier, point_params(1.0, d.position)
    elif isinstance(t, CounterweightMass):
        body, pi = t.body, point_params(1.0, t.position)
    elif isinstance(t, BodyInertia):
        body, pi = t.body, np.array([0.0, 0.0, 0.0, 1.0])
    elif isinstance(t, BodyMass):
        body, pi = t.body, point_params(1.0, mech.body(t.body).com)
    else:
        body = t.body
        pi = np.array([0.0, 1.0, 0.0, 0.0] if t.axis == "x" else [0.0, 0.0, 1.0, 0.0])
    dl, dh = body_columns(motion, body)
    return dl @ pi, dh @ pi


def known_part(mech: Mechanism, unknowns: Sequence[Unknown]) -> Mechanism:
    """The mechanism with every unknown parameter taken out (set to 0): its momentum is
    L0, H0. A body whose mass is unknown keeps its inertia about its centre of mass; one
    whose first moment is unknown keeps its mass and its inertia about its frame origin."""
    terms = [t for u in unknowns for t in u.terms]
    inertia = {t.body for t in terms if isinstance(t, BodyInertia)}
    mass = {t.body for t in terms if isinstance(t, BodyMass)}
    moments = {(t.body, t.axis) for t in terms if isinstance(t, FirstMoment)}
    d_inertia = {t.disc for t in terms if isinstance(t, DiscInertia)}
    d_mass = {t.disc for t in terms if isinstance(t, DiscMass)}
    bodies = tuple(
        replace(
            b,
            inertia=0.0 if b.name in inertia else b.inertia,
            mass=0.0 if b.name in mass else b.mass,
        )
        for b in mech.bodies
    )
    bodies = tuple(_without_moment(b, {a for n, a in moments if n == b.name}) for b in bodies)
    discs = tuple(
        replace(
            d,
            inertia=0.0 if d.name in d_inertia else d.inertia,
            mass=0.0 if d.name in d_mass else d.mass,
        )
        for d in mech.counter_rotations
    )
    return replace(mech, bodies=bodies, counter_rotations=discs)


def _without_moment(b: Body, axes: set[str]) -> Body:
    """`b` with the first moment components `axes` taken out, at the same mass and
    inertia about the frame origin."""
    if not axes:
        return b
    j = b.inertia + b.mass * (b.com[0] ** 2 + b.com[1] ** 2)
    com = (0.0 if "x" in axes else b.com[0], 0.0 if "y" in axes else b.com[1])
    return replace(b, com=com, inertia=j - b.mass * (com[0] ** 2 + com[1] ** 2))


def momentum(mech: Mechanism, motion: Motion) -> tuple[C, R]:
    """(L, H) of the whole mechanism at every sample of `motion`: every moving body, its
    counterweights and the counter-rotation discs."""
    n = motion.samples
    lin = np.zeros(n, dtype=np.complex128)
    ang = np.zeros(n)
    for b in mech.moving_bodies:
        pi = body_params(b)
        for cw in b.counterweights:
            pi = pi + point_params(cw.mass, cw.position, cw.inertia)
        dl, dh = body_columns(motion, b.name)
        lin += dl @ pi
        ang += dh @ pi
    spins = disc_motion(mech, motion) if mech.counter_rotations else {}
    for d in mech.counter_rotations:
        dl, dh = body_columns(motion, d.carrier)
        pi = point_params(d.mass, d.position)
        lin += dl @ pi
        ang += dh @ pi + d.inertia * spins[d.name].omega
    return lin, ang


def regressor(mech: Mechanism, motion: Motion, unknowns: Sequence[Unknown | Term]) -> Regressor:
    """L0, H0 (the known part) and one column of Y_L, Y_H per unknown, at every sample.
    A bare term is an unknown of its own (named after its position in `unknowns`)."""
    us = tuple(
        u if isinstance(u, Unknown) else Unknown(f"x{k}", (u,)) for k, u in enumerate(unknowns)
    )
    L0, H0 = momentum(known_part(mech, us), motion)
    n, k = motion.samples, len(us)
    Y_L = np.zeros((n, k), dtype=np.complex128)
    Y_H = np.zeros((n, k))
    for j, u in enumerate(us):
        for t in u.terms:
            dl, dh = _term_column(mech, motion, t)
            Y_L[:, j] += dl
            Y_H[:, j] += dh
    return Regressor(us, L0, H0, Y_L, Y_H)


def current_values(mech: Mechanism, unknowns: Sequence[Unknown]) -> R:
    """The value each unknown has in `mech` (a counterweight not yet placed: 0; the first
    term's value for an unknown shared by several): L0 + Y x of these is `momentum(mech)`
    when the shared terms agree."""
    out = []
    for u in unknowns:
        t = u.terms[0]
        if isinstance(t, DiscInertia):
            out.append(mech.counter_rotation(t.disc).inertia)
        elif isinstance(t, DiscMass):
            out.append(mech.counter_rotation(t.disc).mass)
        elif isinstance(t, BodyInertia):
            out.append(mech.body(t.body).inertia)
        elif isinstance(t, BodyMass):
            out.append(mech.body(t.body).mass)
        elif isinstance(t, FirstMoment):
            b = mech.body(t.body)
            out.append(b.mass * (b.com[0] if t.axis == "x" else b.com[1]))
        else:
            out.append(0.0)
    return np.array(out, dtype=float)


def gross_scale(mech: Mechanism, motion: Motion) -> tuple[float, float]:
    """(S_L, S_H): the largest over the samples of sum m |v_c| and of
    sum (m |r_c| |v_c| + I |w|) over the masses of `mech`; positive for any moving
    mechanism, the size against which a momentum is small (round-off) or not."""
    sl = np.zeros(motion.samples)
    sh = np.zeros(motion.samples)
    for b in mech.moving_bodies:
        items = [(b.mass, b.com, b.inertia)] + [
            (c.mass, c.position, c.inertia) for c in b.counterweights
        ]
        for m, p, inertia in items:
            r, v, _ = motion[b.name].point(vec(p))
            sl += m * np.abs(v)
            sh += m * np.abs(r) * np.abs(v) + inertia * np.abs(motion[b.name].omega)
    return float(np.max(sl)), float(np.max(sh))


def gross_momentum(mech: Mechanism, motion: Motion) -> tuple[float, float]:
    """Max over the samples of sum |m v| and of sum (|m r x v| + |I w|), every mass of
    every moving body (counterweights included), r about the world origin: the scale of the
    verifier's differences between Drake's momentum and this model's (`gross_scale`, the
    synthesis' scale, bounds |r x v| by |r| |v|)."""
    n = motion.theta.shape[0]
    lin = np.zeros(n)
    ang = np.zeros(n)
    for b in mech.moving_bodies:
        bm = motion[b.name]
        items = [(b.com, b.mass, b.inertia)]
        items += [(c.position, c.mass, c.inertia) for c in b.counterweights]
        for p, m, inertia in items:
            r, v, _ = bm.point(complex(p[0], p[1]))
            lin += m * np.abs(v)
            ang += m * np.abs(np.imag(np.conj(r) * v)) + inertia * np.abs(bm.omega)
    return float(np.max(lin)), float(np.max(ang))


def fold_disc_masses(mech: Mechanism) -> Mechanism:
    """The mechanism with each disc's mass folded into its (moving) carrier as a point
    mass at the axle, and the discs massless: the same mass moment and, with the disc's
    spin counted by its axial inertia, the same angular momentum."""
    extra: dict[str, list[CounterRotation]] = {}
    for d in mech.counter_rotations:
        if d.mass > 0 and d.carrier != GROUND:
            extra.setdefault(d.carrier, []).append(d)
    if not extra:
        return mech
    bodies: list[Body] = []
    for b in mech.bodies:
        ds = extra.get(b.name)
        if not ds:
            bodies.append(b)
            continue
        m = b.mass + sum(d.mass for d in ds)
        cx = (b.mass * b.com[0] + sum(d.mass * d.position[0] for d in ds)) / m
        cy = (b.mass * b.com[1] + sum(d.mass * d.position[1] for d in ds)) / m
        inertia = b.inertia + b.mass * ((b.com[0] - cx) ** 2 + (b.com[1] - cy) ** 2)
        inertia += sum(d.mass * ((d.position[0] - cx) ** 2 + (d.position[1] - cy) ** 2) for d in ds)
        bodies.append(replace(b, mass=m, com=(cx, cy), inertia=inertia))
    discs = tuple(
        replace(d, mass=0.0) if d.carrier != GROUND else d for d in mech.counter_rotations
    )
    return replace(mech, bodies=tuple(bodies), counter_rotations=discs)
