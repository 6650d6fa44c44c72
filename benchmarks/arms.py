"""Benchmark (issue 9, item 6): the whole serial-arm derivation against a bare
`sympy.physics.mechanics` KanesMethod + `simplify` of the same arm's mass matrix.

For each 3-dof arm of the paper (specs/serial_rrr_planar.yaml, serial_rrr_spatial.yaml,
scara_rrp.yaml), in one run:
- baseline: KanesMethod on the arm's links as the spec gives them (standard DH frames,
  every link's mass, centre of mass and principal inertias symbols, geometry numeric,
  gravity loads), then `simplify` of every entry of its mass matrix;
- ours: every pass of the strategy decoupled-dynamics (model with the discs, static
  balancing, disc coupling, ratios, conditions, k_i, the realised design and its numeric
  check), from the loaded spec.
Best of three runs each; the ratio ours / baseline must be below 2.
Run: `.venv/bin/python benchmarks/arms.py` (part of `make bench`).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import sympy as sp
from sympy.physics import mechanics as me

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.ir.arm import SerialArm  # noqa: E402
from compiler.ir.arm_config import LoadedArmSpec  # noqa: E402
from compiler.pipeline import compile_arm  # noqa: E402
from compiler.spec.loader import load_spec  # noqa: E402

ARMS = ("serial_rrr_planar", "serial_rrr_spatial", "scara_rrp")
RUNS = 3


def kane_mass_matrix(arm: SerialArm, full: bool = True) -> sp.Matrix:
    """KanesMethod + simplify of the mass matrix of the arm's links (no discs); `full`:
    the centre of mass (x, y, z) symbolic as in our passes, else only x (the paper's
    l_g, y and z the spec's numbers: a smaller baseline)."""
    n = len(arm.links)
    q = me.dynamicsymbols(f"q1:{n + 1}")
    u = me.dynamicsymbols(f"u1:{n + 1}")
    N = me.ReferenceFrame("N")
    base = me.Point("O")
    base.set_vel(N, 0)
    frame, origin = N, base
    bodies, loads = [], []
    g = arm.gravity[0] * N.x + arm.gravity[1] * N.y + arm.gravity[2] * N.z
    for i, lk in enumerate(arm.links, start=1):
        theta = lk.theta + (q[i - 1] if lk.kind == "revolute" else 0)
        d = lk.d + (q[i - 1] if lk.kind == "prismatic" else 0)
        Fz = frame.orientnew(f"Z{i}", "Axis", [theta, frame.z])
        F = Fz.orientnew(f"F{i}", "Axis", [lk.alpha, Fz.x])
        P = origin.locatenew(f"O{i}", d * frame.z + lk.a * F.x)
        P.set_vel(N, P.pos_from(base).dt(N))
        m = sp.Symbol(f"m{i}", positive=True)
        x, y, z = sp.symbols(f"x{i} y{i} z{i}", real=True)
        if not full:
            y, z = sp.Float(lk.com[1]), sp.Float(lk.com[2])
        G = P.locatenew(f"G{i}", x * F.x + y * F.y + z * F.z)
        G.set_vel(N, G.pos_from(base).dt(N))
        J = sp.symbols(f"Jx{i} Jy{i} Jz{i}", positive=True)
        bodies.append(me.RigidBody(f"L{i}", G, F, m, (me.inertia(F, *J), G)))
        loads.append((G, m * g))
        frame, origin = F, P
    km = me.KanesMethod(
        N, q_ind=q, u_ind=u, kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u, strict=True)]
    )
    km.kanes_equations(bodies, loads)
    return km.mass_matrix.applyfunc(sp.simplify)


def best(fn, runs: int = RUNS) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> int:
    print("serial arms: whole derivation (decoupled-dynamics passes) vs KanesMethod + simplify")
    print(
        "Kane lean: com x symbolic only (best of 3); Kane full: com x, y, z symbolic as ours "
        "(one run); ours: best of 3; ratio = ours / Kane lean"
    )
    print(
        f"{'arm':22s} {'Kane lean (s)':>14s} {'Kane full (s)':>14s} {'ours (s)':>10s} {'ratio':>7s}"
    )
    worst = 0.0
    for name in ARMS:
        spec = load_spec(str(ROOT / "specs" / f"{name}.yaml"))
        assert isinstance(spec, LoadedArmSpec)
        t_lean = best(lambda s=spec: kane_mass_matrix(s.arm, full=False))
        t_full = best(lambda s=spec: kane_mass_matrix(s.arm, full=True), runs=1)
        t_ours = best(lambda s=spec: compile_arm(s))
        ratio = t_ours / t_lean
        worst = max(worst, ratio)
        print(f"{name:22s} {t_lean:14.3f} {t_full:14.3f} {t_ours:10.3f} {ratio:7.2f}")
    print(f"worst ratio {worst:.2f} (bound 2)")
    return 0 if worst < 2.0 else 1


if __name__ == "__main__":
    sys.exit(main())
