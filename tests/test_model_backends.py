"""The momentum model's back ends agree (issue 16 item 3: one model): the planar symbolic H
(compiler/model/planar_symbolic.py, complex form, as printed in the derivations) evaluated
at engine states equals the numeric H of compiler/model/momentum.py, and its derivative by
an unknown named in the model's vocabulary (DiscInertia, BodyInertia, BodyMass) is the
numeric regressor's column of that unknown."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import sympy as sp

from compiler.ir.mechanism import CounterRotation, Counterweight, Mechanism
from compiler.kinematics.engine import solve
from compiler.model.momentum import (
    BodyInertia,
    BodyMass,
    CounterweightMass,
    DiscInertia,
    momentum,
    regressor,
)
from compiler.model.planar_symbolic import angular_momentum, omega_symbol
from compiler.passes.topology import decompose
from compiler.spec.loader import load_spec
from compiler.symbolic.planar import Symbols, orientation_symbol


def _fourbar() -> Mechanism:
    """The shipped four-bar (centres of mass on the lines of the joints, as the planar
    symbolic model requires of a split link), a counterweight on the rocker and two discs:
    one on the frame geared to the input joint, one on the coupler geared to the rocker."""
    m = decompose(load_spec("specs/fourbar_counter_rotation.yaml").mechanism)  # type: ignore[union-attr]
    cw = Counterweight("rocker__cw", "rocker", (-0.07, 0.0), 0.6, 1e-4)
    bodies = tuple(replace(b, counterweights=(cw,)) if b.name == "rocker" else b for b in m.bodies)
    rocker_pivot = next(j.name for j in m.joints if {j.body_a, j.body_b} == {"ground", "rocker"})
    discs = (
        CounterRotation(
            "d1", "ground", (0.0, 0.0), -1.0, 0.004, 0.3, drive_joint=m.inputs[0].joint
        ),
        CounterRotation("d2", "ground", (0.3, 0.0), 2.0, 0.002, 0.5, drive_joint=rocker_pivot),
    )
    return replace(m, bodies=bodies, counter_rotations=discs)


def _numeric(expr: sp.Expr, sy: Symbols, mech: Mechanism, motion, k: int) -> complex:  # type: ignore[no-untyped-def]
    rep: dict[sp.Basic, complex | float] = dict(sy.values())
    for b in mech.moving_bodies:
        bm = motion[b.name]
        rep[orientation_symbol(sy, b.name)] = complex(np.exp(1j * bm.angle[k]))
        rep[omega_symbol(sy, b.name)] = float(bm.omega[k])
    return complex(expr.xreplace({s: v for s, v in rep.items() if s in expr.free_symbols}))


def _motion(mech: Mechanism):  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(5)
    q = mech.inputs[0].angle0 + rng.uniform(-2.0, 2.0, 6)
    return solve(mech, q, omega=rng.standard_normal(6) * 10.0)


def test_symbolic_angular_momentum_is_the_numeric_one() -> None:
    mech = _fourbar()
    sy = Symbols()
    am = angular_momentum(mech, sy)
    motion = _motion(mech)
    _, ang = momentum(mech, motion)
    assert np.min(np.abs(ang)) > 1e-3  # a real test: H is not zero
    for k in range(motion.samples):
        h = _numeric(am.total, sy, mech, motion, k)
        assert abs(h.imag) < 1e-12 * abs(ang[k])
        assert abs(h.real - ang[k]) < 1e-10 * abs(ang[k])


@pytest.mark.parametrize(
    "term",
    [DiscInertia("d1"), DiscInertia("d2"), BodyInertia("coupler"), BodyMass("rocker")],
    ids=str,
)
def test_symbolic_unknown_is_the_regressor_column(term) -> None:  # type: ignore[no-untyped-def]
    mech = _fourbar()
    sy = Symbols()
    x = sp.Symbol("x_unknown", real=True)
    am = angular_momentum(mech, sy, {term: x})
    column = sp.diff(am.total, x)
    motion = _motion(mech)
    reg = regressor(mech, motion, [term])
    assert np.min(np.abs(reg.Y_H[:, 0])) > 1e-4
    for k in range(motion.samples):
        c = _numeric(column, sy, mech, motion, k)
        assert abs(c.real - reg.Y_H[k, 0]) < 1e-10 * abs(reg.Y_H[k, 0])
        assert abs(c.imag) < 1e-12 * abs(reg.Y_H[k, 0])


def test_a_term_the_symbolic_back_end_has_not_is_refused() -> None:
    with pytest.raises(ValueError, match="CounterweightMass"):
        angular_momentum(
            _fourbar(), Symbols(), {CounterweightMass("crank", (0.1, 0.0)): sp.Symbol("m")}
        )


def test_the_numeric_back_ends_agree() -> None:
    """compiler/model/dynamics.inertial (point masses summed) and compiler/model/momentum
    (the body-parameter regressor) give the same L and H, discs and counterweights
    included."""
    from compiler.model.dynamics import inertial

    mech = _fourbar()
    motion = _motion(mech)
    lin, ang = momentum(mech, motion)
    ine = inertial(mech, motion)
    assert np.min(np.abs(lin)) > 1e-3 and np.min(np.abs(ang)) > 1e-3
    assert np.max(np.abs(ine.momentum - lin)) < 1e-12 * np.max(np.abs(lin))
    assert np.max(np.abs(ine.angular_momentum - ang)) < 1e-12 * np.max(np.abs(ang))
