"""Spec paths (`mechanism.bodies.coupler.points.B`, `balance.group.alpha`, `...points.B.0`)
into a spec's plain data: resolving them, and writing a study point's values into a copy.

Values are written in SI (a plain number in a spec is SI, docs/spec.md), so the spec with
the values replaced goes through the same schema, reference checks and lowering as any
spec (compiler.spec.loader.load_data): a value the spec forbids is that point's reason.
"""

from __future__ import annotations

import copy
import math
from typing import Any

Target = tuple[str, Any]  # ("point" | "number", the spec's value there)


def _parts(path: str) -> list[str]:
    return path.split(".")


def _step(node: Any, part: str) -> tuple[bool, Any]:
    if isinstance(node, dict):
        return (part in node), node.get(part)
    if isinstance(node, list) and part.isdigit() and int(part) < len(node):
        return True, node[int(part)]
    return False, None


def _is_number(v: Any) -> bool:
    from compiler.spec.units import QuantityError, dimension_of, parse_number

    if isinstance(v, bool):
        return False
    if isinstance(v, int | float):
        return True
    if isinstance(v, str):
        bits = v.split(None, 1)
        if len(bits) == 2 and dimension_of(bits[1].strip()) is not None:
            try:
                parse_number(float(bits[0]))
            except (QuantityError, ValueError):
                return False
            return True
    return False


def resolve(data: Any, path: str) -> Target | str:
    """What `path` names in the spec data, or a message saying why it names nothing."""
    node = data
    done: list[str] = []
    for part in _parts(path):
        ok, node = _step(node, part)
        if not ok:
            at = ".".join(done) or "the spec"
            return f"{path!r}: {at} has no {part!r}"
        done.append(part)
    if isinstance(node, list) and len(node) == 2 and all(_is_number(v) for v in node):
        return ("point", node)
    if _is_number(node):
        return ("number", node)
    return f"{path!r} names neither a number nor a point of the spec"


def _si(v: Any) -> float:
    from compiler.spec.units import parse_quantity

    if isinstance(v, int | float):
        return float(v)
    unit = v.split(None, 1)[1]
    from compiler.spec.units import dimension_of

    dim = dimension_of(unit.strip())
    assert dim is not None
    return parse_quantity(v, dim)


def apply(data: Any, values: dict[str, float]) -> Any:
    """A deep copy of `data` with each path's value replaced (SI). A point takes the value
    as its distance from its body's origin, along its direction in the spec (along x if
    the spec's point is the origin)."""
    out = copy.deepcopy(data)
    for path, value in values.items():
        parts = _parts(path)
        parent = out
        for part in parts[:-1]:
            parent = parent[int(part)] if isinstance(parent, list) else parent[part]
        key: Any = int(parts[-1]) if isinstance(parent, list) else parts[-1]
        old = parent[key]
        if isinstance(old, list):
            x, y = _si(old[0]), _si(old[1])
            r = math.hypot(x, y)
            c, s = (x / r, y / r) if r > 0 else (1.0, 0.0)
            parent[key] = [value * c, value * s]
        else:
            parent[key] = float(value)
    return out
