"""The serial-arm passes against Coutinho & Hess Coelho's printed results.

Every symbolic result of the passes (sympy, in our symbols) is evaluated at random values
of the symbols and compared with the paper's formula evaluated at the same design. The
paper lumps each link with the discs it carries ("the translational effects of the disc
inertias are taken into account in the model of the bar"): its m_i, l_gi, J_i are the
link's and its discs' masses, centre (from joint i along the link) and inertias about
that centre, without the discs' own rotation (modelled apart); `paper_bodies` forms them
from ours. The misprints found are asserted as such (docs/papers.md lists them).
"""

from __future__ import annotations

import random

import numpy as np
import pytest
import sympy as sp

from compiler.passes.arm_state import ArmState
from compiler.passes.registry import strategy
from compiler.spec.loader import load_spec

SPECS = "specs/{}.yaml"


def derive(name: str, **gravity: object) -> ArmState:
    spec = load_spec(SPECS.format(name))
    if gravity:
        from dataclasses import replace

        from compiler.ir.arm import CounterweightSpec

        cws = (*spec.arm.counterweights, CounterweightSpec("link1", 3.0, 0.05))
        arm = replace(spec.arm, gravity=gravity["g"], counterweights=cws)  # type: ignore[arg-type]
        spec = replace(spec, arm=arm)
    state = ArmState(spec)
    for p in strategy(spec.strategy).passes(spec)[:4]:  # symbolic passes
        state = p.apply(state)  # type: ignore[arg-type]
    return state


def random_values(state: ArmState, seed: int) -> dict[sp.Symbol, float]:
    """Random masses and inertias for every symbol; centres from the passes' solutions
    (the spec's values where nothing fixes them)."""
    rnd = random.Random(seed)
    model = state.need_model()
    vals: dict[sp.Symbol, float] = {}
    for s in model.symbols:
        if s.field == "mass":
            vals[s.symbol] = rnd.uniform(0.5, 3.0)
        elif s.field.startswith("inertia"):
            vals[s.symbol] = rnd.uniform(0.01, 0.2)
    dec = state.need_decoupling()
    statics = state.need_statics()
    arm = state.spec.arm
    own = {
        model.symbol(lk.name, f"com.{c}"): v
        for lk in arm.links
        for c, v in zip("xyz", lk.com, strict=True)
    }
    sol = {**statics.solution, **dec.com_requirements}
    for u in own:
        e = sol.get(u)
        vals[u] = own[u] if e is None else float(sp.sympify(e).xreplace(own).xreplace(vals))
    return vals


def paper_bodies(state: ArmState, vals: dict[sp.Symbol, float]) -> list[dict[str, float]]:
    """m, l_g (from joint i along x_i), J_x, J_y, J_z of link i lumped with its discs."""
    model = state.need_model()
    arm = state.spec.arm
    out = []
    for lk in arm.links:
        m = vals[model.symbol(lk.name, "mass")]
        c = np.array([vals[model.symbol(lk.name, f"com.{a}")] for a in "xyz"])
        parts = [(m, c)]
        for d in arm.discs:
            if d.carrier == lk.name:
                parts.append((vals[model.symbol(d.name, "mass")], np.array(d.position)))
        total = sum(p[0] for p in parts)
        com = sum(p[0] * p[1] for p in parts) / total
        J = np.diag([vals[model.symbol(lk.name, f"inertia.{f}")] for f in ("ixx", "iyy", "izz")])
        for mass, pos in parts:
            r = pos - com
            J = J + mass * (float(r @ r) * np.eye(3) - np.outer(r, r))
        out.append(
            {"m": total, "lg": float(com[0]) + lk.dh.a, "Jx": J[0, 0], "Jy": J[1, 1], "Jz": J[2, 2]}
        )
    return out


def disc_J(state: ArmState, vals: dict[sp.Symbol, float], index: int, axis: str) -> float:
    """J_{axis} of body `index` (the paper's numbering: discs follow the links)."""
    model = state.need_model()
    arm = state.spec.arm
    d = arm.discs[index - len(arm.links) - 1]
    return vals[model.symbol(d.name, f"inertia.i{axis}{axis}")]


def ev(e: sp.Expr, vals: dict[sp.Symbol, float]) -> float:
    return float(sp.sympify(e).xreplace(vals))


def close(a: float, b: float, rel: float = 1e-11) -> bool:
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


SEEDS = (1, 2, 3)


# ---- planar RRR, eqs. 19-28 --------------------------------------------------------------------
@pytest.fixture(scope="module")
def planar() -> ArmState:
    return derive("serial_rrr_planar")


@pytest.mark.parametrize("seed", SEEDS)
def test_planar_statics_eq20(planar: ArmState, seed: int) -> None:
    vals = random_values(planar, seed)
    P = paper_bodies(planar, vals)
    l1, l2 = 0.5, 0.4
    assert close(P[0]["lg"], -l1 * (P[1]["m"] + P[2]["m"]) / P[0]["m"])
    assert close(P[1]["lg"], -l2 * P[2]["m"] / P[1]["m"])
    assert abs(P[2]["lg"]) < 1e-12  # l_g3 = 0


