"""`balance robot compile|verify`: planar parallel robots (docs/robots.md). Thin, as
compiler/cli.py: exit 2 for a bad spec or an infeasible design (located), 1 for a stale
output or a failed verification."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

robot_app = typer.Typer(
    no_args_is_help=True, help="Planar parallel robots with prismatic legs (3-RPR)."
)


def _load(path: Path):  # type: ignore[no-untyped-def]
    from compiler.errors import Diagnostic, SpecError
    from compiler.spec.robot import load_robot_text

    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise SpecError([Diagnostic(str(path), 1, 1, "", f"cannot read the spec: {e}")]) from None
    if _top_key(text) == "block":
        from compiler.spec.block import load_block_text

        return load_block_text(text, str(path))
    return load_robot_text(text, str(path))


def _top_key(text: str) -> str | None:
    """`block` for a Scott-Russell block spec (its kind's top-level key), else None."""
    import yaml

    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return None  # the loader reports it, located
    if isinstance(root, yaml.MappingNode):
        keys = {k.value for k, _ in root.value if isinstance(k, yaml.ScalarNode)}
        if "block" in keys:
            return "block"
    return None


def _compile(lr):  # type: ignore[no-untyped-def]
    from compiler.spec.block import BlockSpecV1

    if isinstance(lr.spec, BlockSpecV1):
        from compiler.emit.block_design import block_artifacts
        from compiler.robots.block_compile import compile_block

        return block_artifacts(compile_block(lr))
    from compiler.emit.robot_design import robot_artifacts
    from compiler.robots.compile import compile_robot

    return robot_artifacts(compile_robot(lr))


@robot_app.command("compile")
def compile_robot_cmd(
    specs: Annotated[list[Path], typer.Argument(help="Robot spec files.")],
    out: Annotated[
        Path | None, typer.Option("-o", "--out", help="Output directory (one spec).")
    ] = None,
    check_only: Annotated[
        bool, typer.Option("--check", help="Compare with the output on disk; exit 1 if stale.")
    ] = False,
) -> None:
    """Compile robot specs: one SDFormat model per design stage, design.json, derivation.tex."""
    import time

    from compiler.cli import EXIT_BAD_INPUT, EXIT_FAILED, _guard, _p, _spec_sha256
    from compiler.output import MANIFEST, manifest_text, stale_files, write_atomically

    if out is not None and len(specs) > 1:
        typer.echo("error: -o/--out takes a single spec", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    stale_any = False
    for spec_path in specs:
        t0 = time.perf_counter()
        lr = _guard(lambda p=spec_path: _load(p))  # type: ignore[misc]
        files = _guard(lambda x=lr: _compile(x))  # type: ignore[misc]
        seconds = time.perf_counter() - t0
        out_dir = out or Path("generated") / lr.spec.name
        sha = _guard(lambda p=spec_path: _spec_sha256(p))  # type: ignore[misc]
        manifest = manifest_text(
            "balance robot compile", files, spec={"name": lr.spec.name, "sha256": sha}
        )
        if check_only:
            stale = stale_files(out_dir, {**files, MANIFEST: manifest})
            if stale:
                stale_any = True
                typer.echo(f"{_p(spec_path)}: {_p(out_dir)} is stale: {', '.join(stale)}", err=True)
            else:
                typer.echo(f"{_p(spec_path)}: {_p(out_dir)} is up to date")
            continue
        _guard(lambda d=out_dir, f=files, m=manifest: write_atomically(d, f, m))  # type: ignore[misc]
        typer.echo(f"{_p(spec_path)}: wrote {_p(out_dir)}/ ({', '.join(files)}) in {seconds:.2f} s")
    if stale_any:
        raise typer.Exit(EXIT_FAILED)


@robot_app.command("verify")
def verify_robot_cmd(
    directories: Annotated[list[Path], typer.Argument(help="Compiled robot directories.")],
    out: Annotated[
        Path | None,
        typer.Option(
            "-o", "--out", help="Where the CSV and the plot go (default build/verify/<dir>/)."
        ),
    ] = None,
) -> None:
    """Check compiled robots in Drake from their files alone: the shaking force and moment
    along the trajectory and the momentum at random states, balanced against original."""
    from compiler.cli import EXIT_FAILED, _guard
    from compiler.verify.robot import verify_robot_directory
    from compiler.verify.verdict import write_verdict

    failed = False
    for d in directories:
        where = out if out is not None else Path("build") / "verify" / Path(d).name
        report = _guard(lambda x=d, o=where: verify_robot_directory(x, o))  # type: ignore[misc]
        _guard(lambda x=d, r=report: write_verdict(x, r))  # type: ignore[misc]
        typer.echo(report.table())
        failed |= not report.passed
    if failed:
        raise typer.Exit(EXIT_FAILED)
