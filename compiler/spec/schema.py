"""JSON Schema of the spec format, generated from the pydantic models.

`specs/schema.json` is this schema, committed so that editors can complete and check
specs (`# yaml-language-server: $schema=../specs/schema.json`); a test keeps the
committed file equal to the generated one. Regenerate it with

    python -m compiler.spec.schema            # writes specs/schema.json
    python -m compiler.spec.schema --check    # exit 1 if the committed file is stale

The schema checks the shape of a spec (keys, types, units, bounds). References between
sections (a joint naming a body's point, ...) are checked only by the compiler. It covers
every document format (compiler.documents): a spec is one of a mechanism spec (`mechanism:`)
and a Scott-Russell block spec (`block:`), each closed (no other top-level key), so
exactly one alternative of the `oneOf` matches a valid document.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from compiler.spec.model import IDENTIFIER_PATTERN, SPEC_VERSION, SpecV1
from compiler.spec.sugar.schema import with_legs

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"
SCHEMA_ID = f"urn:balance-compiler:spec:v{SPEC_VERSION}"
SCHEMA_PATH = Path(__file__).resolve().parents[2] / "specs" / "schema.json"


def _drop_null_defaults(node: Any) -> Any:
    """Optional fields without a default are `default: None` in pydantic; in the spec
    they are simply absent (an explicit `null` is not allowed), so drop the default."""
    if isinstance(node, dict):
        return {
            k: _drop_null_defaults(v) for k, v in node.items() if not (k == "default" and v is None)
        }
    if isinstance(node, list):
        return [_drop_null_defaults(v) for v in node]
    return node


def _name_keyed_maps(node: Any) -> Any:
    """Pydantic writes `dict[Name, X]` as `patternProperties: {IDENT: X}`, which lets keys
    that do not match through unchecked; write it as `propertyNames` (the key pattern)
    plus `additionalProperties: X`, as the loader checks it."""
    if isinstance(node, list):
        return [_name_keyed_maps(v) for v in node]
    if not isinstance(node, dict):
        return node
    out = {k: _name_keyed_maps(v) for k, v in node.items()}
    pattern_props = out.get("patternProperties")
    if isinstance(pattern_props, dict) and list(pattern_props) == [IDENTIFIER_PATTERN]:
        del out["patternProperties"]
        out["additionalProperties"] = pattern_props[IDENTIFIER_PATTERN]
        names = dict(out.get("propertyNames") or {})
        names["pattern"] = IDENTIFIER_PATTERN
        out["propertyNames"] = names
    return out


def json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of spec format v1, every document format; deterministic."""
    from pydantic import TypeAdapter

    from compiler.spec.block import BlockSpecV1

    union = TypeAdapter(SpecV1 | BlockSpecV1).json_schema(mode="validation")
    union["oneOf"] = union.pop("anyOf")
    body = _name_keyed_maps(_drop_null_defaults(union))
    with_legs(body["$defs"])
    head = {
        "$schema": SCHEMA_DIALECT,
        "$id": SCHEMA_ID,
        "title": f"balance-compiler spec, format version {SPEC_VERSION}",
    }
    return {**head, **{k: v for k, v in body.items() if k != "title"}}


def render() -> str:
    """The schema as committed: sorted keys, 2-space indent, trailing newline."""
    return json.dumps(json_schema(), indent=2, sort_keys=True, ensure_ascii=True) + "\n"


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    text = render()
    if "--check" in args:
        current = SCHEMA_PATH.read_text(encoding="utf-8") if SCHEMA_PATH.exists() else ""
        if current != text:
            print(f"{SCHEMA_PATH} is stale: run python -m compiler.spec.schema", file=sys.stderr)
            return 1
        return 0
    SCHEMA_PATH.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