@pytest.mark.parametrize("seed", SEEDS)
def test_planar_coupled_eq21_eq25_ratios_eq26_k_eq28(planar: ArmState, seed: int) -> None:
    vals = random_values(planar, seed)
    P = paper_bodies(planar, vals)
    l1, l2 = 0.5, 0.4
    m1, m2, m3 = P[0]["m"], P[1]["m"], P[2]["m"]
    Jz1, Jz2, Jz3 = P[0]["Jz"], P[1]["Jz"], P[2]["Jz"]
    Jz4, Jz5, Jz6, Jz7 = (disc_J(planar, vals, i, "z") for i in (4, 5, 6, 7))
    D11 = Jz1 + Jz2 + Jz3 + m2 * l1**2 + m3 * (l1**2 + l2**2)
    D11 += l1**2 * (m2 + m3) ** 2 / m1 + l2**2 * m3**2 / m2
    D22 = Jz2 + Jz3 + m3 * l2**2 + l2**2 * m3**2 / m2
    D33 = Jz3
    coupled = planar.need_coupled()
    beta, gamma = coupled.ratios["disc5"], coupled.ratios["disc7"]
    b, g = 0.37, -1.9  # any ratios: eq. (25) holds for all
    at = {**vals, beta: b, gamma: g}
    zero = (0,) * len(planar.need_model().kin)
    Mp = [[ev(coupled.mass[i][j].get(zero, 0), at) for j in range(3)] for i in range(3)]
    assert close(Mp[0][0], D11 + Jz4 + Jz5 + Jz6 + Jz7)  # (25)
    assert close(Mp[1][1], D22 + Jz4 + Jz5 * b**2 + Jz6 + Jz7)
    assert close(Mp[2][2], D33 + Jz6 + Jz7 * g**2)
    assert close(Mp[0][1], D22 + Jz4 + Jz5 * b + Jz6 + Jz7)  # D12 = D22 (21)
    assert close(Mp[0][2], D33 + Jz6 + Jz7 * g)  # D13 = D33
    assert close(Mp[1][2], Mp[0][2])  # D'23 = D'13
    dec = planar.need_decoupling()
    paper_beta = -(Jz2 + Jz3 + Jz4 + Jz6 + Jz7 + m3 * l2**2 + m3**2 * l2**2 / m2) / Jz5  # (26)
    paper_gamma = -(Jz3 + Jz6) / Jz7
    assert close(ev(dec.ratios["disc5"], vals), paper_beta)
    assert close(ev(dec.ratios["disc7"], vals), paper_gamma)
    k = [ev(x, vals) for x in dec.k]
    A = Jz2 + Jz3 + Jz4 + Jz6 + Jz7 + m3 * l2**2 + l2**2 * m3**2 / m2
    assert close(k[0], D11 + Jz4 + Jz5 + Jz6 + Jz7)  # (28)
    assert close(k[1], A + A**2 / Jz5)
    # k3 is not printed in (28); by the same steps as (39)/(50):
    assert close(k[2], (Jz3 + Jz6) * (Jz3 + Jz6 + Jz7) / Jz7)
    assert not dec.requirements  # planar: no condition remains (v' = 0, eq. 25)


# ---- spatial RRR, eqs. 29-40 ------------------------------------------------------------------
@pytest.fixture(scope="module")
def spatial() -> ArmState:
    return derive("serial_rrr_spatial")


@pytest.mark.parametrize("seed", SEEDS)
def test_spatial_statics_eq30(spatial: ArmState, seed: int) -> None:
    vals = random_values(spatial, seed)
    P = paper_bodies(spatial, vals)
    assert close(P[1]["lg"], -0.4 * P[2]["m"] / P[1]["m"])
    assert abs(P[2]["lg"]) < 1e-12
    # D1 = 0 (eq. 29): joint 1 is vertical, so nothing fixes link 1's centre
    model = spatial.need_model()
    assert model.symbol("link1", "com.x") in spatial.need_statics().free


