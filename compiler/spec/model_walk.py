"""Walking the spec models by a pydantic error's location, for the loader's messages:
the path in the data a location names (tags of discriminated unions dropped), the type
declared there, and the keys a mapping there may have (compiler/spec/validation.py)."""

from __future__ import annotations

import types
import typing
from typing import Annotated, Any, Literal, get_args, get_origin

from pydantic import BaseModel

from compiler.spec.model import SpecV1


def _strip(tp: Any) -> Any:
    """Drop Annotated and Optional wrappers."""
    while True:
        origin = get_origin(tp)
        if origin is Annotated:
            tp = get_args(tp)[0]
        elif origin in (typing.Union, types.UnionType):
            members = [a for a in get_args(tp) if a is not type(None)]
            if len(members) != 1:
                return tp
            tp = members[0]
        else:
            return tp


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _tags(model: type[BaseModel], discriminator: str) -> set[Any]:
    field = model.model_fields.get(discriminator)
    if field is None or get_origin(field.annotation) is not Literal:
        return set()
    return set(get_args(field.annotation))


def _discriminator(tp: Any) -> str | None:
    """The discriminator of an `Annotated[..., Field(discriminator=...)]`, if any."""
    if get_origin(tp) is Annotated:
        for meta in get_args(tp)[1:]:
            disc = getattr(meta, "discriminator", None)
            if isinstance(disc, str):
                return disc
    return None


def _extra_type(model: type[BaseModel]) -> Any:
    if model.model_config.get("extra") != "allow":
        return None
    ann = typing.get_type_hints(model, include_extras=True).get("__pydantic_extra__")
    return get_args(ann)[1] if ann is not None else None


def walk_loc(
    loc: tuple[int | str, ...], root: type[BaseModel] = SpecV1
) -> tuple[tuple[int | str, ...], Any]:
    """A pydantic error location -> (the path in the data, the declared type there).

    Pydantic puts the tag of a discriminated union into `loc` (`joints.O.revolute.axis`);
    the path drops it (`joints.O.axis`), as it drops the `[key]` marker of an invalid
    mapping key. The type is None when the location leaves the models."""
    path: list[int | str] = []
    tp: Any = root
    disc: str | None = None
    for elem in loc:
        if elem == "[key]":
            return tuple(path), str
        if disc is not None:  # elem is the tag that chose the member
            tp = _strip(tp)
            members = get_args(tp) if get_origin(tp) in (typing.Union, types.UnionType) else (tp,)
            chosen = [m for m in members if _is_model(m) and elem in _tags(m, disc)]
            tp, disc = (chosen[0] if len(chosen) == 1 else None), None
            continue
        path.append(elem)
        tp = _strip(tp)
        origin = get_origin(tp)
        if _is_model(tp):
            field = tp.model_fields.get(elem) if isinstance(elem, str) else None
            if field is not None:
                tp, disc = field.annotation, field.discriminator
                if not isinstance(disc, str):
                    disc = None
            elif (extra := _extra_type(tp)) is not None:
                tp, disc = extra, _discriminator(extra)
            else:
                tp = None
        elif origin is dict:
            tp = get_args(tp)[1]
            disc = _discriminator(tp)
        elif origin is list:
            tp = get_args(tp)[0]
            disc = _discriminator(tp)
        else:
            tp = None
    return tuple(path), (_strip(tp) if tp is not None else None)


def allowed_keys(loc: tuple[int | str, ...]) -> tuple[tuple[str, ...], dict[str, str]]:
    """The keys the mapping at `loc` may have, and hints for some forbidden ones."""
    tp = walk_loc(loc)[1]
    if _is_model(tp):
        return tuple(tp.model_fields), dict(getattr(tp, "key_hints", {}))
    return (), {}
