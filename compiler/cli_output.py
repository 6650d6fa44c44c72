"""What the command line prints besides the results themselves: colour (only on a
terminal, never with NO_COLOR set), progress (on stderr, only on a terminal), the one-line
verify summary and the `--json` documents (schema: docs/cli-json.md)."""

from __future__ import annotations

import json
import os
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, TextIO

import typer

if TYPE_CHECKING:
    from compiler.errors import Diagnostic

JSON_SCHEMA_VERSION = 1


def colour_on(stream: TextIO) -> bool:
    """Colour only on a terminal, and never when NO_COLOR is set to anything non-empty
    (https://no-color.org)."""
    if os.environ.get("NO_COLOR"):
        return False
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty())


def paint(text: str, colour: str, *, err: bool = False) -> str:
    stream = sys.stderr if err else sys.stdout
    return typer.style(text, fg=colour, bold=True) if colour_on(stream) else text


def verdict(passed: bool) -> str:
    return paint("PASS", "green") if passed else paint("FAIL", "red")


def error(message: str) -> None:
    """One located error line on stderr."""
    typer.echo(f"{paint('error:', 'red', err=True)} {message}", err=True)


def warning_printer() -> Callable[[Diagnostic], None]:
    """A warning sink: each located warning once, on stderr."""
    seen: set[str] = set()

    def emit(d: Diagnostic) -> None:
        line = str(d)
        if line not in seen:
            seen.add(line)
            typer.echo(f"{paint('warning:', 'yellow', err=True)} {line}", err=True)

    return emit


def interactive() -> bool:
    """Progress only when a person watches stderr."""
    isatty = getattr(sys.stderr, "isatty", None)
    return bool(isatty and isatty())


class Progress:
    """A progress line on stderr (a terminal only; nothing otherwise)."""

    def __init__(self, label: str, total: int) -> None:
        self.label, self.total, self.done = label, total, 0
        self.on = interactive()
        self.t0 = time.perf_counter()

    def step(self, what: str = "", n: int = 1) -> None:
        self.done += n
        self.show(what)

    def show(self, what: str = "") -> None:
        if not self.on:
            return
        pct = 100.0 * self.done / self.total if self.total else 100.0
        line = f"{self.label}: {self.done}/{self.total} ({pct:3.0f} %) {what}"
        sys.stderr.write("\r\033[K" + line[:200])
        sys.stderr.flush()

    def close(self) -> None:
        if self.on:
            sys.stderr.write(
                f"\r\033[K{self.label}: done in {time.perf_counter() - self.t0:.1f} s\n"
            )
            sys.stderr.flush()


@contextmanager
def progress(label: str, total: int) -> Iterator[Progress]:
    bar = Progress(label, total)
    try:
        yield bar
    finally:
        bar.close()


def verify_line(target: str, report: Any, out_dir: str) -> str:
    """One line for one verified spec: verdict, the exact ratios, peak input torques, where
    the plots went, and the failed criteria."""
    import math

    if hasattr(report, "figures_line"):  # a block: its own figures
        failed = "" if report.passed else f"; failed: {', '.join(report.failed)}"
        return (
            f"{target}: {verdict(report.passed)} {report.name} ({report.strategy}): "
            f"{report.figures_line()}; {out_dir}/{failed}"
        )
    if hasattr(report, "summary_row"):  # a serial arm: its decoupling figures
        failed = "" if report.passed else f"; failed: {', '.join(report.failed)}"
        b, o = report.figures["balanced"], report.figures["original"]
        worst = max(b.off_diagonal, b.variation, b.bias, b.gravity_variation)
        coupled = max(o.off_diagonal, o.variation, o.bias)
        return (
            f"{target}: {verdict(report.passed)} {report.name} ({report.strategy}): "
            f"decoupling {worst:.2e} (original coupling {coupled:.2e}); {out_dir}/{failed}"
        )
    moment = (
        f", moment ratio {report.moment_ratio:.2e}" if math.isfinite(report.moment_ratio) else ""
    )
    failed = "" if report.passed else f"; failed: {', '.join(report.failed)}"
    effort, unit = (
        ("input force", "N")
        if getattr(report, "first_input", "revolute") == "prismatic"
        else ("input torque", "N m")
    )
    return (
        f"{target}: {verdict(report.passed)} {report.name} ({report.strategy}): force ratio "
        f"{report.force_ratio:.2e}{moment}, peak {effort} "
        f"{report.torque_peak('original'):.4g} -> {report.torque_peak('balanced'):.4g} {unit}; "
        f"{out_dir}/{failed}"
    )


def document(command: str, **fields: Any) -> str:
    """A `--json` document: every command's starts with the same three keys."""
    from compiler.version import TOOL, tool_version

    doc = {
        "schema_version": JSON_SCHEMA_VERSION,
        "command": command,
        "tool": {"name": TOOL, "version": tool_version()},
        **fields,
    }
    return json.dumps(doc, indent=2, allow_nan=False)


def conventional_help() -> None:
    """Help in the form of the usual Unix tools: typer (0.2x) labels every argument with its
    Python annotation (`<list[Path]>`) and writes a required one as `{NAME}...`; here an
    argument is shown by its metavar alone (`SPEC...`), options by theirs (`-o DIR`)."""
    from typer.core import TyperArgument, TyperOption

    def usage_name(self: TyperArgument) -> str:
        name = self.display_name_raw
        name = name if self.required else f"[{name}]"
        return name + ("..." if self.nargs != 1 else "")

    def no_type(self: TyperArgument, ctx: Any) -> str | None:
        return None

    TyperArgument._usage_display_name = usage_name  # type: ignore[method-assign]
    TyperArgument.display_type_rich = no_type  # type: ignore[method-assign,assignment]
    # click's "[x>=1]" after a bounded option: the help text states the bound in words
    TyperOption._get_number_range_help_str = lambda self: None  # type: ignore[method-assign,assignment,return-value]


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


def sweep_document(
    spec: Any,
    loaded: Any,
    points: int,
    seconds: float,
    summary: Any,
    paper: tuple[float | None, float | None],
    files: tuple[Any, ...],
) -> str:
    """`balance sweep --json`: the admissible intervals (deg), optimum, worst, files."""
    import math

    def interval(lo: float, hi: float) -> dict[str, Any]:
        return {
            "from_deg": math.degrees(lo),
            "to_deg": math.degrees(hi) - (360.0 if hi > 2 * math.pi else 0.0),
            "through_zero": hi > 2 * math.pi,
        }

    return document(
        "sweep",
        spec=str(spec),
        name=loaded.name,
        parameter="alpha",
        points=points,
        samples=loaded.verify.samples,
        seconds=seconds,
        admissible=[interval(lo, hi) for lo, hi in summary.intervals],
        optimum={"alpha_deg": summary.optimum_deg, "peak_torque": summary.optimum_torque},
        worst={"alpha_deg": summary.worst_deg, "peak_torque": summary.worst_torque},
        reduction=summary.ratio,
        paper={"alpha_deg": paper[0], "reduction": paper[1]},
        files=[str(p) for p in files],
    )
