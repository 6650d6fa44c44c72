"""The momentum regressor (compiler/model/momentum.py) against an independent computation:
positions from the kinematics, velocities by central finite differences of positions and
angles, momenta summed directly (sum m v_c, sum m r_c x v_c + I w)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from compiler.ir.mechanism import CounterRotation, Counterweight, Mechanism
from compiler.kinematics.discs import disc_motion
from compiler.kinematics.engine import solve
from compiler.model.momentum import (
    BodyInertia,
    BodyMass,
    CounterweightMass,
    DiscInertia,
    DiscMass,
    FirstMoment,
    Unknown,
    current_values,
    momentum,
    regressor,
)
from compiler.passes.topology import decompose
from compiler.spec.loader import load_spec

H = 1e-6


def _mech(path: str) -> Mechanism:
    spec = load_spec(path)
    return decompose(spec.mechanism)  # type: ignore[union-attr]


def _fourbar() -> Mechanism:
    """The shipped four-bar with centres of mass off the lines of the joints, a
    counterweight and two discs (one on a moving carrier, one driven by the other)."""
    m = _mech("specs/fourbar_counter_rotation.yaml")
    bodies = []
    for b in m.bodies:
        if b.name == "coupler":
            b = replace(b, com=(0.13, 0.021))
        if b.name == "rocker":
            b = replace(
                b,
                com=(0.1, -0.03),
                counterweights=(Counterweight("rocker__cw", "rocker", (-0.07, 0.02), 0.6, 1e-4),),
            )
        bodies.append(b)
    discs = (
        CounterRotation("d1", "coupler", (0.0, 0.0), -1.0, 0.004, 0.3, drive_joint="A"),
        CounterRotation("d2", "ground", (0.3, 0.0), 2.0, 0.002, 0.5, drive_disc="d1"),
    )
    return replace(m, bodies=tuple(bodies), counter_rotations=discs)


def _fivebar() -> Mechanism:
    m = _mech("specs/fivebar_force.yaml")
    assert len(m.inputs) == 2
    return m


def _direct(mech: Mechanism, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(L, H) by finite differences along q + s qd, s = +-H; q, qd of shape (n, m)."""
    one = len(mech.inputs) == 1
    arg = (lambda x: x[:, 0]) if one else (lambda x: x)
    plus, minus = solve(mech, arg(q + H * qd)), solve(mech, arg(q - H * qd))
    mid = solve(mech, arg(q))
    lin = np.zeros(q.shape[0], complex)
    ang = np.zeros(q.shape[0])

    def add(m: float, inertia: float, r: np.ndarray, v: np.ndarray, w: np.ndarray) -> None:
        nonlocal lin, ang
        lin = lin + m * v
        ang = ang + m * np.imag(np.conj(r) * v) + inertia * w

    for b in mech.moving_bodies:
        masses = [(b.mass, b.com, b.inertia)] + [
            (c.mass, c.position, c.inertia) for c in b.counterweights
        ]
        w = (plus[b.name].angle - minus[b.name].angle) / (2 * H)
        for m, p, inertia in masses:
            z = complex(*p)
            r = mid[b.name].point(z)[0]
            v = (plus[b.name].point(z)[0] - minus[b.name].point(z)[0]) / (2 * H)
            add(m, inertia, r, v, w)
    dp, dm = disc_motion(mech, plus), disc_motion(mech, minus)
    for d in mech.counter_rotations:
        z = complex(*d.position)
        r = mid[d.carrier].point(z)[0]
        v = (plus[d.carrier].point(z)[0] - minus[d.carrier].point(z)[0]) / (2 * H)
        add(d.mass, d.inertia, r, v, (dp[d.name].angle - dm[d.name].angle) / (2 * H))
    return lin, ang


