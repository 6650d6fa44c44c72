"""`balance new KIND NAME`: commented starter specs that compile and verify as written.

The registry is the directory templates/starters/: one `<kind>.yaml` per kind, with
`__NAME__` where the design's name goes and `__SCHEMA__` where the editor's schema comment
goes. A new kind (a robot, a serial arm) is one more file there and one line in KINDS
(its one-line summary for `balance new --help`); tests/test_api_starters.py compiles and
verifies every registered kind."""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

SCHEMA = Path(__file__).resolve().parents[1] / "specs" / "schema.json"
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


@dataclass(frozen=True)
class Kind:
    name: str
    summary: str

    def template(self) -> str:
        """templates/starters/<kind>.yaml (shipped as compiler.templates)."""
        from importlib import resources

        path = resources.files("compiler.templates").joinpath("starters", f"{self.name}.yaml")
        return path.read_text(encoding="utf-8")


KINDS: dict[str, Kind] = {
    k.name: k
    for k in (
        Kind("fourbar", "an in-line four-bar, force-balanced by two counterweights"),
        Kind("slider-crank", "an in-line slider-crank, force-balanced by two counterweights"),
        Kind("fivebar", "a five-bar driven by two cranks, force-balanced by counterweights"),
    )
}


class StarterError(ValueError):
    """A bad `balance new` command line (exit 2, nothing written)."""


def _bad(message: str) -> StarterError:
    return StarterError(message)


def starter_text(kind: str, name: str, target: Path) -> str:
    """The starter spec of `kind` named `name`, to be written at `target`."""
    if kind not in KINDS:
        raise _bad(f"unknown kind {kind!r} (kinds: {', '.join(KINDS)})")
    if not NAME.fullmatch(name):
        raise _bad(f"the name must be an ASCII identifier (letters, digits, _), got {name!r}")
    text = KINDS[kind].template()
    schema = ""
    if SCHEMA.is_file():  # a checkout: point the editor at the schema, relative to the spec
        rel = os.path.relpath(SCHEMA, target.resolve().parent)
        schema = f"# yaml-language-server: $schema={Path(rel).as_posix()}\n"
    return text.replace("__SCHEMA__", schema).replace("__NAME__", name)


def target_of(name: str) -> tuple[str, Path]:
    """NAME or NAME.yaml (a path) -> (the design's name, the file to write)."""
    path = Path(name)
    if path.suffix in (".yaml", ".yml"):
        return path.stem, path
    if not NAME.fullmatch(path.name):  # "", ".", "..", "/": no name to give the file
        raise _bad(f"the name must be an ASCII identifier (letters, digits, _), got {name!r}")
    return path.name, path.with_name(path.name + ".yaml")


def write_starter(kind: str, name: str) -> Path:
    """Write the starter; never over an existing file (exit 2 in the CLI)."""
    design, path = target_of(name)
    text = starter_text(kind, design, path)
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    except FileExistsError:
        raise _bad(f"{path} exists: balance new never overwrites a file") from None
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(text)
    return path
