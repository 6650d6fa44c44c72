"""Stage 1 of the loader: YAML text -> plain data and a source map.

`yaml.compose` with the SafeLoader (nothing is constructed, nothing evaluated); the node
tree is walked into plain values (dict, list, str, int, float, bool, None) while a source
map `dotted.path -> (line, column)` is recorded (1-based). Plain scalars are resolved with
the YAML 1.2 core schema. Duplicate keys, unsupported tags, complex keys, recursive aliases
and documents beyond the depth and node bounds are located errors."""

from __future__ import annotations

import json
import math
import re
from typing import Any, Final

import yaml

from compiler.errors import Diagnostic, SpecError
from compiler.spec.model import (
    IDENTIFIER_PATTERN,
)
from compiler.spec.units import show

_IDENT_RE: Final = re.compile(IDENTIFIER_PATTERN)
_MAX_DEPTH: Final = 64
_MAX_NODES: Final = 100_000  # bounds alias expansion ("billion laughs")

# ---- YAML 1.2 core schema for plain scalars ------------------------------------------------
_NULLS: Final = {"", "~", "null", "Null", "NULL"}
_BOOLS: Final = {"true": True, "True": True, "TRUE": True}
_BOOLS.update({"false": False, "False": False, "FALSE": False})
_INT_RE: Final = re.compile(r"[-+]?[0-9]+")
_OCT_RE: Final = re.compile(r"0o[0-7]+")
_HEX_RE: Final = re.compile(r"0x[0-9a-fA-F]+")
_FLOAT_RE: Final = re.compile(r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?")
_INF_RE: Final = re.compile(r"[-+]?\.(?:inf|Inf|INF)")
_NAN_RE: Final = re.compile(r"\.(?:nan|NaN|NAN)")

_TAG: Final = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_TAG + t for t in ("str", "int", "float", "bool", "null"))
_SEQ, _MAP = _TAG + "seq", _TAG + "map"
_RESOLVER: Final = yaml.resolver.Resolver()


def _core_scalar(text: str) -> Any:
    """A plain scalar by the YAML 1.2 core schema."""
    if text in _NULLS:
        return None
    if text in _BOOLS:
        return _BOOLS[text]
    try:
        if _INT_RE.fullmatch(text):
            return int(text, 10)
        if _OCT_RE.fullmatch(text):
            return int(text[2:], 8)
        if _HEX_RE.fullmatch(text):
            return int(text[2:], 16)
    except ValueError:  # more digits than int() converts
        return float(text) if _INT_RE.fullmatch(text) else text
    if _FLOAT_RE.fullmatch(text):
        return float(text)
    if _INF_RE.fullmatch(text):
        return -math.inf if text.startswith("-") else math.inf
    if _NAN_RE.fullmatch(text):
        return math.nan
    return text


# ---- paths -----------------------------------------------------------------------------------
def _part(key: int | str) -> str:
    """One component of a dotted path: names as they are, list indices as digits, any
    other key as a JSON string (one line, ASCII)."""
    if isinstance(key, int):
        return str(key)
    if _IDENT_RE.fullmatch(key) or key == "":
        return key if key else '""'
    return json.dumps(key)


def field_path(parts: tuple[int | str, ...] | list[int | str]) -> str:
    return ".".join(_part(p) for p in parts)


def _join(path: str, key: int | str) -> str:
    return f"{path}.{_part(key)}" if path else _part(key)


