"""The layout's rules that a reader relies on: the passes, studies, references and
symbolic models import neither the spec format (compiler.spec) nor the emitters
(compiler.emit); they take IR and options."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "compiler"
LAYERS = ("passes", "studies", "references", "symbolic")
FORBIDDEN = ("compiler.spec", "compiler.emit", "compiler.verify", "compiler.cli")


def _imports(path: Path) -> list[str]:
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.append(node.module)
        elif isinstance(node, ast.Import):
            out.extend(a.name for a in node.names)
    return out


@pytest.mark.parametrize("layer", LAYERS)
def test_layer_imports_neither_the_spec_format_nor_the_emitters(layer: str) -> None:
    files = sorted((ROOT / layer).glob("*.py"))
    assert files
    bad = [
        f"{p.name}: {m}"
        for p in files
        for m in _imports(p)
        if any(m == f or m.startswith(f + ".") for f in FORBIDDEN)
    ]
    assert not bad, bad
