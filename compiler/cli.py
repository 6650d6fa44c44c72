"""`balance`: the command line. Thin: parse arguments, call the pipeline, map errors to
exit codes (2: bad spec or infeasible design, 1: stale output or failed verification,
3: an internal error, i.e. a bug of the compiler: one line, no traceback unless
BALANCE_TRACEBACK=1)."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Compile YAML mechanism specs into dynamically balanced designs and verify them in Drake.",
)

T = TypeVar("T")
EXIT_BAD_INPUT = 2
EXIT_FAILED = 1
EXIT_INTERNAL = 3


def _guard(fn: Callable[[], T]) -> T:
    """Run `fn`, turning compiler errors into located messages and exit code 2."""
    from compiler.errors import CompilerError

    try:
        return fn()
    except CompilerError as e:
        for d in e.diagnostics:
            typer.echo(f"error: {d}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as e:
        typer.echo(f"error: {e.filename or ''}: {e.strerror}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def _default_out(spec_name: str) -> Path:
    return Path("generated") / spec_name


SpecArg = Annotated[Path, typer.Argument(help="Spec file (YAML).", show_default=False)]


@app.command()
def check(specs: Annotated[list[Path], typer.Argument(help="Spec files.")]) -> None:
    """Load, type-check and analyse specs (topology, assembly, synthesis, and rendering
    the outputs in memory) without writing anything."""
    from compiler.emit import artifacts
    from compiler.pipeline import compile_spec
    from compiler.spec.loader import load_spec

    for spec_path in specs:
        result = _guard(lambda p=spec_path: compile_spec(load_spec(str(p))))  # type: ignore[misc]
        _guard(lambda r=result: artifacts(r))  # type: ignore[misc]
        m = result.balanced
        typer.echo(
            f"{spec_path}: ok: {len(m.bodies)} bodies, {len(m.joints)} joints, "
            f"mobility {m.mobility}, loops closed at {', '.join(m.cut_joints) or '-'}, "
            f"strategy {result.spec.balance.strategy}"
        )


def _compile_files(spec_path: str) -> tuple[str, dict[str, str]]:
    """(spec name, artifacts): load, compile and render (sympy and the rest imported here,
    only when the cache has no entry)."""
    from compiler.emit import artifacts
    from compiler.pipeline import load_and_compile

    result = load_and_compile(spec_path)
    return result.spec.name, artifacts(result)


@app.command("compile")
def compile_(
    specs: Annotated[list[Path], typer.Argument(help="Spec files.")],
    out: Annotated[
        Path | None,
        typer.Option("-o", "--out", help="Output directory (default generated/<spec name>/)."),
    ] = None,
    check_only: Annotated[
        bool, typer.Option("--check", help="Compare with the output on disk; exit 1 if stale.")
    ] = False,
    no_cache: Annotated[
        bool,
        typer.Option(
            "--no-cache",
            help="Compile afresh, neither reading nor writing the compile cache "
            "(also BALANCE_CACHE=off).",
        ),
    ] = False,
) -> None:
    """Compile specs into SDFormat models, a pydrake plant script, a LaTeX derivation and a
    design record. Outputs of a spec compiled before by the same compiler come from the
    compile cache (compiler/cache.py; outside the repository)."""
    from compiler import cache
    from compiler.output import stale_files, write_atomically

    if out is not None and len(specs) > 1:
        typer.echo("error: -o/--out takes a single spec", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    rendered = []
    for spec_path in specs:
        name, files = _guard(
            lambda p=spec_path: cache.compiled(str(p), _compile_files, use=not no_cache)  # type: ignore[misc]
        )
        rendered.append((spec_path, out or _default_out(name), files))
    stale_any = False
    for spec_path, out_dir, files in rendered:
        if check_only:
            stale = stale_files(out_dir, files)
            if stale:
                stale_any = True
                typer.echo(f"{spec_path}: {out_dir} is stale: {', '.join(stale)}", err=True)
            else:
                typer.echo(f"{spec_path}: {out_dir} is up to date")
        else:
            write_atomically(out_dir, files)
            typer.echo(f"{spec_path}: wrote {out_dir}/ ({', '.join(files)})")
    if stale_any:
        typer.echo("run `balance compile` on these specs and commit the result", err=True)
        raise typer.Exit(EXIT_FAILED)


@app.command()
def verify(
    specs: Annotated[list[Path], typer.Argument(help="Spec files.")],
    out: Annotated[
        Path | None,
        typer.Option(
            "-o", "--out", help="Where models, plots and CSV go (default build/verify/<name>/)."
        ),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
    dynamic: Annotated[
        bool, typer.Option("--dynamic/--no-dynamic", help="Also run the SAP simulation check.")
    ] = True,
) -> None:
    """Compile, then check each balanced design in Drake: exact (momentum along the motion)
    and dynamic (SAP simulation of the emitted plant.py). Exit 1 if any check fails."""
    import json

    from compiler.emit import artifacts
    from compiler.output import write_atomically
    from compiler.pipeline import load_and_compile

    if out is not None and len(specs) > 1:
        typer.echo("error: -o/--out takes a single spec", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    results = []
    for spec_path in specs:  # every spec is compiled (and its errors reported) first
        result = _guard(lambda p=spec_path: load_and_compile(str(p)))  # type: ignore[misc]
        files = _guard(lambda r=result: artifacts(r))  # type: ignore[misc]
        results.append((spec_path, result, files))
    from compiler.verify.report import verify as run_verify

    reports = []
    for _, result, files in results:
        out_dir = out or Path("build") / "verify" / result.spec.name
        write_atomically(out_dir / "model", files)
        report = run_verify(result, out_dir, dynamic=dynamic)
        reports.append(report)
        if not as_json:
            typer.echo(report.table())
            typer.echo(f"plots and CSV: {out_dir}/")
            typer.echo("")
    if as_json:
        docs = [json.loads(r.to_json()) for r in reports]
        typer.echo(json.dumps(docs[0] if len(docs) == 1 else docs, indent=2))
    elif len(reports) > 1:
        typer.echo(summary_table(reports))
    if not all(r.passed for r in reports):
        raise typer.Exit(EXIT_FAILED)


def summary_table(reports: list[Any]) -> str:
    head = (
        f"{'spec':22s} {'strategy':15s} {'force ratio':>12s} {'moment ratio':>13s} "
        f"{'dyn. force':>11s} {'dt->0':>9s} {'torque orig':>12s} {'torque bal':>11s}  verdict"
    )
    lines = [
        "summary (exact ratios: Drake momentum, balanced / original; dyn. force: SAP at dt, "
        "dt->0: extrapolated from dt and dt/2; torques: peak, N m)",
        head,
        "-" * len(head),
    ]
    for r in reports:
        if r.dynamic is not None:
            dyn = f"{r.dynamic.force_ratio:11.2e} {r.dynamic.extrapolated_force_ratio:9.2e}"
        else:
            dyn = f"{'-':>11s} {'-':>9s}"
        lines.append(
            f"{r.name:22s} {r.strategy:15s} {r.force_ratio:12.2e} {r.moment_ratio:13.2e} "
            f"{dyn} {r.torque_peak('original'):12.1f} {r.torque_peak('balanced'):11.1f}  "
            f"{'PASS' if r.passed else 'FAIL'}"
        )
    return "\n".join(lines)


@app.command()
def sweep(
    spec: SpecArg,
    parameter: Annotated[str, typer.Argument(help="The free parameter: alpha.")],
    out: Annotated[
        Path | None,
        typer.Option("-o", "--out", help="Where CSV and plots go (default build/sweep/<name>/)."),
    ] = None,
    points: Annotated[
        int | None,
        typer.Option(help="Alpha values over a full turn (default: the spec's sweep_points)."),
    ] = None,
) -> None:
    """Sweep the free angle alpha of an added Assur group: admissible range, radii of
    gyration, counterweight mass and peak input torque (the paper's Figs. 6-9)."""
    import time

    from compiler.spec.loader import load_spec
    from compiler.sweep import paper_values, plot, study_for, to_csv
    from compiler.sweep import sweep as run_sweep

    if parameter != "alpha":
        typer.echo(f"error: cannot sweep {parameter!r}: the sweepable parameter is alpha", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if points is not None and points < 3:
        typer.echo("error: --points must be >= 3", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    loaded = _guard(lambda: load_spec(str(spec)))
    study = _guard(lambda: study_for(loaded))
    points = points or study.cfg.sweep_points
    t0 = time.perf_counter()
    with typer.progressbar(length=points, label="alpha sweep", file=sys.stderr) as bar:
        sw, summary = _guard(lambda: run_sweep(study, loaded.verify.samples, points, bar.update))
    elapsed = time.perf_counter() - t0
    out_dir = out or Path("build") / "sweep" / loaded.name
    out_dir.mkdir(parents=True, exist_ok=True)
    csv_path = out_dir / f"{loaded.name}_alpha_sweep.csv"
    csv_path.write_text(to_csv(study, sw), encoding="utf-8")
    paper_alpha, paper_ratio = paper_values(loaded)
    cites = paper_alpha is not None or paper_ratio is not None
    figures = plot(study, sw, summary, out_dir, loaded.name, cites)
    typer.echo(
        f"swept {points} alpha values x {loaded.verify.samples} crank positions and refined "
        f"the optimum in {elapsed:.3f} s"
    )
    typer.echo(f"admissible alpha: {summary.ranges}")
    typer.echo(
        f"optimum alpha: {summary.optimum_deg:.2f} deg, peak input torque "
        f"{summary.optimum_torque:.6g} N m"
        + (f" (paper: {paper_alpha:.0f} deg)" if paper_alpha is not None else "")
    )
    typer.echo(
        f"worst admissible alpha: {summary.worst_deg:.2f} deg, peak input torque "
        f"{summary.worst_torque:.6g} N m"
    )
    typer.echo(
        f"reduction worst/optimum: {summary.ratio:.3g}x"
        + (f" (paper: {paper_ratio:.3g}x)" if paper_ratio is not None else "")
    )
    for p in (csv_path, *figures):
        typer.echo(f"wrote {p}")


def main() -> None:
    """The console entry point: `app`, with a last line of defence. A compiler error is
    reported (and exits) inside the commands; anything else reaching here is a bug."""
    import os

    try:
        app()
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(130)
    except Exception as e:
        if os.environ.get("BALANCE_TRACEBACK"):
            raise
        typer.echo(
            f"error: internal error ({type(e).__name__}: {e}); this is a bug in "
            "balance-compiler, please report it with the spec (BALANCE_TRACEBACK=1 shows "
            "the traceback)",
            err=True,
        )
        sys.exit(EXIT_INTERNAL)


if __name__ == "__main__":  # pragma: no cover
    main()
