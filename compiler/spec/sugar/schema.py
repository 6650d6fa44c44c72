"""The JSON Schema of the shorthands (`mechanism.legs`), added to the spec's generated
schema (compiler/spec/schema.py) so that editors accept them. The shapes only: the
expansion checks the rest (compiler/spec/sugar/legs.py)."""

from __future__ import annotations

from typing import Any

_NAMES = {"pattern": "^[A-Za-z_][A-Za-z0-9_]*$", "maxLength": 64}


def _map(values: Any, description: str) -> dict[str, Any]:
    return {
        "type": "object",
        "propertyNames": dict(_NAMES),
        "additionalProperties": values,
        "description": description,
    }


def legs_schema(joint: Any, assembly: Any) -> dict[str, Any]:
    repeat = {
        "type": "object",
        "additionalProperties": False,
        "description": "count legs at angles (one per leg), or at start + k step",
        "properties": {
            "count": {"type": "integer", "minimum": 1, "maximum": 64},
            "angles": {"type": "array", "minItems": 1, "maxItems": 64},
            "step": {"description": "angle between consecutive legs"},
            "start": {"description": "angle of leg 1 with step (default 0 deg)"},
            "about": {"description": "[x, y], or {body: [x, y]}: the centre of the rotation"},
        },
    }
    return {
        "type": "object",
        "additionalProperties": False,
        "required": ["repeat"],
        "description": "a leg written once and repeated about an axis (docs/spec.md, Legs)",
        "properties": {
            "repeat": repeat,
            "points": _map(
                _map({"type": "array", "minItems": 2, "maxItems": 2}, "points"),
                "points of the shared bodies, by body, in the frame of the leg at angle 0",
            ),
            "bodies": _map({"$ref": "#/$defs/BodySpec"}, "the leg's bodies (suffixed 1, 2, ...)"),
            "joints": _map(joint, "the leg's joints (suffixed 1, 2, ...)"),
            "assembly": _map(assembly, "the leg's assembly choices"),
            "overrides": {
                "type": "object",
                "propertyNames": {"pattern": "^[1-9][0-9]*$"},
                "additionalProperties": {"type": "object"},
                "description": "by leg number: mappings merged into that leg's bodies, "
                "points or joints",
            },
        },
    }


def with_legs(defs: dict[str, Any]) -> None:
    """`mechanism.legs` in the planar linkage's schema; `joints` may then come from it."""
    pl = defs["PlanarLinkage"]
    props = pl["properties"]
    joint = props["joints"]["additionalProperties"]
    assembly = props["assembly"]["additionalProperties"]
    props["legs"] = legs_schema(joint, assembly)
    pl["required"] = [k for k in pl["required"] if k != "joints"]
    pl["anyOf"] = [{"required": ["joints"]}, {"required": ["legs"]}]
