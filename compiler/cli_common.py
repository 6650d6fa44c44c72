"""What every `balance` command module shares: exit codes, the error guard (compiler errors
become located one-line messages and exit 2), argument types. Imports nothing of
compiler.cli, so command modules registered on the app (cli_new, cli_study) and
`python -m compiler.cli` see one copy of everything."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer

from compiler.cli_output import Progress, error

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
            error(str(d))
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as e:  # a file the user named cannot be read or written
        from compiler.errors import printable

        error(f"{printable(e.filename or '')}: {printable(e.strerror)}")
        raise typer.Exit(EXIT_BAD_INPUT) from None


def _kind_of(path: Path) -> str:
    """ "dir", "file" (anything else that exists) or "" (nothing there); a path the system
    cannot even look up (a name too long, a loop of symlinks) is exit 2, located."""
    import stat

    try:
        st = path.stat()
    except (FileNotFoundError, NotADirectoryError):
        return ""
    except OSError as e:
        err = e
        _guard(lambda: _raise(err))
        raise
    return "dir" if stat.S_ISDIR(st.st_mode) else "file"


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


def _default_out(spec_name: str) -> Path:
    return Path("generated") / spec_name


SpecArg = Annotated[
    Path, typer.Argument(help="Spec file (YAML).", show_default=False, metavar="SPEC")
]
SpecsArg = Annotated[list[Path], typer.Argument(help="Spec files (YAML).", metavar="SPEC")]
JsonOpt = Annotated[
    bool,
    typer.Option("--json", help="Print one JSON document on stdout (schema: docs/cli-json.md)."),
]


def _steps(label: str, n: int) -> Progress:
    """Progress over several specs (a terminal only, and only when there are several)."""
    bar = Progress(label, n)
    bar.on = bar.on and n > 1
    return bar
