"""SDFormat emitter: formats a `MultibodySystem` as one Drake-loadable model.

The model (bodies posed at the reference configuration, the spanning tree, couplings and
loop closures) is built by the lowering pass (`compiler.passes.lowering`) or directly in
the multibody IR; this module only prints it. Links are posed in the model frame (strict
parsing rejects `initial_position`), so all joint positions zero is the reference
configuration; the world is joined by the system's own joints (parent `world`). Loops are
closed by `drake:ball_constraint`s and gears by `drake:mimic`, both enforced only by a
discrete SAP plant. An unactuated joint gets effort 0 (Drake makes an actuator of every
joint whose effort is absent or negative).
"""

from __future__ import annotations

from collections.abc import Mapping

from compiler.emit.templates import render
from compiler.ir.mechanism import Mechanism
from compiler.ir.multibody import MultibodySystem

_SDF_KIND = {"revolute": "revolute", "prismatic": "prismatic", "weld": "fixed"}


def render_system(system: MultibodySystem, model_name: str) -> str:
    """SDFormat 1.9 text of `system`, loadable under Drake's strict parsing."""
    system.verify()
    return render(
        "model.sdf.j2",
        model_name=model_name,
        links=system.bodies,
        joints=[(j, _SDF_KIND[j.kind], system.coupling_of(j.name)) for j in system.joints],
        constraints=system.loop_closures,
    )


def render_sdf(mech: Mechanism, model_name: str, efforts: Mapping[str, float] | None = None) -> str:
    """SDFormat 1.9 text of the planar mechanism `mech` (lowered first, its actuators'
    effort limits `efforts` as the simulation pass chose them)."""
    from compiler.passes.lowering import lower

    return render_system(lower(mech, efforts), model_name)
