"""`balance`: the command line. Thin: parse arguments, call the pipeline, map errors to
exit codes (2: bad spec or infeasible design, 1: stale output or failed verification,
3: an internal error, i.e. a bug of the compiler: one line, no traceback unless
BALANCE_TRACEBACK=1)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from compiler.cli_common import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_INTERNAL,
    JsonOpt,
    SpecsArg,
    _default_out,
    _distinct_names,
    _guard,
    _kind_of,
    _p,
    _steps,
)
from compiler.cli_output import (
    conventional_help,
    document,
    error,
    paint,
    summary_table,
    verify_line,
    warning_printer,
)

conventional_help()

app = typer.Typer(
    add_completion=True,  # --install-completion / --show-completion (bash, zsh, fish)
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # click's plain help: paragraphs rewrapped, no colour, no type labels
    context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100},
    help="Compile YAML mechanism specs into dynamically balanced designs and verify them in Drake.",
)


def _version(value: bool) -> None:
    if value:
        from compiler.version import TOOL, tool_version

        typer.echo(f"{TOOL} {tool_version()}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option(
            "--version",
            "-V",
            callback=_version,
            is_eager=True,
            help="Print the version and exit.",
        ),
    ] = False,
) -> None:
    """Compile YAML mechanism specs into dynamically balanced designs and verify them in
    Drake. Exit codes: 0 done, 1 verification failed or output stale, 2 bad spec or command
    line, 3 internal error."""
    from compiler.errors import set_warning_sink

    set_warning_sink(warning_printer())


@app.command(short_help="Check specs without writing anything.")
def check(
    specs: SpecsArg,
    as_json: JsonOpt = False,
    expanded: Annotated[
        bool,
        typer.Option(
            "--expanded",
            help="Print each spec with its shorthands (legs, DH rows) written out as bodies and "
            "joints, as YAML that loads to the same mechanism; nothing is compiled.",
        ),
    ] = False,
) -> None:
    """Load, type-check and analyse specs (topology, assembly, synthesis, and rendering the
    outputs in memory) without writing anything."""
    from compiler import documents

    if expanded:
        from compiler.spec.sugar.emit import expand_file

        if as_json:
            error("--expanded prints YAML: it does not combine with --json")
            raise typer.Exit(EXIT_BAD_INPUT)
        texts = []
        for spec_path in specs:
            _guard(lambda p=spec_path: documents.load(str(p)))  # type: ignore[misc]
            texts.append(_guard(lambda p=spec_path: expand_file(str(p))))  # type: ignore[misc]
        typer.echo("\n".join(texts), nl=False)
        return
    seen = []
    docs = []
    bar = _steps("check", len(specs))
    for spec_path in specs:
        bar.show(_p(spec_path))
        doc = _guard(lambda p=spec_path: documents.load(str(p)))  # type: ignore[misc]
        compiled = _guard(lambda d=doc: documents.compile_document(d))  # type: ignore[misc]
        bar.step()
        seen.append((spec_path, doc))
        _distinct_names(seen)
        kind, fields, line = doc.format.describe(compiled.result)
        docs.append({"spec": str(spec_path), "name": doc.name, "ok": True, "kind": kind, **fields})
        if not as_json:
            typer.echo(f"{_p(spec_path)}: {paint('ok', 'green')}: {line}")
    bar.close() if bar.on else None
    if as_json:
        typer.echo(document("check", specs=docs))


@app.command("compile", short_help="Compile specs into models, a plant script, a derivation.")
def compile_(
    specs: SpecsArg,
    out: Annotated[
        Path | None,
        typer.Option(
            "-o", "--out", metavar="DIR", help="Output directory (default generated/<spec name>/)."
        ),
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
    as_json: JsonOpt = False,
) -> None:
    """Compile specs into SDFormat models, a pydrake plant script, a LaTeX derivation and a
    design record. Outputs of a spec compiled before by the same compiler come from the
    compile cache (compiler/cache.py; outside the repository)."""
    import hashlib

    from compiler import cache, documents
    from compiler.output import MANIFEST, manifest_text
    from compiler.spec.source import read_spec_bytes, spec_text

    if out is not None and len(specs) > 1:
        error("-o/--out takes a single spec")
        raise typer.Exit(EXIT_BAD_INPUT)
    rendered = []
    texts: dict[Path, str] = {}
    names: list[tuple[Path, str]] = []
    bar = _steps("compile", len(specs))
    for spec_path in specs:
        bar.show(_p(spec_path))
        data = _guard(lambda p=spec_path: read_spec_bytes(str(p)))  # type: ignore[misc]
        text = _guard(lambda p=spec_path, d=data: spec_text(d, str(p)))  # type: ignore[misc]
        texts[spec_path] = text  # every input is read once (a pipe cannot be read twice)
        name, files = _guard(
            lambda p=spec_path, d=data, t=text: cache.compiled(  # type: ignore[misc]
                str(p), d, lambda: documents.compile_text(t, str(p)), use=not no_cache
            )
        )
        sha = hashlib.sha256(data).hexdigest()
        manifest = manifest_text("balance compile", files, spec={"name": name, "sha256": sha})
        rendered.append((spec_path, out or _default_out(name), {**files, MANIFEST: manifest}))
        names.append((spec_path, name))
        bar.step()
        if len({n for _, n in names}) < len(names):  # located at the spec's `name`: load it
            _distinct_names(
                [(p, _guard(lambda p=p: documents.load_text(texts[p], str(p)))) for p, _ in names]  # type: ignore[misc]
            )
    if bar.on:
        bar.close()
    docs, stale_any = _write_or_check(rendered, dict(names), check_only, as_json)
    if as_json:
        typer.echo(document("compile", check=check_only, up_to_date=not stale_any, specs=docs))
    if stale_any:
        typer.echo("run `balance compile` on these specs and commit the result", err=True)
        raise typer.Exit(EXIT_FAILED)


def _write_or_check(
    rendered: list[tuple[Path, Path, dict[str, str]]],
    names: dict[Path, str],
    check_only: bool,
    as_json: bool,
) -> tuple[list[dict[str, Any]], bool]:
    """Write every spec's outputs (each output directory checked replaceable before the
    first is written), or with --check compare them with the disk; returns the JSON
    entries and whether any is stale."""
    from compiler.output import MANIFEST, check_replaceable, stale_files, write_atomically

    stale_any = False
    docs = []
    if not check_only:  # every output is checked before the first is written
        for _, out_dir, _ in rendered:
            _guard(lambda d=out_dir: check_replaceable(d))  # type: ignore[misc]
    for spec_path, out_dir, files in rendered:
        name = names[spec_path]
        entry: dict[str, Any] = {"spec": str(spec_path), "name": name, "out": str(out_dir)}
        if check_only:
            stale = stale_files(out_dir, files)
            entry |= {"status": "stale" if stale else "up_to_date", "stale": stale}
            if stale:
                stale_any = True
                typer.echo(f"{_p(spec_path)}: {_p(out_dir)} is stale: {', '.join(stale)}", err=True)
            elif not as_json:
                typer.echo(f"{_p(spec_path)}: {_p(out_dir)} is up to date")
        else:
            manifest = files.pop(MANIFEST)
            _guard(lambda d=out_dir, f=files, m=manifest: write_atomically(d, f, m))  # type: ignore[misc]
            entry |= {"status": "written", "files": sorted(files)}
            if not as_json:
                typer.echo(f"{_p(spec_path)}: wrote {_p(out_dir)}/ ({', '.join(files)})")
        docs.append(entry)
    return docs, stale_any


@app.command(short_help="Verify designs in Drake (exact and dynamic).")
def verify(
    targets: Annotated[
        list[Path],
        typer.Argument(
            help="Spec files, or compiled directories (compile's output).", metavar="TARGET"
        ),
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--out",
            metavar="DIR",
            help="Where plots, CSV and JSON go (default build/verify/<name>/; for a spec also "
            "its models, in model/).",
        ),
    ] = None,
    as_json: JsonOpt = False,
    dynamic: Annotated[
        bool,
        typer.Option(
            "--dynamic/--no-dynamic",
            help="Also run the SAP simulation check: it runs the directory's plant.py "
            "(a subprocess, time limit $BALANCE_PLANT_TIME_LIMIT s, default 900).",
        ),
    ] = True,
    quiet: Annotated[
        bool, typer.Option("-q", "--quiet", help="Print nothing but errors; the exit code tells.")
    ] = False,
    detail: Annotated[
        bool,
        typer.Option(
            "-d",
            "--detail",
            help="Print every check, criterion and figure (the full table) of each spec, "
            "not one line.",
        ),
    ] = False,
) -> None:
    """Check designs in Drake from their files: exact (momentum along the drive and at random
    states, every joint state closed from the SDFormat's own numbers) and dynamic (SAP
    simulation of the emitted plant.py: verifying a directory executes its plant.py, which
    --no-dynamic does not; docs/security.md). A spec is compiled and its artifacts written to
    <out>/model/ first; a compiled directory is checked as it is on disk (no artifact in it
    is written: only the verdict, verification.tex and .json, that derivation.tex shows).
    One line per spec (--detail: the full report; --quiet: none). Exit 1 if any check
    fails."""
    from compiler.output import check_replaceable

    if out is not None and len(targets) > 1:
        error("-o/--out takes a single spec or directory")
        raise typer.Exit(EXIT_BAD_INPUT)
    jobs, read = _verify_jobs(targets, out)
    for _, _, out_dir in jobs:  # every output is checked before the first is written
        _guard(lambda d=out_dir: check_replaceable(d, results=True))  # type: ignore[misc]
    reports = []
    bar = _steps("verify", len(jobs))
    for (models_at, compiled, out_dir), target in zip(jobs, targets, strict=True):
        bar.show(_p(target))
        report = _verify_one(models_at, compiled, out_dir, dynamic, read.get(models_at))
        bar.step()
        reports.append((target, out_dir, report))
        if as_json or quiet:
            continue
        if detail:
            typer.echo(report.table())
            typer.echo(f"plots and CSV: {_p(out_dir)}/")
            typer.echo("")
        else:
            typer.echo(verify_line(_p(target), report, _p(out_dir)))
    if bar.on:
        bar.close()
    _verify_summary(reports, as_json, detail)


def _verify_one(
    models_at: Path, compiled: Any, out_dir: Path, dynamic: bool, files: Any | None
) -> Any:
    """One target's check into its claimed report directory: a compiled spec's models
    written first, the checks on its files as read once (`files`, else read now), the
    verdict beside the models after; a failed check exits 1."""
    from compiler import documents
    from compiler.output import claim_directory, finish_claim, manifest_text, write_atomically
    from compiler.verify.files import DirectoryFiles
    from compiler.verify.plan import VerificationError

    _guard(lambda: claim_directory(out_dir, "balance verify"))
    try:
        if compiled is not None:
            model = manifest_text("balance verify", compiled.files)
            _guard(lambda: write_atomically(models_at, compiled.files, model))
        files = files or DirectoryFiles(models_at)
        with files.active():
            report = _guard(lambda: documents.verify(models_at, out_dir, compiled, dynamic))
        from compiler.verify.verdict import write_verdict

        _guard(lambda: write_verdict(files, report))
    except VerificationError as e:
        typer.echo(f"{paint('FAIL', 'red', err=True)}: {_p(e)}", err=True)
        raise typer.Exit(EXIT_FAILED) from None
    finally:
        finish_claim(out_dir, "balance verify")
    return report


def _verify_jobs(
    targets: list[Path], out: Path | None
) -> tuple[list[tuple[Path, Any, Path]], dict[Path, Any]]:
    """(models directory, compile result or None, report directory) per target: a compiled
    directory as it is, a spec compiled first (and its errors reported) into <out>/model/;
    and each compiled directory's files, read once (compiler/verify/files.py)."""
    from compiler import documents
    from compiler.verify.files import DirectoryFiles

    jobs: list[tuple[Path, Any, Path]] = []  # (models directory, compile result, report dir)
    compiled_specs: list[tuple[Path, Any]] = []
    read: dict[Path, DirectoryFiles] = {}
    for target in targets:  # every spec is compiled (and its errors reported) first
        if _kind_of(target) == "dir":
            files = read[target] = DirectoryFiles(target)
            with files.active():
                name = _guard(lambda t=target: documents.design_name(t))  # type: ignore[misc]
            report_dir = out or Path("build") / "verify" / name
            if report_dir.resolve().is_relative_to(target.resolve()):
                error(
                    f"{_p(report_dir)}: inside the verified directory {_p(target)}, "
                    "where verify writes nothing but its verdict; choose another -o"
                )
                raise typer.Exit(EXIT_BAD_INPUT)
            jobs.append((target, None, report_dir))
            continue
        compiled = _guard(lambda p=target: documents.compile_path(str(p)))  # type: ignore[misc]
        out_dir = out or Path("build") / "verify" / compiled.name
        jobs.append((out_dir / "model", compiled, out_dir))
        compiled_specs.append((target, compiled.document))
        _distinct_names(compiled_specs)
    return jobs, read


