"""Benchmark: the spatial symbolic back end against a bare sympy.physics.mechanics model.

The same spatial RRR (tests/arms.py `dh_rrr`, masses, centres of mass and principal
inertias as symbols, lengths numeric) is derived twice:
- baseline: `KanesMethod` (frames, points, bodies, gravity loads) + `simplify` of each
  entry of its mass matrix (what issue 9 item 6 measures against);
- ours: `compiler.model.spatial` mass matrix, bias and gravity terms from the
  multibody IR.
Both mass matrices are evaluated at random parameters and configurations and must agree.
Run: `.venv/bin/python benchmarks/spatial.py` (also part of `make bench`).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
import sympy as sp
from sympy.physics import mechanics as me

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.model.spatial import spatial_model  # noqa: E402
from tests.arms import DH_RRR_UNKNOWNS, dh_rrr  # noqa: E402

H, L2 = 0.4, 0.35


def kane(symbols: dict[str, sp.Symbol]) -> tuple[sp.Matrix, tuple[sp.Symbol, ...]]:
    """The baseline: KanesMethod on the same arm, mass matrix simplified entry by entry."""
    q = me.dynamicsymbols("q1:4")
    u = me.dynamicsymbols("u1:4")
    s = symbols
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [q[0], N.z])
    B0 = A.orientnew("B0", "Axis", [sp.pi / 2, A.x])
    B = B0.orientnew("B", "Axis", [q[1], B0.z])
    C = B.orientnew("C", "Axis", [q[2], B.z])
    A.set_ang_vel(N, u[0] * N.z)
    B.set_ang_vel(A, u[1] * B0.z)
    C.set_ang_vel(B, u[2] * B.z)
    base = me.Point("O")
    base.set_vel(N, 0)
    shoulder = base.locatenew("S", H * A.z)
    elbow = shoulder.locatenew("E", L2 * B.x)
    points = (
        base.locatenew("P1", s["link1.com.z"] * A.z),
        shoulder.locatenew("P2", s["link2.com.x"] * B.x),
        elbow.locatenew("P3", s["link3.com.x"] * C.x),
    )
    shoulder.v2pt_theory(base, N, A)
    elbow.v2pt_theory(shoulder, N, B)
    for p, root, f in zip(points, (base, shoulder, elbow), (A, B, C), strict=True):
        p.v2pt_theory(root, N, f)
    bodies, loads = [], []
    for i, (p, f) in enumerate(zip(points, (A, B, C), strict=True), start=1):
        m = s[f"link{i}.mass"]
        inertia = me.inertia(f, *(s[f"link{i}.inertia.{a}"] for a in ("ixx", "iyy", "izz")))
        bodies.append(me.RigidBody(f"L{i}", p, f, m, (inertia, p)))
        loads.append((p, -m * 9.81 * N.z))
    km = me.KanesMethod(
        N, q_ind=q, u_ind=u, kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u, strict=True)]
    )
    km.kanes_equations(bodies, loads)
    M = km.mass_matrix.applyfunc(sp.simplify)
    plain = sp.symbols("q1:4")
    return M.xreplace(dict(zip(q, plain, strict=True))), plain


def ours(system, unknowns):  # type: ignore[no-untyped-def]
    model = spatial_model(system, unknowns)
    return model, model.mass_matrix, model.bias, model.gravity


def timed(fn, runs: int = 3):  # type: ignore[no-untyped-def]
    times, out = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    system = dh_rrr(H, L2)
    symbols = {p: sp.Symbol(p.replace(".", "_"), real=True) for p in DH_RRR_UNKNOWNS}
    t_kane, (M_kane, q_kane) = timed(lambda: kane(symbols))
    t_ours, (model, M_ours, _, _) = timed(lambda: ours(system, symbols))
    # Same arm, same matrix: compare at random parameters and configurations.
    rng = np.random.default_rng(3)
    syms = list(symbols.values())
    f_kane = sp.lambdify((q_kane, syms), M_kane)
    f_ours = sp.lambdify((model.q, syms), M_ours)
    worst = 0.0
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, 3)
        p = rng.uniform(0.05, 1.0, len(syms))
        a, b = np.array(f_kane(q, p), float), np.array(f_ours(q, p), float)
        worst = max(worst, float(np.max(np.abs(a - b)) / np.max(np.abs(a))))
    print("spatial RRR symbolic model (masses, centres of mass, inertias as symbols; median of 3)")
    print(f"  KanesMethod + simplify(M)        {t_kane:8.3f} s")
    print(f"  compiler.model.spatial M, v, g {t_ours:7.3f} s  ({t_kane / t_ours:.0f}x faster)")
    print(f"  mass matrices agree to           {worst:8.1e} (relative, 5 random points)")
    if worst > 1e-12:
        raise SystemExit("the two mass matrices differ")


if __name__ == "__main__":
    main()
