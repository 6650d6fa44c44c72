"""plant.py of a serial arm: a standalone pydrake script (templates/arm_plant.py.j2) that
steps one joint of both arms under independent PD loops per joint."""

from __future__ import annotations

from typing import TYPE_CHECKING

from compiler.emit.escape import fmt
from compiler.emit.templates import render

if TYPE_CHECKING:
    from compiler.pipeline import ArmCompileResult

BANDWIDTH = 12.0  # rad/s of every joint's loop (about 2 Hz)


def render_arm_plant(result: ArmCompileResult) -> str:
    dec = result.state.need_decoupling()
    arm = result.spec.arm
    v = result.spec.verify
    return render(
        "arm_plant.py.j2",
        arm=arm.name,
        joints=arm.joints,
        gravity=tuple(float(g) for g in arm.gravity),
        k=tuple(float(fmt(k)) for k in dec.k_values),
        loads=tuple(float(fmt(x)) if x else 0.0 for x in dec.loads),
        bandwidth=BANDWIDTH,
        step_joint=arm.joints[v.step_joint],
        step=v.step,
        duration=v.duration,
        time_step=v.time_step,
    )