def _verify_summary(reports: list[tuple[Path, Path, Any]], as_json: bool, detail: bool) -> None:
    """The JSON document or the summary table of several reports; exit 1 if any failed."""
    import json

    if as_json:
        docs = [
            {"target": str(t), "out": str(o), "report": json.loads(r.to_json())}
            for t, o, r in reports
        ]
        passed = all(r.passed for _, _, r in reports)
        typer.echo(document("verify", passed=passed, specs=docs))
    elif detail and len(reports) > 1:
        typer.echo(summary_table([r for _, _, r in reports]))
    if not all(r.passed for _, _, r in reports):
        raise typer.Exit(EXIT_FAILED)


from compiler.cli_new import new  # noqa: E402 (after the app it registers on)
from compiler.cli_study import study, tolerance  # noqa: E402
from compiler.cli_sweep import sweep  # noqa: E402
from compiler.view.command import view_cmd  # noqa: E402

app.command(short_help="Sweep the free angle alpha: CSV and plots.")(sweep)
app.command(short_help="Write a commented starter spec (fourbar, slider-crank, fivebar).")(new)
app.command(short_help="Run a design-space study: CSV table and plots.")(study)
app.command(short_help="Monte Carlo over manufacturing tolerances.")(tolerance)
app.command("view", short_help="Animate the design stages in one offline HTML page.")(view_cmd)


def main() -> None:
    """The console entry point: `app`, with a last line of defence. A compiler error is
    reported (and exits) inside the commands; anything else reaching here is a bug."""
    import os

    try:
        app(prog_name="balance")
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
