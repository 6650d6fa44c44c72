"""The Python API, for notebooks and scripts (docs/api.md): the command line's work as
functions returning the objects it prints from.

    from compiler import api
    spec = api.load("specs/fourbar_force.yaml")     # the typed, located spec
    result = api.compile(spec)                        # the IR: result.original, .balanced
    files = api.artifacts(result)                     # {"balanced.sdf": "...", ...}
    api.write(result, "out/fourbar")                  # what `balance compile -o` writes
    report = api.verify(result, "out/verify")         # Drake; report.passed, .force_ratio
    sweep, summary = api.sweep(spec)                  # alpha sweep of an Assur design

Every document format of the command line is taken (compiler.documents): a
Scott-Russell block spec loads, compiles, renders and verifies through the same functions
(its compiled design: compiler.block; `api.sweep` takes a linkage).

Errors are exceptions: `compiler.errors.CompilerError` (a bad spec or infeasible design:
`.diagnostics`, each `file:line:col: field: message`), `compiler.output.OutputError` (an
output path the tool may not write). `compile` and `load` import no Drake; `verify` does.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from compiler.pipeline import AnyResult
    from compiler.spec.loader import LoadedSpec
    from compiler.studies.alpha_report import SweepSummary

__all__ = ["load", "compile", "artifacts", "write", "verify", "sweep"]


def load(path: str | Path) -> Any:
    """The spec at `path`, parsed and type-checked (LoadedSpec or, for a serial arm,
    LoadedArmSpec; a block's LoadedBlock); raises CompilerError with located
    diagnostics."""
    from compiler.documents import load as load_document

    return load_document(str(path)).loaded


def compile(spec: Any) -> AnyResult:  # noqa: A001 (the command's name)
    """Run the passes: a CompileResult (the IR of both models: `.original`, `.balanced`,
    the synthesis in `.state`) for a spec, a path or a loaded spec."""
    from compiler.documents import format_of

    loaded = load(spec) if isinstance(spec, str | Path) else spec
    return format_of(loaded).compile(loaded)  # type: ignore[no-any-return]


def artifacts(result: AnyResult) -> dict[str, str]:
    """The emitted files by name (SDFormat, plant.py, derivation.tex, design.json)."""
    from compiler.documents import format_of

    return format_of(result).artifacts(result)


def write(result: AnyResult, out_dir: str | Path, writer: str = "balance compile") -> Path:
    """Write the artifacts to `out_dir` as `balance compile -o` does (atomically, with the
    manifest; never over a directory the tool did not write)."""
    from compiler.output import manifest_text, write_atomically

    files = artifacts(result)
    write_atomically(Path(out_dir), files, manifest_text(writer, files))
    return Path(out_dir)


def verify(spec: Any, out_dir: str | Path, dynamic: bool = False) -> Any:
    """`balance verify`: write the models to `out_dir`/model, check them in Drake, put the
    plots, CSV and JSON in `out_dir`; returns the report (`.passed`, `.criteria`,
    `.table()`, `.as_dict()` where the design is a linkage). `dynamic=True` adds the SAP
    simulation check (seconds)."""
    from compiler.documents import format_of
    from compiler.output import check_replaceable, claim_directory, finish_claim

    compiled = hasattr(spec, "balanced") or hasattr(spec, "systems")  # a compiled design
    result = spec if compiled and not isinstance(spec, str | Path) else compile(spec)
    out = Path(out_dir)
    check_replaceable(out, results=True)
    claim_directory(out, "balance verify")
    try:
        write(result, out / "model", writer="balance verify")
        model = out / "model"
        return format_of(result).verify(model, out, result, dynamic)
    finally:
        finish_claim(out, "balance verify")


def sweep(spec: Any, points: int | None = None) -> tuple[Any, SweepSummary]:
    """`balance sweep SPEC alpha` without the files: (the sweep's arrays: `.alpha`,
    `.admissible`, `.peak_torque`, ...; the summary: optimum, worst, admissible ranges)."""
    from compiler.sweep import study_for
    from compiler.sweep import sweep as run

    loaded: LoadedSpec = load(spec) if isinstance(spec, str | Path) else spec
    study = study_for(loaded)
    return run(study, loaded.verify.samples, points or study.cfg.sweep_points)
