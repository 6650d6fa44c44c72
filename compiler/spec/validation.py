"""Stage 2 of the loader: a document's plain data validated by its pydantic model, every
pydantic error translated into a located `Diagnostic` worded for spec authors, and bare
numbers in dimensional fields turned into located warnings (read in SI)."""

from __future__ import annotations

import re
from typing import Any, Final, Literal, TypeVar, get_args, get_origin

from pydantic import BaseModel, ValidationError

from compiler.errors import Diagnostic, SpecError, diagnostic, warn
from compiler.spec.model import IDENTIFIER_PATTERN, REFERENCE_PATTERN, SpecV1
from compiler.spec.model_base import BARE_NUMBER
from compiler.spec.model_walk import allowed_keys, walk_loc
from compiler.spec.units import show, si_record
from compiler.spec.yaml_source import _parse, field_path

M = TypeVar("M", bound=BaseModel)


# ---- stage 2: schema ---------------------------------------------------------------------
_PLAIN_TYPES: Final = {
    "model_type": "a mapping",
    "model_attributes_type": "a mapping",
    "dict_type": "a mapping",
    "list_type": "a list",
    "tuple_type": "a list",
    "string_type": "a string",
    "int_type": "an integer",
    "float_type": "a number",
    "bool_type": "true or false",
}
_PATTERN_NAMES: Final = {
    IDENTIFIER_PATTERN: "an ASCII identifier",
    REFERENCE_PATTERN: "'body.point' (two ASCII identifiers joined by a dot)",
}


def _quoted_list(text: str) -> list[str]:
    return re.findall(r"'([^']*)'", text)


def _translate(err: Any) -> tuple[tuple[int | str, ...], str]:
    """One pydantic error -> (path in the data, message in our wording)."""
    kind: str = err["type"]
    loc: tuple[int | str, ...] = tuple(err["loc"])
    ctx: dict[str, Any] = err.get("ctx") or {}
    value = err.get("input")
    path, tp = walk_loc(loc)
    if kind == BARE_NUMBER:
        return path, str(ctx.get("message", "a number without a unit"))
    if kind == "spec":
        sub = ctx.get("field")
        extra: tuple[int | str, ...] = tuple(str(sub).split(".")) if sub else ()
        return path + extra, str(ctx.get("message", "invalid value"))
    if kind == "missing":
        return path, "required field missing"
    if kind == "extra_forbidden":
        keys, hints = allowed_keys(loc[:-1])
        key = path[-1] if path else ""
        message = f"unknown key {show(key)} (expected one of: {', '.join(keys)})"
        if isinstance(key, str) and key in hints:
            message += f"; {hints[key]}"
        return path, message
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        disc = ctx.get("discriminator", "").strip("'")
        sub_path = path + (disc,) if disc else path
        if kind == "union_tag_not_found":
            return sub_path, "required field missing"
        tags = _quoted_list(str(ctx.get("expected_tags", "")))
        got = value.get(disc) if isinstance(value, dict) else ctx.get("tag")
        return sub_path, f"must be one of: {', '.join(tags)}, got {show(got)}"
    if kind in _PLAIN_TYPES:
        return path, f"expected {_PLAIN_TYPES[kind]}, got {show(value)}"
    if kind == "literal_error":
        options = [str(a) for a in _literal_args(tp)] or _quoted_list(str(ctx.get("expected")))
        return path, f"must be one of: {', '.join(options)}, got {show(value)}"
    if kind == "string_pattern_mismatch":
        what = _PATTERN_NAMES.get(str(ctx.get("pattern")), f"match {ctx.get('pattern')}")
        return path, f"must be {what}, got {show(value)}"
    if kind == "string_too_long":
        return path, f"must be at most {ctx.get('max_length')} characters, got {show(value)}"
    if kind in ("too_short", "too_long"):
        things = "entries" if ctx.get("field_type") == "Dictionary" else "items"
        if kind == "too_short":
            bound = f"at least {ctx.get('min_length')}"
        else:
            bound = f"at most {ctx.get('max_length')}"
        return path, f"must have {bound} {things}, got {ctx.get('actual_length')}"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        op = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<"}.get(kind, "<=")
        bound = next(iter(ctx.values()), "?")
        return path, f"must be {op} {bound}, got {show(value)}"
    if kind == "finite_number":
        return path, f"must be a finite number, got {show(value)}"
    msg = str(err.get("msg", "invalid value"))
    return path, f"{msg[:1].lower()}{msg[1:]}, got {show(value)}"


def _literal_args(tp: Any) -> tuple[Any, ...]:
    return get_args(tp) if get_origin(tp) is Literal else ()


def _validated(
    model: type[M], data: Any, file: str, smap: dict[str, tuple[int, int]]
) -> tuple[M | None, list[Any]]:
    """`model` validated from `data`, or the pydantic errors. A bare nonzero number in a
    dimensional field is a located warning and read in SI (a second validation, only then)."""
    try:
        return model.model_validate(data), []
    except ValidationError as e:
        errors = e.errors(include_url=False)
    bare = [err for err in errors if err["type"] == BARE_NUMBER]
    if not bare:
        return None, errors
    for err in bare:
        path, message = _translate(err)
        warn(diagnostic(file, smap, field_path(path), message))
    with si_record():
        try:
            return model.model_validate(data), []
        except ValidationError as e:
            return None, e.errors(include_url=False)


def _validate(
    data: Any, file: str, smap: dict[str, tuple[int, int]], bad: list[str]
) -> tuple[SpecV1 | None, list[Diagnostic]]:
    spec, errors = _validated(SpecV1, data, file, smap)
    diags = []
    for err in errors:
        path, message = _translate(err)
        fld = field_path(path)
        if any(fld == b or fld.startswith(b + ".") or b == "" for b in bad):
            continue  # already reported by the YAML stage
        diags.append(diagnostic(file, smap, fld, message))
    return spec, diags


def validate_document(
    text: str, path: str, model: type[M]
) -> tuple[M, Any, dict[str, tuple[int, int]]]:
    """Stages 1 and 2 for a format of its own (the robot and block specs): the YAML stage,
    then `model`'s validation; every problem a located error, raised as one SpecError."""
    data, walker = _parse(text, path)
    if walker.diags:
        raise SpecError(walker.diags)
    doc, errors = _validated(model, data, path, walker.smap)
    if doc is not None:
        return doc, data, walker.smap
    diags = []
    for err in errors:
        p, message = _translate(err)
        diags.append(diagnostic(path, walker.smap, field_path(p), message))
    raise SpecError(sorted(diags, key=lambda d: (d.line, d.column)))
