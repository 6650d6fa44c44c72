"""The `balance view` command (registered by compiler/cli.py): arguments, the output
path's rule (compiler.view.page), one summary line."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated

import typer


def view_cmd(
    target: Annotated[
        Path,
        typer.Argument(
            metavar="SPEC|DIR",
            help="A spec (YAML), or a compiled directory (compile's output).",
            show_default=False,
        ),
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--out",
            metavar="FILE",
            help="The HTML file to write (default build/view/NAME.html).",
        ),
    ] = None,
) -> None:
    """Write one self-contained HTML page (opens offline) that animates every design stage
    side by side over one cycle: the shaking force as an arrow at the frame, the shaking
    moment as a disc, the centre of mass and its path. A compiled directory is read, never
    written; a spec is compiled in memory."""
    from compiler.cli_common import EXIT_BAD_INPUT, _guard, _kind_of, _p
    from compiler.cli_output import error, progress
    from compiler.output import write_report_file
    from compiler.view.page import check_page_path
    from compiler.view.run import steps, view

    kind = _kind_of(target)
    if not kind:
        error(f"{_p(target)}: no such spec or directory")
        raise typer.Exit(EXIT_BAD_INPUT)
    if out is not None:
        if kind == "dir" and out.resolve().is_relative_to(target.resolve()):
            error(
                f"{_p(out)}: inside the viewed directory {_p(target)}, which view "
                "never writes into; choose another -o"
            )
            raise typer.Exit(EXIT_BAD_INPUT)
        _guard(lambda: check_page_path(out))
    with progress("balance view", steps(target)) as bar:
        result = _guard(lambda: view(target, bar.step))
    if out is None and not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", result.motion.name):
        error(f"{_p(target)}: the design's name {result.motion.name!r} is not a file name; give -o")
        raise typer.Exit(EXIT_BAD_INPUT)
    path = out or Path("build") / "view" / f"{result.motion.name}.html"
    _guard(lambda: check_page_path(path))
    _guard(lambda: write_report_file(path, result.html))
    peaks = ", ".join(f"{s.stage} {s.peak_force:.3g} N" for s in result.motion.stages)
    typer.echo(
        f"wrote {_p(path)} ({len(result.html.encode('utf-8')) / 1e6:.1f} MB, "
        f"{len(result.motion.stages)} stages, {result.motion.t.size} frames; peak shaking "
        f"force: {peaks}; {result.seconds:.2f} s)"
    )
