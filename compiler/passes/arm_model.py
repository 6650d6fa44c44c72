"""Pass: the dynamic model M(q) q'' + v(q, q') + g(q) = u of a serial arm (eq. 1).

The arm is lowered with its discs (compiler.passes.arm_structure) and handed to the
spatial back end with every inertial parameter a symbol, numbered as in the paper: link i
(the link with its counterweights, lumped) has mass m_i, centre of mass (x_i, y_i, z_i) in
DH frame i and principal inertias J_{x_i}, J_{y_i}, J_{z_i}; the discs follow as bodies
n+1, n+2, ... (mass and J's). The geometry stays numeric. M and g come out as coefficient
maps by kinematic monomial (compiler.symbolic.coefficients), the form every later
condition is read from; v is the Christoffel form of M (spatial back end), so v' = 0 is
the statement that M' is constant.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import sympy as sp

from compiler.ir.arm import SerialArm
from compiler.ir.multibody import Inertia
from compiler.model.spatial import spatial_model
from compiler.passes.arm_state import ArmState
from compiler.passes.arm_structure import LinkMass, build_system
from compiler.symbolic.arm import ArmSymbol, SymbolicArm
from compiler.symbolic.coefficients import coefficient_map, kinematic_indices

_LINK_FIELDS = (
    ("mass", "m_{%d}", "mass of link %s (with its counterweights)", "kg"),
    ("com.x", "x_{%d}", "centre of mass of link %s, x in its DH frame", "m"),
    ("com.y", "y_{%d}", "centre of mass of link %s, y in its DH frame", "m"),
    ("com.z", "z_{%d}", "centre of mass of link %s, z in its DH frame", "m"),
    ("inertia.ixx", "J_{x_{%d}}", "principal inertia of link %s about x", "kg m^2"),
    ("inertia.iyy", "J_{y_{%d}}", "principal inertia of link %s about y", "kg m^2"),
    ("inertia.izz", "J_{z_{%d}}", "principal inertia of link %s about z", "kg m^2"),
)
_POSED_FIELDS = tuple(  # a link given by pose: its frame is not a DH frame
    (f, t, m.replace("its DH frame", "its frame"), u) for f, t, m, u in _LINK_FIELDS
)
_DISC_FIELDS = (
    ("mass", "m_{%d}", "mass of disc %s", "kg"),
    ("inertia.ixx", "J_{x_{%d}}", "transverse inertia of disc %s about x", "kg m^2"),
    ("inertia.iyy", "J_{y_{%d}}", "transverse inertia of disc %s about y", "kg m^2"),
    ("inertia.izz", "J_{z_{%d}}", "axial inertia of disc %s", "kg m^2"),
)


def arm_symbols(arm: SerialArm) -> tuple[ArmSymbol, ...]:
    out = []
    bodies: list[tuple[str, tuple[tuple[str, str, str, str], ...]]]
    bodies = [(lk.name, _LINK_FIELDS if lk.dh else _POSED_FIELDS) for lk in arm.links]
    bodies += [(d.name, _DISC_FIELDS) for d in arm.discs]
    for i, (body, fields) in enumerate(bodies, start=1):
        for fld, tex, meaning, unit in fields:
            name = fld.split(".")[-1].replace("ixx", "Jx").replace("iyy", "Jy").replace("mass", "m")
            name = name.replace("izz", "Jz")
            sym = sp.Symbol(f"{name}_{i}", real=True, positive=not fld.startswith("com."))
            out.append(ArmSymbol(sym, tex % i, meaning % body, unit, body, fld))
    return tuple(out)


def lumped_placeholder(arm: SerialArm) -> dict[str, LinkMass]:
    """The lumped links' numbers (principal axes: no products of inertia); the symbolic
    fields replace them, so only the zero products matter."""
    return {lk.name: LinkMass(lk.mass, lk.com, Inertia(*lk.moments)) for lk in arm.links}


@dataclass(frozen=True)
class ArmModelPass:
    name: str = "arm-model"

    def apply(self, state: ArmState) -> ArmState:
        t0 = time.perf_counter()
        arm = state.spec.arm
        arm.verify()
        system = build_system(arm, arm.name, lumped_placeholder(arm))
        symbols = arm_symbols(arm)
        sm = spatial_model(system, {f"{s.body}.{s.field}": s.symbol for s in symbols})
        kin = kinematic_indices(sm)
        M = sm.mass_matrix_poly
        mass = tuple(tuple(coefficient_map(x, kin) for x in row) for row in M)
        gravity = tuple(coefficient_map(x, kin) for x in sm.gravity_poly)
        model = SymbolicArm(
            model=sm,
            symbols=symbols,
            joints=arm.joints,
            moving=tuple(j.name for j in system.moving_joints),
            kin=tuple(kin),
            mass=mass,
            gravity=gravity,
        )
        seconds = {**state.seconds, self.name: time.perf_counter() - t0}
        return replace(state, model=model, seconds=seconds)
