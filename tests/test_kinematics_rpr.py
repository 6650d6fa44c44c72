"""The RPR group (two links joined by a prismatic joint, each pinned to a known body):
positions against the closure residual and a closed form, velocities and accelerations
against finite differences, its assembly modes and its design errors."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.errors import DesignError
from compiler.kinematics import AssemblyFailure, solve
from compiler.kinematics.groups import GROUPS, joint_gap
from compiler.passes.assembly import check_motion
from tests.builders import slotted_lever

TH = np.linspace(0, 2 * np.pi, 1441)[:-1]


def test_topology_finds_the_rpr_group() -> None:
    m = slotted_lever()
    assert [(d.kind, d.middle) for d in m.dyads] == [("RPR", "slide")]
    m.verify()


@pytest.mark.parametrize("offset,axis,side", [(0.0, 0.0, 1), (0.012, 0.3, 1), (0.012, 0.3, -1)])
def test_positions_close_every_joint(offset: float, axis: float, side: int) -> None:
    m = slotted_lever(offset=offset, axis=axis, side=side)
    mo = solve(m, TH)
    for j in m.joints:
        assert np.max(joint_gap(m, mo, j.name)) < 1e-14, j.name
    d = m.dyads[0]
    assert np.max(GROUPS["RPR"].closure(m, d, mo)) < 1e-14
    # the slide coordinate is the sleeve's point S along the lever's guide from G
    s = mo.slider["slide"][0]
    lever = mo["lever"]
    g = lever.point(0.05 + offset * 1j)[0]
    sp = mo["sleeve"].point(0j)[0]
    assert np.max(np.abs(g + s * np.exp(1j * (lever.angle + axis)) - sp)) < 1e-14
    # mode: the slider's pin A lies ahead (side +1) or behind (-1) of the foot of the
    # perpendicular from C along the guide
    a = mo["crank"].point(0.1 + 0j)[0]
    c = 0.25
    along = np.real((a - c) * np.exp(-1j * (lever.angle + axis)))
    assert np.all(side * along > 0)


def test_inline_guide_closed_form() -> None:
    """An in-line guide through C: the lever points from C at A, and the distance |A - C|
    is the slide coordinate plus the fixed parts of e."""
    m = slotted_lever(pin=(0.01, 0.0))
    mo = solve(m, TH)
    a = 0.1 * np.exp(1j * TH)
    c = 0.25
    ang = np.angle(a - c)
    assert np.max(np.abs(np.angle(np.exp(1j * (mo["lever"].angle - ang))))) < 1e-13
    # e = G + (A_sleeve - S) - C = 0.05 + 0.01 in the lever frame
    s_ref = np.abs(a - c) - 0.06
    assert np.max(np.abs(mo.slider["slide"][0] - s_ref)) < 1e-14


@pytest.mark.parametrize("offset,axis", [(0.0, 0.0), (0.012, 0.3)])
def test_velocities_and_accelerations_are_derivatives(offset: float, axis: float) -> None:
    m = slotted_lever(offset=offset, axis=axis)
    w = m.input.speed
    h = 1e-5
    mo, mp, mm = solve(m, TH), solve(m, TH + h), solve(m, TH - h)
    for body in ("lever", "sleeve"):
        p = 0.05 + 0.02j
        x, v, a = mo[body].point(p)
        xp, xm = mp[body].point(p)[0], mm[body].point(p)[0]
        assert np.max(np.abs(v - (xp - xm) / (2 * h) * w)) < 1e-6 * np.max(np.abs(v))
        assert np.max(np.abs(a - (xp - 2 * x + xm) / h**2 * w**2)) < 1e-3 * np.max(np.abs(a))
        ang = mo[body].angle
        dang = np.angle(np.exp(1j * (mp[body].angle - mm[body].angle)))
        assert np.max(np.abs(mo[body].omega - dang / (2 * h) * w)) < 1e-6 * np.max(
            np.abs(mo[body].omega)
        )
        dd = np.angle(np.exp(1j * (mp[body].angle - ang))) - np.angle(
            np.exp(1j * (ang - mm[body].angle))
        )
        assert np.max(np.abs(mo[body].alpha - dd / h**2 * w**2)) < 1e-3 * np.max(
            np.abs(mo[body].alpha)
        )
    s, sd, sdd = mo.slider["slide"]
    sp, sm = mp.slider["slide"][0], mm.slider["slide"][0]
    assert np.max(np.abs(sd - (sp - sm) / (2 * h) * w)) < 1e-6 * np.max(np.abs(sd))
    assert np.max(np.abs(sdd - (sp - 2 * s + sm) / h**2 * w**2)) < 1e-3 * np.max(np.abs(sdd))


def test_guide_offset_beyond_reach_is_a_located_error() -> None:
    """A guide offset larger than the closest approach of A to C: the group cannot close
    for some crank angles (the design error names the joint, the pins and the offset)."""
    m = slotted_lever(offset=0.18, angle0=np.pi)  # offset 0.18 + 0.02 (pin) > 0.25 - 0.1
    with pytest.raises(AssemblyFailure):
        solve(m, TH)
    with pytest.raises(DesignError) as e:
        check_motion(m)
    msg = str(e.value)
    assert "prismatic joint slide" in msg and "offset" in msg and "0.2 m" in msg, msg


def test_conditioning_vanishes_at_the_closest_approach() -> None:
    """Conditioning |Re(w conj u)|/|w|: for an in-line guide it is 1 (the leg is never
    singular); with an offset h it is sqrt(1 - h^2/|D|^2)."""
    mo = solve(slotted_lever(pin=(0.01, 0.0)), TH)
    assert np.allclose(mo.conditioning["slide"], 1.0, atol=1e-14, rtol=0)
    m = slotted_lever(offset=0.012)
    mo = solve(m, TH)
    dist = np.abs(mo["crank"].point(0.1 + 0j)[0] - 0.25)
    e_im = 0.012 + 0.02  # the guide's offset from C plus the sleeve pin's offset from S
    assert np.max(np.abs(mo.conditioning["slide"] - np.sqrt(1 - e_im**2 / dist**2))) < 1e-13


def test_a_spec_with_an_rpr_group_assembles_and_the_balancing_model_refuses_it() -> None:
    """The topology and assembly passes take the RPR group from a spec; the complex-form
    balancing model has no RPR group yet: a located design error, not a crash."""
    from pathlib import Path

    from compiler.pipeline import compile_spec
    from compiler.spec.loader import load_spec

    path = Path(__file__).parent / "data" / "slotted_lever.yaml"
    spec = load_spec(str(path))
    with pytest.raises(DesignError) as e:
        compile_spec(spec)
    msg = str(e.value)
    line = (
        path.read_text(encoding="utf-8")
        .splitlines()
        .index("    slide: {type: prismatic, connects: [lever.G, sleeve.S], axis: 0 deg}")
        + 1
    )
    assert msg.startswith(f"{path}:{line}:"), msg
    assert "mechanism.joints.slide: the RPR group closed at the prismatic joint slide" in msg