def _states(mech: Mechanism, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    m = len(mech.inputs)
    q0 = np.array([i.angle0 for i in mech.inputs])
    q = q0 + rng.uniform(-0.4, 0.4, (n, m))
    qd = rng.standard_normal((n, m)) * 10.0
    return q, qd


def _analytic(mech: Mechanism, q: np.ndarray, qd: np.ndarray):  # type: ignore[no-untyped-def]
    if len(mech.inputs) == 1:
        return solve(mech, q[:, 0], omega=qd[:, 0])
    return solve(mech, q, omega=qd)


@pytest.mark.parametrize("build", [_fourbar, _fivebar])
def test_momentum_equals_finite_differences(build) -> None:  # type: ignore[no-untyped-def]
    mech = build()
    q, qd = _states(mech, 40, 3)
    lin, ang = momentum(mech, _analytic(mech, q, qd))
    ref_l, ref_h = _direct(mech, q, qd)
    assert np.max(np.abs(ref_l)) > 0.1 and np.max(np.abs(ref_h)) > 0.01  # a real test
    assert np.max(np.abs(lin - ref_l)) < 1e-7 * np.max(np.abs(ref_l))
    assert np.max(np.abs(ang - ref_h)) < 1e-7 * np.max(np.abs(ref_h))


def _unknowns(mech: Mechanism) -> tuple[Unknown, ...]:
    moving = [b.name for b in mech.moving_bodies]
    us = [
        Unknown("cw_a", (CounterweightMass(moving[0], (-0.05, 0.01)),)),
        Unknown("cw_b", (CounterweightMass(moving[-1], (0.02, -0.04)),)),
        Unknown("I_b", (BodyInertia(moving[1]),)),
        Unknown("m_b", (BodyMass(moving[-1]),)),
        Unknown("shared", (CounterweightMass(moving[0], (0.0, 0.03)), BodyInertia(moving[0]))),
    ]
    if mech.counter_rotations:
        us += [Unknown("I_d1", (DiscInertia("d1"),)), Unknown("m_d1", (DiscMass("d1"),))]
    return tuple(us)


def _with_values(mech: Mechanism, us: tuple[Unknown, ...], x: np.ndarray) -> Mechanism:
    """The mechanism with each unknown's terms given the value x (built by hand)."""
    bodies = {b.name: b for b in mech.bodies}
    discs = {d.name: d for d in mech.counter_rotations}
    for u, v in zip(us, x, strict=True):
        for t in u.terms:
            if isinstance(t, CounterweightMass):
                b = bodies[t.body]
                cw = Counterweight(f"{u.name}_{t.body}", t.body, t.position, float(v))
                bodies[t.body] = replace(b, counterweights=b.counterweights + (cw,))
            elif isinstance(t, BodyInertia):
                bodies[t.body] = replace(bodies[t.body], inertia=float(v))
            elif isinstance(t, BodyMass):
                bodies[t.body] = replace(bodies[t.body], mass=float(v))
            elif isinstance(t, DiscInertia):
                discs[t.disc] = replace(discs[t.disc], inertia=float(v))
            elif isinstance(t, DiscMass):
                discs[t.disc] = replace(discs[t.disc], mass=float(v))
    return replace(
        mech,
        bodies=tuple(bodies[b.name] for b in mech.bodies),
        counter_rotations=tuple(discs[d.name] for d in mech.counter_rotations),
    )


@pytest.mark.parametrize("build", [_fourbar, _fivebar])
def test_regressor_is_the_momentum_at_every_value(build) -> None:  # type: ignore[no-untyped-def]
    mech = build()
    us = _unknowns(mech)
    q, qd = _states(mech, 30, 5)
    reg = regressor(mech, _analytic(mech, q, qd), us)
    rng = np.random.default_rng(11)
    for _ in range(3):
        x = rng.uniform(0.1, 2.0, len(us)) * np.array([1 if u.unit == "kg" else 0.01 for u in us])
        lin, ang = reg.momentum(x)
        ref_l, ref_h = _direct(_with_values(mech, us, x), q, qd)
        assert np.max(np.abs(lin - ref_l)) < 1e-7 * np.max(np.abs(ref_l))
        assert np.max(np.abs(ang - ref_h)) < 1e-7 * np.max(np.abs(ref_h))


def test_current_values_give_the_mechanism_itself() -> None:
    mech = _fourbar()
    us = _unknowns(mech)[2:4] + (Unknown("I_d1", (DiscInertia("d1"),)),)
    q, qd = _states(mech, 10, 2)
    motion = _analytic(mech, q, qd)
    lin, ang = regressor(mech, motion, us).momentum(current_values(mech, us))
    ref_l, ref_h = momentum(mech, motion)
    assert np.max(np.abs(lin - ref_l)) < 1e-12 * np.max(np.abs(ref_l))
    assert np.max(np.abs(ang - ref_h)) < 1e-12 * np.max(np.abs(ref_h))


def test_first_moment_moves_the_centre_of_mass() -> None:
    mech = _fourbar()
    b = mech.body("coupler")
    us = (
        Unknown("hx", (FirstMoment("coupler", "x"),)),
        Unknown("hy", (FirstMoment("coupler", "y"),)),
    )
    q, qd = _states(mech, 10, 4)
    reg = regressor(mech, _analytic(mech, q, qd), us)
    # the first moment of a centre of mass moved by (dx, dy) at the same J about the origin
    dx, dy = 0.01, -0.02
    shifted = replace(b, com=(b.com[0] + dx, b.com[1] + dy))
    j_same = b.inertia + b.mass * (b.com[0] ** 2 + b.com[1] ** 2)
    shifted = replace(
        shifted, inertia=j_same - b.mass * (shifted.com[0] ** 2 + shifted.com[1] ** 2)
    )
    moved = replace(mech, bodies=tuple(shifted if x.name == "coupler" else x for x in mech.bodies))
    lin, ang = reg.momentum(np.array([b.mass * shifted.com[0], b.mass * shifted.com[1]]))
    ref_l, ref_h = _direct(moved, q, qd)
    assert np.max(np.abs(lin - ref_l)) < 1e-7 * np.max(np.abs(ref_l))
    assert np.max(np.abs(ang - ref_h)) < 1e-7 * np.max(np.abs(ref_h))
