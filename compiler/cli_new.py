"""`balance new KIND NAME`: a starter spec (compiler/starters.py holds the kinds)."""

from __future__ import annotations

from typing import Annotated

import typer

from compiler.cli_output import error
from compiler.starters import KINDS


def new(
    kind: Annotated[
        str,
        typer.Argument(
            metavar="KIND",
            help="What to start from: " + "; ".join(f"{k}: {v.summary}" for k, v in KINDS.items()),
        ),
    ],
    name: Annotated[
        str,
        typer.Argument(metavar="NAME", help="The design's name; the spec is written to NAME.yaml."),
    ],
) -> None:
    """Write a commented starter spec NAME.yaml of the given kind, which compiles and
    verifies as written. An existing file is never overwritten (exit 2)."""
    from compiler.errors import printable
    from compiler.starters import StarterError, write_starter

    try:
        path = write_starter(kind, name)
    except StarterError as e:
        error(printable(str(e)))
        raise typer.Exit(2) from None
    except OSError as e:
        error(f"{printable(e.filename or name)}: {printable(e.strerror)}")
        raise typer.Exit(2) from None
    typer.echo(f"wrote {printable(path)} ({kind}); next: balance verify {printable(path)}")
