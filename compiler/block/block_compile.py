"""Compile a Scott-Russell block spec (compiler/spec/block.py): the balancing from the
momentum (compiler/block/scott_russell_block.py), the two design stages as multibody
models, the crank's tabulated drive over one turn, and the conventional solution of the
same slider-crank with a != 0 (strategy counter-rotations, compiled by the linkage
pipeline) for the comparison.

The model: ground -> crank (revolute O, the actuated input) -> rod (revolute A), ground ->
slider (prismatic guide along x through O), cut at B (ball constraint rod end - slider).
The rod's relative angle is coupled to the crank's by `drake:mimic` (A = -2 O: the
isosceles linkage's own relation, exact for a = 0 and l_AB = l_BC), so that the closure is
well posed through the change points at 90 and 270 deg where the two assembly branches of
the slider-crank meet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from compiler.block.scott_russell_block import BlockDesignError, ScottRussell, balance
from compiler.ir import names
from compiler.ir.multibody import MbJoint, MultibodySystem
from compiler.ir.multibody_builder import SystemBuilder
from compiler.spec.block import BlockSpecV1, LoadedBlock

STAGES = ("original", "balanced")


@dataclass(frozen=True)
class CompiledBlock:
    loaded: LoadedBlock
    block: ScottRussell
    values: dict[str, float]
    systems: dict[str, MultibodySystem]
    t: np.ndarray
    q: np.ndarray  # (n, 1) crank travel from its initial angle
    v: np.ndarray
    a: np.ndarray
    conventional: dict[str, Any] | None


def _spec(lr: LoadedBlock) -> BlockSpecV1:
    assert isinstance(lr.spec, BlockSpecV1)
    return lr.spec


def _system(
    sr: ScottRussell, theta0: float, rod_inertia: float, cws: dict[str, float] | None, name: str
) -> MultibodySystem:
    ll = sr.length
    a = ll * complex(math.cos(theta0), math.sin(theta0))
    model = SystemBuilder(name)
    (m1, m2, m3), (r1, r2) = sr.m, sr.r
    model.link("crank", 0j, theta0, m1, (r1 * ll, 0.0), sr.i_s1)
    model.joint(MbJoint("O", "revolute", "ground", "crank", effort_limit=1000.0))
    model.link("rod", a, -theta0, m2, (r2 * ll, 0.0), rod_inertia)
    model.joint(MbJoint("A", "revolute", "crank", "rod"))
    x_b = 2 * ll * math.cos(theta0)
    model.link("slider", complex(x_b), 0.0, m3, (0.0, 0.0), 0.0)
    model.joint(MbJoint("guide", "prismatic", "ground", "slider", axis=(1.0, 0.0, 0.0)))
    if cws is not None:
        for carrier, pos, yaw, mass in (
            (
                "crank",
                sr.rcw[0] * ll * complex(math.cos(theta0), math.sin(theta0)),
                theta0,
                cws["m_cw1"],
            ),
            (
                "rod",
                a + sr.rcw[1] * ll * complex(math.cos(theta0), -math.sin(theta0)),
                -theta0,
                cws["m_cw2"],
            ),
        ):
            model.counterweight(names.counterweight_link(carrier, 0), carrier, pos, yaw, mass)
    model.coupling("A", "O", -2.0)
    model.closure("B", "rod", complex(ll), "slider", 0j)
    return model.build()


def _conventional(lr: LoadedBlock) -> dict[str, Any] | None:
    spec = _spec(lr)
    cmp = spec.balance.compare
    if cmp is None:
        return None
    from compiler.pipeline import CompileResult, compile_spec
    from compiler.spec.loader import load_text
    from compiler.spec.units import si_record

    b = spec.block
    ll = b.length
    text = f"""spec_version: 1
name: {spec.name}_conventional
description: the same slider-crank with the guide offset (a != 0), conventional balancing
mechanism:
  kind: planar-linkage
  bodies:
    ground:
      points: {{O: [0, 0], G: [0, {cmp.offset!r}]}}
    crank:
      mass: {b.crank.mass!r}
      com: [{b.crank.com * ll!r}, 0]
      inertia: {b.crank.inertia or 0.0!r}
      points: {{O: [0, 0], A: [{ll!r}, 0]}}
    rod:
      mass: {b.rod.mass!r}
      com: [{b.rod.com * cmp.rod_length!r}, 0]
      inertia: {cmp.rod_inertia!r}
      points: {{A: [0, 0], B: [{cmp.rod_length!r}, 0]}}
    slider:
      mass: {b.slider.mass!r}
      com: [0, 0]
      inertia: {b.slider.inertia!r}
      points: {{B: [0, 0]}}
  joints:
    O: {{type: revolute, connects: [ground.O, crank.O]}}
    A: {{type: revolute, connects: [crank.A, rod.A]}}
    B: {{type: revolute, connects: [rod.B, slider.B]}}
    guide: {{type: prismatic, connects: [ground.G, slider.B], axis: 0}}
  assembly:
    B: {{along_guide: ahead}}
  input: {{joint: O, angle: {b.input.angle!r}, speed: {b.input.speed!r}}}
