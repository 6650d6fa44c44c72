"""The spatial symbolic back end against Drake, on models it reads only from SDFormat.

Each arm is built in the multibody IR (tests/arms.py), emitted as SDFormat and parsed
strictly by Drake; the symbolic mass matrix, bias, gravity term and momentum, evaluated at random
configurations and velocities, must equal Drake's `CalcMassMatrix`, `CalcBiasTerm`,
`CalcGravityGeneralizedForces` (= -g) and `CalcSpatialMomentumInWorldAboutPoint` to 1e-10
relative. With gear couplings, C^T M C, C^T v and C^T g must equal Drake's reduced by the
C that the model's drake:mimic elements define.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import sympy as sp

from compiler.emit.sdf import render_system
from compiler.ir.mechanism import IRError
from compiler.ir.multibody import MultibodySystem
from compiler.model.spatial import SpatialModel, spatial_model
from tests.arms import dh_rrr, planar_rr, spatial_rrp_with_discs, spatial_rrr

ARMS: dict[str, Callable[[], MultibodySystem]] = {
    "planar_rr": planar_rr,
    "spatial_rrr": spatial_rrr,
    "dh_rrr": dh_rrr,
    "rrp_discs": spatial_rrp_with_discs,
}
REL = 1e-10


def _drake(system: MultibodySystem):  # type: ignore[no-untyped-def]
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    parser.SetStrictParsing()
    (instance,) = parser.AddModelsFromString(render_system(system, system.name), "sdf")
    plant.mutable_gravity_field().set_gravity_vector(list(system.gravity))
    plant.Finalize()
    # Column k of `perm` picks the Drake coordinate of moving joint k.
    names = [j.name for j in system.moving_joints]
    perm = np.zeros((plant.num_velocities(), len(names)))
    for k, n in enumerate(names):
        perm[plant.GetJointByName(n, instance).velocity_start(), k] = 1.0
    assert plant.num_positions() == plant.num_velocities() == len(names)
    return plant, perm


def _close(a: np.ndarray, b: np.ndarray) -> None:
    scale = max(float(np.max(np.abs(b))), 1e-300)
    assert float(np.max(np.abs(a - b))) <= REL * scale, (a, b)


def _f(model: SpatialModel, expr: sp.Matrix, *extra: tuple[sp.Symbol, ...]):  # type: ignore[no-untyped-def]
    return sp.lambdify((model.q, *extra), expr, "numpy")


@pytest.mark.parametrize("arm", ARMS.keys())
def test_mass_matrix_gravity_momentum_equal_drake(arm: str) -> None:
    system = ARMS[arm]()
    model = spatial_model(system)
    plant, perm = _drake(system)
    ctx = plant.CreateDefaultContext()
    M = _f(model, model.mass_matrix)
    g = _f(model, model.gravity)
    bias = _f(model, model.bias, model.qd)
    L = _f(model, model.linear_momentum(), model.qd)
    point = (0.3, -0.2, 0.1)
    H = _f(model, model.angular_momentum(point), model.qd)
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, len(model.q))
        v = rng.uniform(-3.0, 3.0, len(model.q))
        plant.SetPositions(ctx, perm @ q)
        plant.SetVelocities(ctx, perm @ v)
        _close(np.array(M(q), dtype=float), perm.T @ plant.CalcMassMatrix(ctx) @ perm)
        _close(
            -np.array(g(q), dtype=float).ravel(),
            perm.T @ plant.CalcGravityGeneralizedForces(ctx),
        )
        _close(np.array(bias(q, v), dtype=float).ravel(), perm.T @ plant.CalcBiasTerm(ctx))
        h = plant.CalcSpatialMomentumInWorldAboutPoint(ctx, np.array(point))
        _close(np.array(L(q, v), dtype=float).ravel(), h.translational())
        _close(np.array(H(q, v), dtype=float).ravel(), h.rotational())


def test_reduced_mass_matrix_equals_drake_reduced_by_c() -> None:
    system = spatial_rrp_with_discs()
    model = spatial_model(system)
    C, c0 = system.coupling_matrix()
    assert C.shape == (6, 4)
    names = [j.name for j in system.moving_joints]
    assert C[names.index("disc2__axle")].tolist() == [0.0, -1.0, 0.0, 0.0]  # 0.5 * -2
    assert c0[names.index("disc2__axle")] == pytest.approx(0.1)
    plant, perm = _drake(system)
    assert plant.num_constraints() == 2  # the drake:mimic couplings
    ctx = plant.CreateDefaultContext()
    Mr = sp.lambdify((model.independent,), model.reduced_mass_matrix, "numpy")
    vr = sp.lambdify((model.independent, model.independent_rates), model.reduced_bias, "numpy")
    gr = sp.lambdify((model.independent,), model.reduced_gravity, "numpy")
    rng = np.random.default_rng(11)
    for _ in range(5):
        qi = rng.uniform(-np.pi, np.pi, C.shape[1])
        wi = rng.uniform(-3.0, 3.0, C.shape[1])
        plant.SetPositions(ctx, perm @ (C @ qi + c0))
        plant.SetVelocities(ctx, perm @ (C @ wi))
        want = C.T @ (perm.T @ plant.CalcMassMatrix(ctx) @ perm) @ C
        _close(np.array(Mr(qi), dtype=float), want)
        want_v = C.T @ perm.T @ plant.CalcBiasTerm(ctx)
        _close(np.array(vr(qi, wi), dtype=float).ravel(), want_v)
        want_g = -C.T @ perm.T @ plant.CalcGravityGeneralizedForces(ctx)
        _close(np.array(gr(qi), dtype=float).ravel(), want_g)


def test_design_parameters_are_symbols() -> None:
    system = planar_rr()
    m2, c2 = sp.symbols("m2 c2", positive=True)
    model = spatial_model(system, {"link2.mass": m2, "link2.com.x": c2})
    M = model.mass_matrix
    assert M.free_symbols == {m2, c2, model.q[1]}
    # The elbow's own entry: Izz2 + m2 (c2^2 + cy2^2), no configuration dependence.
    assert sp.expand(M[1, 1] - (0.019 + m2 * (c2**2 + 0.01**2))) == 0
    # Substituting the numbers gives the numeric model back.
    numeric = spatial_model(system).mass_matrix
    diff = sp.lambdify(model.q, M.subs({m2: 0.8, c2: 0.17}) - numeric)
    for q in ((0.3, -1.2), (2.0, 0.7)):
        assert np.max(np.abs(np.array(diff(*q), dtype=float))) < 1e-14
    assert spatial_model(system, ["link1.inertia.izz"]).params["link1.inertia.izz"].name == (
        "link1_inertia_izz"
    )
    with pytest.raises(IRError, match="no parameter"):
        spatial_model(system, ["link1.colour"])


def test_canonical_form_cancels_identities() -> None:
    """The planar RR's shoulder entry has sin^2 + cos^2 cancelled: it depends on the
    elbow only through cos(q2) and sin(q2) to the first power."""
    model = spatial_model(planar_rr())
    m11 = model.mass_matrix[0, 0]
    q2 = model.q[1]
    assert m11.free_symbols == {q2}
    assert sp.Poly(m11, sp.cos(q2), sp.sin(q2)).total_degree() == 1