@pytest.mark.parametrize("seed", SEEDS)
def test_spatial_eq31_ratio_eq37_k_eq39(spatial: ArmState, seed: int) -> None:
    vals = random_values(spatial, seed)
    P = paper_bodies(spatial, vals)
    l2 = 0.4
    m2, m3 = P[1]["m"], P[2]["m"]
    Jz2, Jz3 = P[1]["Jz"], P[2]["Jz"]
    Jz4, Jz5 = disc_J(spatial, vals, 4, "z"), disc_J(spatial, vals, 5, "z")
    dec = spatial.need_decoupling()
    assert close(ev(dec.ratios["disc5"], vals), -(Jz3 + Jz4) / Jz5)  # (37)
    k = [ev(x, vals) for x in dec.k]
    D22 = Jz2 + Jz3 + m3 * l2**2 + l2**2 * m3**2 / m2  # (31) prints m_2 l_2^2: misprint
    assert close(k[1], D22 + Jz4 + Jz5)  # (39) with l2 (docs/papers.md finding 2: printed l1)
    # (39) as printed: k2 = Jz2 + Jz3 + Jz4 + Jz5 + m3 l2^2 + l1^2 m3^2 / m2 (l1 for l2):
    # not what the derivation gives
    printed = Jz2 + Jz3 + Jz4 + Jz5 + m3 * l2**2 + 0.3**2 * m3**2 / m2
    assert not close(k[1], printed, 1e-3)
    assert close(k[2], (Jz3 + Jz4) * (Jz3 + Jz4 + Jz5) / Jz5)  # (39) k3


@pytest.mark.parametrize("seed", SEEDS)
def test_spatial_requirements_eq37_eq40(spatial: ArmState, seed: int) -> None:
    """The derived conditions: J_x2 = J_y2 + m3 l2^2 (1 + m3/m2) and J_x3 = J_y3 (and
    J_x = J_y of both discs); the paper's (37)/(40) attach the mass term to bar 3."""
    vals = random_values(spatial, seed)
    dec = spatial.need_decoupling()
    model = spatial.need_model()
    req = {str(r.symbol): r.value for r in dec.requirements}
    assert set(req) == {"Jx_2", "Jx_3", "Jx_4", "Jx_5"}
    for body, sym in (("disc4", "Jx_4"), ("disc5", "Jx_5")):
        assert sp.simplify(req[sym] - model.symbol(body, "inertia.iyy")) == 0
    assert sp.simplify(req["Jx_3"] - model.symbol("link3", "inertia.iyy")) == 0
    vals[model.symbol("link2", "inertia.ixx")] = ev(req["Jx_2"], vals)
    P = paper_bodies(spatial, vals)
    # in the paper's lumped terms (link 2 with its discs): J_x2 - J_y2 = m3 l2^2 (1 + m3/m2)
    m2, m3 = P[1]["m"], P[2]["m"]
    assert close(P[1]["Jx"] - P[1]["Jy"], m3 * 0.4**2 * (1 + m3 / m2))
    practical = {str(r.symbol): r.practicality for r in dec.requirements}
    assert practical["Jx_2"] == "impractical" and practical["Jx_3"] == "impractical"


# ---- SCARA RRP, eqs. 41-50 ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def scara_in_plane() -> ArmState:
    """The paper's reading of (41): gravity in the plane of the revolute joints (link 1
    then needs a counterweight)."""
    return derive("scara_rrp", g=(0.0, -9.81, 0.0))


@pytest.fixture(scope="module")
def scara() -> ArmState:
    return derive("scara_rrp")


@pytest.mark.parametrize("seed", SEEDS)
def test_scara_statics_eq42_coupled_eq47_ratio_eq48_k_eq50(
    scara_in_plane: ArmState, seed: int
) -> None:
    st = scara_in_plane
    vals = random_values(st, seed)
    P = paper_bodies(st, vals)
    l1 = 0.4
    m1, m2, m3 = P[0]["m"], P[1]["m"], P[2]["m"]
    assert close(P[0]["lg"], -l1 * (m2 + m3) / m1)  # (42)
    assert abs(P[1]["lg"]) < 1e-12
    Jz1, Jz2, Jz3 = P[0]["Jz"], P[1]["Jz"], P[2]["Jz"]
    Jz4, Jz5 = disc_J(st, vals, 4, "z"), disc_J(st, vals, 5, "z")
    dec = st.need_decoupling()
    assert close(ev(dec.ratios["disc5"], vals), -(Jz2 + Jz3 + Jz4) / Jz5)  # (48)
    k = [ev(x, vals) for x in dec.k]
    D11 = Jz1 + Jz2 + Jz3 + m2 * l1**2 + m3 * l1**2 + l1**2 * (m2 + m3) ** 2 / m1  # (43)
    assert close(k[0], D11 + Jz4 + Jz5)  # (50)
    assert close(k[1], (Jz2 + Jz3 + Jz4) * (Jz2 + Jz3 + Jz4 + Jz5) / Jz5)
    assert close(k[2], m3)
    assert not dec.requirements


def test_scara_vertical_constant_load(scara: ArmState) -> None:
    """Standing as a SCARA does, gravity is along the quill: no static balancing
    condition, and the constant load m3 g on joint 3 (the paper's f3 = k3 d3'' omits it)."""
    assert not scara.need_statics().equations
    dec = scara.need_decoupling()
    m3 = 0.8
    assert dec.loads[0] == 0 and dec.loads[1] == 0
    assert close(dec.loads[2], m3 * 9.81)
    # the inertia coupling puts link 2 and the quill's centre on joint 2's axis
    assert {str(s) for s in dec.com_requirements} == {"x_2", "y_2"}
