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


def _register_robot() -> None:
    from compiler.cli_robot import robot_app

    app.add_typer(robot_app, name="robot")


_register_robot()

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
    except OSError as e:  # a file the user named cannot be read or written
        from compiler.errors import printable

        typer.echo(f"error: {printable(e.filename or '')}: {printable(e.strerror)}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def _p(path: object) -> str:
    """A path or name for one terminal line (control characters escaped)."""
    from compiler.errors import printable

    return printable(path)


def _distinct_names(loaded: list[tuple[Path, Any]]) -> None:
    """Two specs of one command with the same `name` would write the same outputs: exit 2,
    located at the second one's `name`."""
    from compiler.errors import SpecError, diagnostic

    first: dict[str, Path] = {}
    diags = []
    for path, spec in loaded:
        if spec.name in first:
            diags.append(
                diagnostic(
                    str(path),
                    spec.source_map,
                    "name",
                    f"{spec.name!r} is also the name of {_p(first[spec.name])} in this command: "
                    "their outputs would collide (give each design its own name)",
                )
            )
        first.setdefault(spec.name, path)
    if diags:
        _guard(lambda: _raise(SpecError(diags)))


def _raise(e: Exception) -> None:
    raise e


def _spec_sha256(path: Path) -> str:
    import hashlib

    return hashlib.sha256(path.read_bytes()).hexdigest()


def _default_out(spec_name: str) -> Path:
    return Path("generated") / spec_name


SpecArg = Annotated[Path, typer.Argument(help="Spec file (YAML).", show_default=False)]


@app.command()
def check(specs: Annotated[list[Path], typer.Argument(help="Spec files.")]) -> None:
    """Load, type-check and analyse specs (topology, assembly, synthesis, and rendering
    the outputs in memory) without writing anything."""
    from compiler.emit import artifacts
    from compiler.pipeline import ArmCompileResult, compile_spec
    from compiler.spec.loader import load_spec

    seen = []
    for spec_path in specs:
        result = _guard(lambda p=spec_path: compile_spec(load_spec(str(p))))  # type: ignore[misc]
        _guard(lambda r=result: artifacts(r))  # type: ignore[misc]
        seen.append((spec_path, result.spec))
        _distinct_names(seen)
        if isinstance(result, ArmCompileResult):  # a serial arm
            arm = result.spec.arm
            typer.echo(
                f"{_p(spec_path)}: ok: serial arm, {len(arm.links)} links, "
                f"{len(arm.discs)} discs, {len(result.balanced.bodies)} bodies balanced, "
                f"strategy {result.spec.strategy}"
            )
            continue
        m = result.balanced
        typer.echo(
            f"{_p(spec_path)}: ok: {len(m.bodies)} bodies, {len(m.joints)} joints, "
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
    from compiler.output import (
        MANIFEST,
        check_replaceable,
        manifest_text,
        stale_files,
        write_atomically,
    )

    if out is not None and len(specs) > 1:
        typer.echo("error: -o/--out takes a single spec", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    rendered = []
    names: list[tuple[Path, str]] = []
    for spec_path in specs:
        name, files = _guard(
            lambda p=spec_path: cache.compiled(str(p), _compile_files, use=not no_cache)  # type: ignore[misc]
        )
        sha = _guard(lambda p=spec_path: _spec_sha256(p))  # type: ignore[misc]
        manifest = manifest_text("balance compile", files, spec={"name": name, "sha256": sha})
        rendered.append((spec_path, out or _default_out(name), {**files, MANIFEST: manifest}))
        names.append((spec_path, name))
        if len({n for _, n in names}) < len(names):  # located at the spec's `name`: load it
            from compiler.spec.loader import load_spec

            _distinct_names([(p, _guard(lambda p=p: load_spec(str(p)))) for p, _ in names])  # type: ignore[misc]
    stale_any = False
    if not check_only:  # every output is checked before the first is written
        for _, out_dir, _ in rendered:
            _guard(lambda d=out_dir: check_replaceable(d))  # type: ignore[misc]
    for spec_path, out_dir, files in rendered:
        if check_only:
            stale = stale_files(out_dir, files)
            if stale:
                stale_any = True
                typer.echo(f"{_p(spec_path)}: {_p(out_dir)} is stale: {', '.join(stale)}", err=True)
            else:
                typer.echo(f"{_p(spec_path)}: {_p(out_dir)} is up to date")
        else:
            manifest = files.pop(MANIFEST)
            _guard(lambda d=out_dir, f=files, m=manifest: write_atomically(d, f, m))  # type: ignore[misc]
            typer.echo(f"{_p(spec_path)}: wrote {_p(out_dir)}/ ({', '.join(files)})")
    if stale_any:
        typer.echo("run `balance compile` on these specs and commit the result", err=True)
        raise typer.Exit(EXIT_FAILED)


@app.command()
def verify(
    targets: Annotated[
        list[Path], typer.Argument(help="Spec files, or compiled directories (compile's output).")
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--out",
            help="Where plots, CSV and JSON go (default build/verify/<name>/; for a spec also "
            "its models, in model/).",
        ),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
    dynamic: Annotated[
        bool, typer.Option("--dynamic/--no-dynamic", help="Also run the SAP simulation check.")
    ] = True,
) -> None:
    """Check designs in Drake from their files: exact (momentum along the drive and at random
    states, every joint state closed from the SDFormat's own numbers) and dynamic (SAP
    simulation of the emitted plant.py). A spec is compiled and its artifacts written to
    <out>/model/ first; a compiled directory is checked as it is on disk (no artifact in it
    is written: only the verdict, verification.tex and .json, that derivation.tex shows).
    Exit 1 if any check fails."""
    import json

    from compiler.emit import artifacts
    from compiler.output import (
        check_replaceable,
        claim_directory,
        finish_claim,
        manifest_text,
        write_atomically,
    )
    from compiler.pipeline import load_and_compile

    if out is not None and len(targets) > 1:
        typer.echo("error: -o/--out takes a single spec or directory", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    jobs: list[tuple[Path, Any, Path]] = []  # (models directory, compile result, report dir)
    compiled_specs: list[tuple[Path, Any]] = []
    for target in targets:  # every spec is compiled (and its errors reported) first
        if target.is_dir():
            from compiler.verify.plan import design_name

            name = _guard(lambda t=target: design_name(t))  # type: ignore[misc]
            report_dir = out or Path("build") / "verify" / name
            if report_dir.resolve().is_relative_to(target.resolve()):
                typer.echo(
                    f"error: {_p(report_dir)}: inside the verified directory {_p(target)}, "
                    "where verify writes nothing but its verdict; choose another -o",
                    err=True,
                )
                raise typer.Exit(EXIT_BAD_INPUT)
            jobs.append((target, None, report_dir))
            continue
        result = _guard(lambda p=target: load_and_compile(str(p)))  # type: ignore[misc]
        files = _guard(lambda r=result: artifacts(r))  # type: ignore[misc]
        out_dir = out or Path("build") / "verify" / result.spec.name
        jobs.append((out_dir / "model", (result, files), out_dir))
        compiled_specs.append((target, result.spec))
        _distinct_names(compiled_specs)
    for _, _, out_dir in jobs:  # every output is checked before the first is written
        _guard(lambda d=out_dir: check_replaceable(d, results=True))  # type: ignore[misc]
    from compiler.verify.report import VerificationError, verify_directory

    reports = []
    for models_at, compiled, out_dir in jobs:
        _guard(lambda d=out_dir: claim_directory(d, "balance verify"))  # type: ignore[misc]
        try:
            if compiled is not None:
                model = manifest_text("balance verify", compiled[1])
                _guard(lambda d=models_at, f=compiled[1], m=model: write_atomically(d, f, m))  # type: ignore[misc]
            report = _guard(
                lambda d=models_at, o=out_dir, c=compiled: verify_directory(  # type: ignore[misc]
                    d, o, compiled=None if c is None else c[0], dynamic=dynamic
                )
            )
            from compiler.verify.verdict import write_verdict

            _guard(lambda d=models_at, r=report: write_verdict(d, r))  # type: ignore[misc]
        except VerificationError as e:
            typer.echo(f"FAIL: {_p(e)}", err=True)
            raise typer.Exit(EXIT_FAILED) from None
        finally:
            finish_claim(out_dir, "balance verify")
        reports.append(report)
        if not as_json:
            typer.echo(report.table())
            typer.echo(f"plots and CSV: {_p(out_dir)}/")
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
        if hasattr(r, "summary_row"):  # a serial arm: its own figures
            lines.append(r.summary_row())
            continue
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

    from compiler.output import check_replaceable, claim_directory, finish_claim
    from compiler.spec.loader import load_spec
    from compiler.sweep import paper_values, plot, study_for, to_csv
    from compiler.sweep import sweep as run_sweep

    if parameter != "alpha":
        typer.echo(f"error: cannot sweep {parameter!r}: the sweepable parameter is alpha", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if points is not None and points < 3:
        typer.echo("error: --points must be >= 3", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    loaded_any = _guard(lambda: load_spec(str(spec)))
    from compiler.ir.config import LoadedSpec

    if not isinstance(loaded_any, LoadedSpec):
        typer.echo(f"error: {_p(spec)}: a serial arm has no free angle alpha to sweep", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    loaded = loaded_any
    out_dir = out or Path("build") / "sweep" / loaded.name
    _guard(
        lambda: check_replaceable(out_dir, results=True)
    )  # before the work, again before writing
    study = _guard(lambda: study_for(loaded))
    points = points or study.cfg.sweep_points
    t0 = time.perf_counter()
    with typer.progressbar(length=points, label="alpha sweep", file=sys.stderr) as bar:
        sw, summary = _guard(lambda: run_sweep(study, loaded.verify.samples, points, bar.update))
    elapsed = time.perf_counter() - t0
    _guard(lambda: claim_directory(out_dir, "balance sweep"))
    try:
        csv_path = out_dir / f"{loaded.name}_alpha_sweep.csv"
        _guard(lambda: csv_path.write_text(to_csv(study, sw), encoding="utf-8"))
        paper_alpha, paper_ratio = paper_values(loaded)
        cites = paper_alpha is not None or paper_ratio is not None
        figures = _guard(lambda: plot(study, sw, summary, out_dir, loaded.name, cites))
    finally:
        finish_claim(out_dir, "balance sweep")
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


WorkersOpt = Annotated[
    int | None,
    typer.Option("--workers", min=1, help="Run on a local Dask cluster of N worker processes."),
]
SchedulerOpt = Annotated[
    str | None,
    typer.Option(
        "--scheduler",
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
        from compiler.design_space.backend import BackendError, dask_available

        if not dask_available():
            _guard(lambda: _raise(BackendError("")))
    return scheduler


def _linkage(loaded: Any, path: Path) -> None:
    """Studies and tolerances take planar linkages (exit 2, located, for a serial arm)."""
    from compiler.errors import SpecError, diagnostic
    from compiler.ir.config import LoadedSpec

    if not isinstance(loaded, LoadedSpec):
        msg = "study and tolerance take a planar-linkage spec, not a serial arm"
        d = diagnostic(str(path), loaded.source_map, "mechanism.kind", msg)
        _guard(lambda: _raise(SpecError([d])))


@app.command()
def study(
    spec: SpecArg,
    study_file: Annotated[Path, typer.Argument(help="Study file (YAML, specs/studies/).")],
    out: Annotated[
        Path | None,
        typer.Option("-o", "--out", help="Output directory (default build/study/<name>/)."),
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
    spec_text = _guard(lambda: spec.read_text(encoding="utf-8"))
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


@app.command()
def tolerance(
    spec: SpecArg,
    out: Annotated[
        Path | None,
        typer.Option("-o", "--out", help="Output directory (default build/tolerance/<name>/)."),
    ] = None,
    study_file: Annotated[
        Path | None,
        typer.Option("--study", help="Take the tolerances from this study file's tolerance:."),
    ] = None,
    samples: Annotated[
        int | None, typer.Option(min=10, help="Monte Carlo samples (default 10000).")
    ] = None,
    seed: Annotated[int | None, typer.Option(min=0, help="Seed (default 0).")] = None,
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
    loaded = _guard(lambda: load_spec(str(spec)))
    _linkage(loaded, spec)
    tol = default_tolerance()
    if study_file is not None:
        text = _guard(lambda: spec.read_text(encoding="utf-8"))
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
