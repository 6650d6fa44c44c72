"""Size limits of the house rules: no function in compiler/ over 80 lines (decorators and
nested functions included in the span of the function that holds them), no module over
500 lines."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent / "compiler"
MAX_FUNCTION = 80
MAX_MODULE = 500

# The Scott-Russell block's own format, emitter and verifier: not yet a spec of bodies and
# joints (its full turns pass the change points, which needs a joint coupling in the
# mechanism format; issue 16); not split meanwhile. Remove an entry with its module.
EXEMPT = (
    "block/",
    "emit/block_design.py",
    "verify/block.py",
)


def _files() -> list[Path]:
    out = []
    for p in sorted(ROOT.rglob("*.py")):
        rel = p.relative_to(ROOT).as_posix()
        if not any(rel == e or (e.endswith("/") and rel.startswith(e)) for e in EXEMPT):
            out.append(p)
    return out


def function_lengths(source: str) -> list[tuple[str, int, int]]:
    """(name, first line, length in lines) of every function, nested ones too; a function
    starts at its first decorator."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            start = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            assert node.end_lineno is not None
            out.append((node.name, start, node.end_lineno - start + 1))
    return out


def test_function_lengths_are_measured() -> None:
    src = "@d\ndef f():\n    def g():\n        return 1\n    return g\n"
    assert sorted(function_lengths(src)) == [("f", 1, 5), ("g", 3, 2)]


def test_exemptions_exist() -> None:
    """An exemption names a file or folder that is still there (delete it with them)."""
    gone = [e for e in EXEMPT if not (ROOT / e.rstrip("/")).exists()]
    assert not gone, f"remove from EXEMPT: {gone}"


def test_no_function_over_80_lines() -> None:
    long = [
        f"{p.relative_to(ROOT.parent)}:{line}: {name} has {n} lines"
        for p in _files()
        for name, line, n in function_lengths(p.read_text(encoding="utf-8"))
        if n > MAX_FUNCTION
    ]
    assert not long, "\n".join(long)


def test_no_module_over_500_lines() -> None:
    big = [
        f"{p.relative_to(ROOT.parent)}: {n} lines"
        for p in _files()
        if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_MODULE
    ]
    assert not big, "\n".join(big)
