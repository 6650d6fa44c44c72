"""`balance study` and `balance tolerance`: design-space studies and Monte Carlo tolerance
analysis (compiler/design_space/), registered on the app by compiler.cli."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from compiler.cli_common import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    SpecArg,
    _guard,
    _p,
    _raise,
)
from compiler.spec.source import read_spec

WorkersOpt = Annotated[
    int | None,
    typer.Option(
        "--workers",
        min=1,
        metavar="N",
        help="Run on N >= 1 local Dask worker processes.",
    ),
]
SchedulerOpt = Annotated[
    str | None,
    typer.Option(
        "--scheduler",
        metavar="ADDRESS",
        help="Address of an existing Dask scheduler (default: $DASK_SCHEDULER_ADDRESS).",
    ),
]


def _scheduler(scheduler: str | None, workers: int | None) -> str | None:
    import os

    if scheduler is None and workers is None:
        scheduler = os.environ.get("DASK_SCHEDULER_ADDRESS") or None
    if scheduler is not None and workers is not None:
        typer.echo("error: give --workers or --scheduler, not both", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if scheduler is not None or workers is not None:  # before anything is written
        from compiler.design_space.backend import BackendError, check_address, dask_available

        if not dask_available():
            _guard(lambda: _raise(BackendError("")))
        if scheduler is not None:
            _guard(lambda: check_address(scheduler))
    return scheduler


def _linkage(loaded: Any, path: Path) -> None:
    """Studies and tolerances take planar linkages (exit 2, located, for a serial arm)."""
    from compiler.errors import SpecError, diagnostic
    from compiler.ir.config import LoadedSpec

    if not isinstance(loaded, LoadedSpec):
        msg = "study and tolerance take a planar-linkage spec, not a serial arm"
        d = diagnostic(str(path), loaded.source_map, "mechanism.kind", msg)
        _guard(lambda: _raise(SpecError([d])))


def study(
    spec: SpecArg,
    study_file: Annotated[
        Path, typer.Argument(help="Study file (YAML, specs/studies/).", metavar="STUDY")
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "-o", "--out", metavar="DIR", help="Output directory (default build/study/<name>/)."
        ),
    ] = None,
    workers: WorkersOpt = None,
    scheduler: SchedulerOpt = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
) -> None:
    """Run a design-space study: every point of the study file compiled and checked
    exactly; one table (CSV, units in table.columns.json) and plots. A killed study is
    resumed by running the same command again."""
    import json

    from compiler.design_space.model import load_study
    from compiler.design_space.runner import run_study, summary
    from compiler.output import check_replaceable
    from compiler.spec.loader import load_text, parse_document

    addr = _scheduler(scheduler, workers)
    spec_text = _guard(lambda: read_spec(str(spec)))
    from compiler.documents import require_mechanism

    _guard(lambda: require_mechanism(str(spec), "study"))
    _linkage(_guard(lambda: load_text(spec_text, str(spec))), spec)  # valid, a linkage
    data, _ = _guard(lambda: parse_document(spec_text, str(spec)))
    st = _guard(lambda: load_study(str(study_file), data))
    out_dir = out or Path("build") / "study" / st.name
    _guard(lambda: check_replaceable(out_dir, results=True))
    bar_ctx = None
    if sys.stderr.isatty() and not as_json:
        bar_ctx = typer.progressbar(length=st.points, label=f"study {st.name}", file=sys.stderr)
    if bar_ctx is not None:
        with bar_ctx as bar:
            run = _guard(
                lambda: run_study(st, spec_text, str(spec), out_dir, workers, addr, bar.update)
            )
    else:
        run = _guard(lambda: run_study(st, spec_text, str(spec), out_dir, workers, addr))
    if as_json:
        typer.echo(json.dumps(summary(run), indent=2))
        return
    typer.echo(run.line())
    for p in (run.table, *run.figures):
        typer.echo(f"wrote {_p(p)}")


def tolerance(
    spec: SpecArg,
    out: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--out",
            metavar="DIR",
            help="Output directory (default build/tolerance/<name>/).",
        ),
    ] = None,
    study_file: Annotated[
        Path | None,
        typer.Option(
            "--study",
            metavar="STUDY",
            help="Take the tolerances from the tolerance section of this study file.",
        ),
    ] = None,
    samples: Annotated[
        int | None,
        typer.Option(min=10, metavar="N", help="Monte Carlo samples, N >= 10 (default 10000)."),
    ] = None,
    seed: Annotated[
        int | None, typer.Option(min=0, metavar="N", help="Random seed, N >= 0 (default 0).")
    ] = None,
    workers: WorkersOpt = None,
    scheduler: SchedulerOpt = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
) -> None:
    """Monte Carlo over manufacturing tolerances of the built design (lengths +-0.05 mm,
    masses +-1 %, counterweight positions +-0.1 mm unless a study file says otherwise):
    the residual shaking force and moment relative to the original's peaks, the largest
    contributors, and the first-order estimate with its stated error, checked."""
    import json
    from dataclasses import replace

    from compiler.design_space.model import default_tolerance, load_study
    from compiler.design_space.tolerance_run import run_tolerance, text_summary
    from compiler.output import check_replaceable
    from compiler.pipeline import compile_spec
    from compiler.spec.loader import load_spec, parse_document

    addr = _scheduler(scheduler, workers)
    from compiler.documents import require_mechanism

    _guard(lambda: require_mechanism(str(spec), "tolerance"))
    loaded = _guard(lambda: load_spec(str(spec)))
    _linkage(loaded, spec)
    tol = default_tolerance()
    if study_file is not None:
        text = _guard(lambda: read_spec(str(spec)))
        data, _ = _guard(lambda: parse_document(text, str(spec)))
        tol = _guard(lambda: load_study(str(study_file), data)).tolerance
    if samples is not None:
        tol = replace(tol, samples=samples)
    if seed is not None:
        tol = replace(tol, seed=seed)
    out_dir = out or Path("build") / "tolerance" / loaded.name
    _guard(lambda: check_replaceable(out_dir, results=True))
    result = _guard(lambda: compile_spec(loaded))
    doc = _guard(lambda: run_tolerance(result, tol, out_dir, workers, addr))
    if as_json:
        typer.echo(json.dumps(doc, indent=2))
    else:
        typer.echo("\n".join(text_summary(doc)))
        typer.echo(f"wrote {_p(out_dir)}/ (tolerance.json, samples.csv, tolerance.png)")
    if not all(doc[q]["cross_check"]["holds"] for q in ("force", "moment")):
        raise typer.Exit(EXIT_FAILED)
