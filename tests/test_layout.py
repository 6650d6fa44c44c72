"""The layer order of docs/architecture.md, enforced on every import in compiler/.

Every module belongs to exactly one layer. A module may import modules of its own layer and
of the layers below it, never one above, and never the spec format from the passes (spec and
passes are siblings: the passes take the IR). Every import counts: top-level ones, lazy ones
inside functions and the `if TYPE_CHECKING:` ones (the whole AST is walked). No import cycle
exists among the compiler's modules, again counting every import.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "compiler"

# Lowest first; a module's layer is that of its longest matching prefix.
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    (
        "core",
        (
            "compiler.errors",
            "compiler.version",
            "compiler.output",
            "compiler.ownership",
            "compiler.limits",
            "compiler.plot_files",
            "compiler.csv_columns",
        ),
    ),
    ("ir", ("compiler.ir",)),
    ("model", ("compiler.kinematics", "compiler.symbolic", "compiler.model")),
    ("spec", ("compiler.spec",)),
    ("passes", ("compiler.passes", "compiler.studies", "compiler.references")),
    ("pipeline", ("compiler.pipeline",)),
    ("emit", ("compiler.emit", "compiler.templates")),
    ("verify", ("compiler.verify",)),
    (
        "app",
        (
            "compiler.api",
            "compiler.cache",
            "compiler.cli",
            "compiler.cli_common",
            "compiler.cli_new",
            "compiler.cli_output",
            "compiler.cli_study",
            "compiler.cli_sweep",
            "compiler.design_space",
            "compiler.documents",
            "compiler.starters",
            "compiler.sweep",
            "compiler.sweep_plot",
            "compiler.view",
        ),
    ),
)
RANK = {name: k for k, (name, _) in enumerate(LAYERS)}
# Pairs the linear order would allow but the architecture forbids: (importer, imported).
SIBLINGS = {("passes", "spec")}

# The Scott-Russell block's own path (not yet a spec of bodies and joints, issue 16): its
# edges are not judged and its cycles not counted. Remove with the modules.
EXEMPT = ("compiler.block",)


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {_module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def _is_under(module: str, prefix: str) -> bool:
    return module == prefix or module.startswith(prefix + ".")


def _exempt(module: str) -> bool:
    return any(_is_under(module, e) for e in EXEMPT)


def layer_of(module: str) -> str | None:
    if module == "compiler":  # the package root: an empty __init__
        return "core"
    best: tuple[int, str] | None = None
    for name, prefixes in LAYERS:
        for p in prefixes:
            if _is_under(module, p) and (best is None or len(p) > best[0]):
                best = (len(p), name)
    return None if best is None else best[1]


def _resolve(name: str) -> str | None:
    """The compiler module an imported name lives in (the longest module prefix)."""
    while name:
        if name in MODULES:
            return name
        name = name.rpartition(".")[0]
    return None


def imports(module: str) -> set[str]:
    """Every compiler module `module` imports anywhere in its AST (relative imports
    resolved; `from pkg import mod` counts mod)."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, base] if base else parts)
            names = [base, *(f"{base}.{a.name}" for a in node.names)]
        for n in names:
            # `from compiler.x import y` names module compiler.x.y when y is a module,
            # else an attribute of compiler.x: the longest module prefix is the target
            target = _resolve(n) if _is_under(n, "compiler") else None
            if target is not None and target != module:
                out.add(target)
    # `from compiler.pkg import name` also counts pkg itself (its __init__ runs); the
    # package root `compiler` is an empty __init__ imported by everything: not an edge
    out.discard("compiler")
    return out


GRAPH = {m: imports(m) for m in MODULES}


def test_every_module_has_a_layer() -> None:
    missing = sorted(m for m in MODULES if layer_of(m) is None and not _exempt(m))
    assert not missing, f"place these in LAYERS (docs/architecture.md): {missing}"


def test_the_layers_cover_the_packages() -> None:
    """Each prefix of LAYERS names a module that exists (compiler.model and
    compiler.templates aside: the first is being added, the second is templates/ shipped
    under that name), so the table cannot silently go stale."""
    future = {"compiler.model", "compiler.templates"}
    stale = [p for _, ps in LAYERS for p in ps if p not in MODULES and p not in future]
    assert not stale, stale


def _violation(src: str, dst: str) -> str | None:
    a, b = layer_of(src), layer_of(dst)
    if a is None or b is None:
        return None
    if RANK[b] > RANK[a]:
        return f"{src} ({a}) imports {dst} ({b}), a higher layer"
    if (a, b) in SIBLINGS:
        return f"{src} ({a}) imports {dst} ({b}): {a} and {b} are siblings"
    return None


@pytest.mark.parametrize("layer", [name for name, _ in LAYERS])
def test_no_layer_imports_a_higher_one(layer: str) -> None:
    bad = [
        v
        for src in sorted(GRAPH)
        if layer_of(src) == layer and not _exempt(src)
        for dst in sorted(GRAPH[src])
        if not _exempt(dst) and (v := _violation(src, dst)) is not None
    ]
    assert not bad, "\n".join(bad)


def test_the_order_has_every_pair() -> None:
    """The rule above forbids, for every pair of layers (k, j) with j above k, every
    import from k into j: checked here on a synthetic module of each layer, so that a
    layer left out of the comparison would fail."""
    names = [name for name, _ in LAYERS]
    for i, lo in enumerate(names):
        for hi in names[i + 1 :]:
            lo_mod, hi_mod = LAYERS[RANK[lo]][1][-1], LAYERS[RANK[hi]][1][-1]
            assert _violation(lo_mod, hi_mod) is not None, (lo, hi)
    assert _violation("compiler.passes.x", "compiler.spec.y") is not None


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_cycles_finds_a_cycle() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle() -> None:
    graph = {m: {d for d in deps if not _exempt(d)} for m, deps in GRAPH.items() if not _exempt(m)}
    found = cycles(graph)
    assert not found, found


def test_lazy_and_relative_imports_are_seen() -> None:
    """The walker sees an import inside a function (the pipeline imports the registry
    there) and resolves `from compiler.x import module`."""
    assert "compiler.passes.registry" in GRAPH["compiler.pipeline"]
    assert "compiler.passes.base" in GRAPH["compiler.passes.topology"]