# ---- stage 1: YAML -> plain data + source map ---------------------------------------------
class _Walker:
    def __init__(self, file: str):
        self.file = file
        self.smap: dict[str, tuple[int, int]] = {}
        self.diags: list[Diagnostic] = []
        self.bad: list[str] = []  # paths whose value is not usable (suppress follow-ups)
        self.nodes = 0
        self.stack: set[int] = set()
        self.too_big = False

    def error(self, node: yaml.Node, path: str, message: str) -> None:
        mark = node.start_mark
        self.diags.append(Diagnostic(self.file, mark.line + 1, mark.column + 1, path, message))
        self.bad.append(path)

    def value(self, node: yaml.Node, path: str, depth: int) -> Any:
        self.nodes += 1
        if self.nodes > _MAX_NODES:
            if not self.too_big:
                self.too_big = True
                self.error(node, path, f"document too large (more than {_MAX_NODES} nodes)")
            return None
        if depth > _MAX_DEPTH:
            self.error(node, path, f"nested more than {_MAX_DEPTH} levels deep")
            return None
        if id(node) in self.stack:
            self.error(node, path, "recursive alias")
            return None
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node, path)
        self.stack.add(id(node))
        try:
            if isinstance(node, yaml.SequenceNode):
                return self.sequence(node, path, depth)
            if isinstance(node, yaml.MappingNode):
                return self.mapping(node, path, depth)
        finally:
            self.stack.discard(id(node))
        self.error(node, path, "unsupported YAML node")  # pragma: no cover
        return None

    def scalar(self, node: yaml.ScalarNode, path: str) -> Any:
        text = node.value
        implicit = _RESOLVER.resolve(yaml.ScalarNode, text, (True, False))
        if node.style is None and node.tag == implicit:
            return _core_scalar(text)  # plain and untagged
        if node.tag == _STR:
            return text
        if node.tag in (_INT, _FLOAT, _BOOL, _NULL):  # explicit !!int etc.
            value = _core_scalar(text)
            ok = {
                _INT: isinstance(value, int) and not isinstance(value, bool),
                _FLOAT: isinstance(value, int | float) and not isinstance(value, bool),
                _BOOL: isinstance(value, bool),
                _NULL: value is None,
            }[node.tag]
            if ok:
                return float(value) if node.tag == _FLOAT else value
            self.error(node, path, f"invalid {node.tag.replace(_TAG, '!!')} value {show(text)}")
            return None
        self.error(node, path, f"unsupported YAML tag {_tag(node)}")
        return None

    def sequence(self, node: yaml.SequenceNode, path: str, depth: int) -> Any:
        if node.tag != _SEQ:
            self.error(node, path, f"unsupported YAML tag {_tag(node)}")
            return None
        out = []
        for i, item in enumerate(node.value):
            p = _join(path, i)
            self.smap.setdefault(p, (item.start_mark.line + 1, item.start_mark.column + 1))
            out.append(self.value(item, p, depth + 1))
        return out

    def mapping(self, node: yaml.MappingNode, path: str, depth: int) -> Any:
        if node.tag != _MAP:
            self.error(node, path, f"unsupported YAML tag {_tag(node)}")
            return None
        out: dict[str, Any] = {}
        first: dict[str, int] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                self.error(key_node, path, "a mapping key must be a name, not a list or mapping")
                continue
            key = key_node.value
            p = _join(path, key)
            line, col = key_node.start_mark.line + 1, key_node.start_mark.column + 1
            if key in out:
                self.diags.append(
                    Diagnostic(
                        self.file,
                        line,
                        col,
                        p,
                        f"duplicate key {show(key)} (first given on line {first[key]})",
                    )
                )
                continue
            first[key] = line
            self.smap.setdefault(p, (line, col))
            out[key] = self.value(value_node, p, depth + 1)
        return out


def _tag(node: yaml.Node) -> str:
    tag = str(node.tag)
    return show("!!" + tag[len(_TAG) :] if tag.startswith(_TAG) else tag)


def _yaml_error(file: str, text: str, e: yaml.YAMLError) -> Diagnostic:
    if isinstance(e, yaml.reader.ReaderError):
        pos = max(0, min(e.position, len(text)))
        line = text.count("\n", 0, pos) + 1
        col = pos - (text.rfind("\n", 0, pos) + 1) + 1
        what = f"#x{e.character:04x}" if isinstance(e.character, int) else show(e.character)
        return Diagnostic(file, line, col, "", f"YAML syntax error: unacceptable character {what}")
    mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
    line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
    if isinstance(e, yaml.MarkedYAMLError) and e.problem:
        message = e.problem + (f" ({e.context})" if e.context else "")
    else:
        message = (str(e).splitlines() or [type(e).__name__])[0]
    return Diagnostic(file, line, col, "", f"YAML syntax error: {message}")


def _too_deep(text: str, file: str) -> Diagnostic:
    """Where `text` first nests more than _MAX_DEPTH levels (YAML events: no recursion)."""
    level, line, col = 0, 1, 1
    try:
        for ev in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(ev, yaml.MappingStartEvent | yaml.SequenceStartEvent):
                level += 1
                if level > _MAX_DEPTH:
                    mark = ev.start_mark
                    if mark is not None:
                        line, col = mark.line + 1, mark.column + 1
                    break
            elif isinstance(ev, yaml.MappingEndEvent | yaml.SequenceEndEvent):
                level -= 1
    except yaml.YAMLError:
        pass  # a syntax error past the depth the composer reached: the depth is the error
    return Diagnostic(file, line, col, "", f"nested more than {_MAX_DEPTH} levels deep")


def _parse(text: str, file: str) -> tuple[Any, _Walker]:
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        raise SpecError([_yaml_error(file, text, e)]) from None
    except RecursionError:  # the composer recurses: locate the first level too deep
        raise SpecError([_too_deep(text, file)]) from None
    if root is None:
        raise SpecError([Diagnostic(file, 1, 1, "", "empty spec: expected a mapping")])
    w = _Walker(file)
    w.smap[""] = (root.start_mark.line + 1, root.start_mark.column + 1)
    data = w.value(root, "", 0)
    if w.too_big:  # one error: what was cut off would only add follow-ups
        raise SpecError([d for d in w.diags if "document too large" in d.message])
    return data, w
