"""The 3-RPR idler-loop robot's models in Drake: from the SDFormat files alone, the
balanced robot's linear and angular momentum vanish at random configurations near the
initial pose and random leg velocities (below 1e-9 of the original's); the counterweight
stage cancels the linear momentum only."""

from __future__ import annotations

import math

import numpy as np
import pytest

from compiler.emit.sdf import render_system
from compiler.robots.idler_loop import balance, inverse, paper_robot, random_states
from compiler.robots.idler_model import STAGES, build_system, slide_joints

pytest.importorskip("pydrake")

# at phi = 0 the legs of this robot (base and platform similar triangles, parallel sides)
# meet at one point: a singular configuration; the checks start at 15 deg
P0, PHI0 = 0.05 + 0j, math.radians(15)  # the trajectory below starts here
DISC_MASS = 0.1


def _files() -> dict[str, str]:
    from dataclasses import replace

    robot = replace(paper_robot(r1=0.5, rcw2=1.5), disc_mass=DISC_MASS)
    values = balance(robot, P0, PHI0).values
    return {
        s: render_system(build_system(robot, P0, PHI0, s, values, DISC_MASS), s) for s in STAGES
    }, robot


def test_momentum_from_the_files_at_random_states() -> None:
    from compiler.verify.file_check import FileModel

    files, robot = _files()
    models = {s: FileModel(t, slide_joints()) for s, t in files.items()}
    k0 = inverse(robot, random_states(P0, PHI0, 1, 0, spread=0.0, twist=0.0))
    st = random_states(P0, PHI0, 24, seed=2024, spread=0.01, twist=1.0)
    k = inverse(robot, st)
    peaks = {s: [0.0, 0.0] for s in STAGES}
    rng = np.random.default_rng(5)
    for n in range(24):
        target = k.rho[n] - k0.rho[0]  # slide travel from the initial pose
        v_in = k.rhod[n]
        a_in = rng.standard_normal(3)
        for s, fm in models.items():
            lc = fm.closure
            q = lc.walk(np.zeros(fm.plant.num_positions()), target)
            qs, v, vd, *_ = lc.state(q, target, v_in, a_in)
            lin, ang, _, _ = fm.momentum(qs[None], v[None], vd[None])
            peaks[s][0] = max(peaks[s][0], float(np.linalg.norm(lin[0])))
            peaks[s][1] = max(peaks[s][1], float(np.linalg.norm(ang[0])))
    lo, ho = peaks["original"]
    assert lo > 0.1 and ho > 0.01
    lc_, hc = peaks["counterweights"]
    assert lc_ < 1e-9 * lo and hc > ho  # counterweights: force balanced, moment larger
    lb, hb = peaks["balanced"]
    assert lb < 1e-9 * lo
    assert hb < 1e-9 * ho


def test_shaking_along_the_trajectory_from_the_files() -> None:
    """Figs. 12's three curves, from the files: the paper's line (x 0.05 -> 0.2 m in
    0.25 s) with the rotation shifted to 15 -> 45 deg (at 0 deg the legs are singular)."""
    import math

    from compiler.robots.trajectory import leg_accelerations, line_with_rotation
    from compiler.verify.file_check import FileModel

    files, robot = _files()
    models = {s: FileModel(t, slide_joints()) for s, t in files.items()}
    tr = line_with_rotation(0.05 + 0j, 0.2 + 0j, math.radians(15), math.radians(45), 0.25)
    t = np.linspace(0.0, 0.25, 60)
    st, pdd, phidd = tr.sample(t)
    k = inverse(robot, st)
    acc = leg_accelerations(robot, st, pdd, phidd)
    k0 = inverse(robot, random_states(P0, PHI0, 1, 0, spread=0.0, twist=0.0))
    peaks = {}
    for s, fm in models.items():
        q = np.zeros(fm.plant.num_positions())
        f_peak = m_peak = 0.0
        for n in range(t.size):
            target = k.rho[n] - k0.rho[0]
            q = fm.closure.walk(q, target)
            qs, v, vd, *_ = fm.closure.state(q, target, k.rhod[n], acc[n])
            _, _, dlin, dang = fm.momentum(qs[None], v[None], vd[None])
            f_peak = max(f_peak, float(np.linalg.norm(dlin[0])))
            m_peak = max(m_peak, float(abs(dang[0, 2])))
            q = qs
        peaks[s] = (f_peak, m_peak)
    fo, mo = peaks["original"]
    assert fo > 1.0 and mo > 0.1
    assert peaks["counterweights"][0] < 1e-9 * fo and peaks["counterweights"][1] > mo
    assert peaks["balanced"][0] < 1e-9 * fo and peaks["balanced"][1] < 1e-9 * mo
