"""Emitters: one module per artifact; `artifacts` renders all of them in memory."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from compiler.pipeline import AnyResult, ArmCompileResult

# the artifacts of a two-stage design; a strategy with more design stages emits one
# SDFormat model per stage (`<stage>.sdf`, compiler/ir/stages.py), original first
ARTIFACTS = ("original.sdf", "balanced.sdf", "plant.py", "derivation.tex", "design.json")


def artifacts(result: AnyResult) -> dict[str, str]:
    """Every compiled output, by file name, rendered in memory (nothing written)."""
    from compiler.pipeline import ArmCompileResult

    if isinstance(result, ArmCompileResult):
        return arm_artifacts(result)
    from compiler.emit.design_json import render_design
    from compiler.emit.latex import render_derivation
    from compiler.emit.plant import render_plant
    from compiler.emit.sdf import render_sdf

    out = {
        s.file: render_sdf(s.mechanism, s.name, result.simulation.model(s.name).efforts())
        for s in result.stages
    }
    return out | {
        "plant.py": render_plant(result),
        "derivation.tex": render_derivation(result),
        "design.json": render_design(result),
    }


def arm_artifacts(result: ArmCompileResult) -> dict[str, str]:
    """A serial arm's outputs: the same five files (per-kind emitters and templates)."""
    from compiler.emit.arm_design_json import render_arm_design
    from compiler.emit.arm_latex import render_arm_derivation
    from compiler.emit.plant import render_arm_plant
    from compiler.emit.sdf import render_system

    return {
        "original.sdf": render_system(result.original, "original"),
        "balanced.sdf": render_system(result.balanced, "balanced"),
        "plant.py": render_arm_plant(result),
        "derivation.tex": render_arm_derivation(result),
        "design.json": render_arm_design(result),
    }
