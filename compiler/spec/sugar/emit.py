"""`balance check --expanded`: a spec with its shorthands written out, as YAML that loads
to the same mechanism (every spec: one without shorthands prints itself normalised).

Values are printed as the spec gave them (quantities keep their units); generated ones are
in SI with their unit (`0.30310889132455354 m`). A string that the loader's YAML 1.2 rules
would read as something else (a number, a boolean, null) is quoted."""

from __future__ import annotations

from typing import Any

import yaml

from compiler.spec.source import read_spec
from compiler.spec.sugar.legs import expand
from compiler.spec.yaml_source import _core_scalar, _parse


class _Dumper(yaml.SafeDumper):
    pass


def _str(dumper: yaml.SafeDumper, value: str) -> yaml.Node:
    plain_reads_back = _core_scalar(value) == value and isinstance(_core_scalar(value), str)
    one_line = value.isprintable() and not any(c in value for c in "\x85\u2028\u2029")
    style = None if plain_reads_back and one_line else '"'
    return dumper.represent_scalar("tag:yaml.org,2002:str", value, style=style)


def _float(dumper: yaml.SafeDumper, value: float) -> yaml.Node:
    text = repr(value)
    if text in ("inf", "-inf", "nan"):
        text = {"inf": ".inf", "-inf": "-.inf", "nan": ".nan"}[text]
    return dumper.represent_scalar("tag:yaml.org,2002:float", text)


_Dumper.add_representer(str, _str)
_Dumper.add_representer(float, _float)


def expanded_yaml(data: Any, source: str, legs: int, dh_rows: int = 0) -> str:
    what = f"{legs} legs written out" if legs else "no shorthands"
    if dh_rows:
        what = f"{dh_rows} DH rows written out as bodies and joints"
    header = (
        f"# {source}, expanded by `balance check --expanded` ({what}).\n"
        "# Loads to the same mechanism as the file it comes from.\n"
    )
    body = yaml.dump(
        data,
        Dumper=_Dumper,
        sort_keys=False,
        default_flow_style=None,
        allow_unicode=True,
        width=1_000_000,
    )
    return header + body


def expand_file(path: str) -> str:
    """The expanded YAML of the spec at `path` (SpecError, located, on a bad shorthand)."""
    text = read_spec(path)
    data, walker = _parse(text, path)
    ex = expand(data, walker.smap, path)
    if _dh_rows(ex.data):  # a serial arm's DH rows: expanded by the loader (units parsed)
        from compiler.ir.arm_config import LoadedArmSpec
        from compiler.spec.loader import load_spec

        loaded = load_spec(path)
        assert isinstance(loaded, LoadedArmSpec)
        return expanded_yaml(dict(loaded.expanded), path, 0, _dh_rows(ex.data))
    return expanded_yaml(ex.data, path, ex.legs)


def _dh_rows(data: Any) -> int:
    """How many links of a serial arm's tree are given by a DH row."""
    mech = data.get("mechanism") if isinstance(data, dict) else None
    if not (isinstance(mech, dict) and mech.get("kind") == "serial-arm"):
        return 0
    links = mech.get("links")
    if not isinstance(links, dict):
        return 0
    return sum(isinstance(lk, dict) and "dh" in lk for lk in links.values())
