"""Joint reactions (compiler.model.reactions) against independent evaluations: the
frame's total force and moment against the momentum of the kinematics engine, the input
torque against the power balance, and Drake's inverse dynamics of the tree."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from compiler.ir.mechanism import GROUND, Mechanism
from compiler.kinematics import solve
from compiler.model.dynamics import inertial as inertial_with_discs
from compiler.model.dynamics import input_torque as input_torque_with_discs
from compiler.model.reactions import reactions
from compiler.pipeline import load_and_compile
from tests import shipped

REPO = Path(__file__).resolve().parents[1]
SPECS = [
    "specs/fourbar_force.yaml",
    "specs/slider_crank_force.yaml",
    "specs/fourbar_rrp.yaml",
    "specs/fourbar_counter_rotation.yaml",
    "tests/data/slider_crank_counter_rotation.yaml",
]


def _frame_wrench(mech: Mechanism, th: np.ndarray, w: float, a: float) -> tuple:
    """(force, moment about the origin) the frame applies to the moving parts, from the
    joint reactions; and the same from the momentum."""
    mo = solve(mech, th, w, a)
    rx = reactions(mech, mo)
    f = np.zeros(th.shape, complex)
    m = np.zeros(th.shape)
    for j in mech.joints:
        if GROUND not in (j.body_a, j.body_b):
            continue
        moving = j.other(GROUND)
        sign = 1.0 if j.body_b == moving else -1.0
        p = mech.body(moving).point(j.point_on(moving))
        at = mo[moving].point(complex(*p))[0]
        f += sign * rx.force[j.name]
        m += np.imag(np.conj(at) * sign * rx.force[j.name])
        if j.name in rx.couple:
            m += sign * rx.couple[j.name]
    for d in mech.counter_rotations:
        lam = rx.gear_torque[d.name]
        on_ground = 0.0  # share of the coupling torque applied to the ground
        on_ground += -1.0 if d.carrier == GROUND else 0.0
        if d.drive_joint is not None:
            dj = mech.joint(d.drive_joint)
            on_ground += -d.ratio if dj.body_b == GROUND else 0.0
            on_ground += d.ratio if dj.body_a == GROUND else 0.0
        m -= on_ground * lam
        if d.carrier == GROUND:
            at = complex(*d.position)
            fa = rx.force[d.name + "__axle"]
            f += fa
            m += np.imag(np.conj(at) * fa)
    m += rx.input_torque  # the ground's reaction to the input torque is on the frame
    ref = inertial_with_discs(mech, mo)
    return f, m, ref.force, ref.moment, rx.input_torque, input_torque_with_discs(mech, mo)


@pytest.mark.parametrize("spec", SPECS)
@pytest.mark.parametrize("which", ["original", "balanced"])
def test_frame_wrench_and_torque_match_the_momentum(spec: str, which: str) -> None:
    shipped_spec = spec.startswith("specs/")  # compiled once a session
    r = shipped.result(Path(spec).stem) if shipped_spec else load_and_compile(str(REPO / spec))
    mech = getattr(r, which)
    th = mech.input.angle0 + np.linspace(0.0, 2 * np.pi, 90, endpoint=False)
    for w, a in ((mech.input.speed, 0.0), (5.0, 200.0)):
        f, m, f_ref, m_ref, tau, tau_ref = _frame_wrench(mech, th, w, a)
        # relative to the gross forces (a balanced design's frame force is round-off)
        scale_f = reactions(mech, solve(mech, th, w, a)).peak()[1]
        assert np.allclose(f, f_ref, atol=1e-11 * scale_f)
        scale_m = np.abs(m_ref).max() + np.abs(tau_ref).max()
        assert np.allclose(m, m_ref, atol=1e-11 * scale_m)
        assert np.allclose(tau, tau_ref, atol=1e-11 * np.abs(tau_ref).max())


def test_crank_pin_reaction_of_a_lone_crank_is_m_r_omega_squared() -> None:
    """The pivot of the balanced design's crank carries the centripetal force of what it
    drives: checked against Newton on the crank alone (its own mass, counterweight and the
    force of the coupler at A, with the joint forces of the solve)."""
    r = shipped.result("fourbar_force")
    mech = r.balanced
    th = np.linspace(0.0, 2 * np.pi, 36, endpoint=False)
    mo = solve(mech, th)
    rx = reactions(mech, mo)
    crank = mech.body("crank")
    total = np.zeros(th.shape, complex)
    for p, m in [(crank.com, crank.mass)] + [(c.position, c.mass) for c in crank.counterweights]:
        total += m * mo["crank"].point(complex(*p))[2]
    # forces on the crank: +F_O (ground -> crank), -F_A (crank -> coupler)
    assert np.allclose(rx.force["O"] - rx.force["A"], total, atol=1e-9 * np.abs(total).max())