balance:
  strategy: counter-rotations
  disc_mass: {cmp.disc_mass!r}
  counterweights:
    crank: {{radius: {abs(spec.balance.counterweights.crank) * ll!r}}}
    rod: {{radius: {abs(spec.balance.counterweights.rod) * cmp.rod_length!r}}}
"""
    with si_record():  # the text above is the compiler's own, in SI
        r = compile_spec(load_text(text, f"{lr.file} (balance.compare)"))
    assert isinstance(r, CompileResult)  # a planar-linkage spec
    m = r.balanced
    return {
        "offset": cmp.offset,
        "rod_length": cmp.rod_length,
        "counterweights": [{"body": c.body, "mass": c.mass} for c in m.counterweights],
        "counter_rotations": [
            {
                "disc": d.name,
                "carrier": d.carrier,
                "driver_joint": d.drive_joint,
                "ratio": d.ratio,
                "axial_inertia": d.inertia,
            }
            for d in m.counter_rotations
        ],
        "gear_pairs": sum(
            0 if d.ratio == 1.0 else 1 if d.ratio < 0 else 2 for d in m.counter_rotations
        ),
        "added_mass": sum(c.mass for c in m.counterweights)
        + sum(d.mass for d in m.counter_rotations),
        "added_inertia": sum(d.inertia for d in m.counter_rotations),
    }


def compile_block(lr: LoadedBlock) -> CompiledBlock:
    spec = _spec(lr)
    b = spec.block
    sr = ScottRussell(
        b.length,
        (b.crank.mass, b.rod.mass, b.slider.mass),
        b.crank.inertia or 0.0,
        (b.crank.com, b.rod.com),
        (spec.balance.counterweights.crank, spec.balance.counterweights.rod),
    )
    try:
        raw = balance(sr)
    except BlockDesignError as e:
        key = str(e).split(" ", 1)[0]
        fld = {"m_cw1": "balance.counterweights.crank", "m_cw2": "balance.counterweights.rod"}
        raise lr.error(fld.get(key, "block.rod"), str(e)) from None
    values = {k: 0.0 if abs(v) < 1e-13 else float(f"{v:.12g}") for k, v in raw.items()}
    bare = b.rod.inertia
    if bare is not None and values["I_S2"] < bare:
        raise lr.error(
            "block.rod.inertia",
            f"the inertia condition needs the rod's inertia {values['I_S2']:.6g} kg m^2, less "
            f"than the bare rod's {bare:.6g}: no rod realises it; move the crank's "
            "counterweight closer to A (balance.counterweights.crank) or lighten the crank",
        )
    theta0 = b.input.angle
    original = _system(sr, theta0, bare if bare is not None else values["I_S2"], None, "original")
    balanced = _system(sr, theta0, values["I_S2"], values, "balanced")
    # one full crank turn from rest to rest under the fifth-order law of eq. (71), in the
    # time of one turn at the spec's speed: at constant speed the unbalanced block's
    # angular momentum K w is constant (its shaking moment vanishes), so the drive
    # accelerates the crank to show the moment the inertia condition cancels
    n = spec.verify.samples
    w = b.input.speed
    tf = 2 * math.pi / abs(w)
    t = np.linspace(0.0, tf, n + 1)
    tau = t / tf
    turn = math.copysign(2 * math.pi, w)
    q = turn * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)
    v = turn * (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / tf
    acc = turn * (60 * tau - 180 * tau**2 + 120 * tau**3) / tf**2

    def r12(a: np.ndarray) -> np.ndarray:
        return np.vectorize(lambda x: 0.0 if abs(x) < 1e-15 else float(f"{x:.12g}"))(a)

    return CompiledBlock(
        lr,
        sr,
        values,
        {"original": original, "balanced": balanced},
        r12(t),
        r12(q)[:, None],
        r12(v)[:, None],
        r12(acc)[:, None],
        _conventional(lr),
    )
