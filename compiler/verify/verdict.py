"""The verdict of `balance verify` beside the artifacts it checked, for the derivation.

derivation.tex ends its first page with `\\IfFileExists{verification.tex}{\\input{...}}`:
verify writes `verification.tex` (the verdict and every criterion, LaTeX) and
`verification.json` (the same, for tools) into the compiled directory it checked, so that
the next build of the derivation shows the verdict. These two files are the only ones
verify ever writes into a compiled directory; the artifacts and the manifest are never
touched. A compiled directory owns them by rule (compiler/output.py, VERIFY_FILES), so
compile may replace the directory (a recompile removes a verdict of the old artifacts, as
it should) and `compile --check` does not count them as stray; a directory without the
tool's compile manifest is left alone. Both files are deterministic (no dates);
generated/ ignores them (.gitignore), so `make demo` leaves the work tree clean."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from compiler.emit.escape import fmt, latex_escape
from compiler.errors import CompilerError, Diagnostic
from compiler.output import MANIFEST, TOOL, VERIFY_FILES, parent_lock, write_report_file
from compiler.verify.files import DirectoryFiles, RefusedFile

VERDICT_TEX, VERDICT_JSON = VERIFY_FILES


def _criteria(report: Any) -> list[tuple[str, float, float, bool]]:
    """(name, value, limit, passed) of every criterion, whatever the report's kind."""
    out = []
    for c in report.criteria:
        if isinstance(c, tuple):
            name, value, limit, ok = c
        else:
            name, value, limit, ok = c.name, c.value, c.limit, c.passed
        out.append((str(name), float(value), float(limit), bool(ok)))
    return out


def _claims_verify_files(files: DirectoryFiles) -> bool:
    from compiler.limits import loads_json

    try:
        doc = loads_json(files.read_bytes(MANIFEST))
    except (OSError, ValueError, RefusedFile):
        return False
    entries = doc.get("entries") if isinstance(doc, dict) else None
    return (
        isinstance(doc, dict)
        and doc.get("tool") == TOOL
        and isinstance(entries, dict)
        and "design.json" in entries
    )


class ChangedWhileRead(CompilerError):
    """The directory no longer holds the bytes verify judged: no verdict (exit 2)."""

    def __init__(self, directory: Path, changed: list[str]):
        names = ", ".join(changed[:5]) + (
            f" and {len(changed) - 5} more" if len(changed) > 5 else ""
        )
        super().__init__(
            [
                Diagnostic(
                    str(directory),
                    0,
                    0,
                    "",
                    f"changed while balance verify read it ({names}): no verdict written "
                    "(the report is of the files as they were read); run balance verify again",
                )
            ]
        )


def _math(x: float) -> str:
    if not math.isfinite(x):
        return r"\infty" if x > 0 else r"-\infty"
    s = fmt(x, 3)
    if "e" in s:
        mant, exp = s.split("e")
        return (f"{mant[:-1]}" if mant in ("1", "-1") else f"{mant}\\times ") + f"10^{{{exp}}}"
    return s


def verdict_tex(
    name: str,
    criteria: Iterable[tuple[str, float, float, bool]],
    sha: str,
    dynamic_run: bool = True,
) -> str:
    rows = list(criteria)
    passed = all(ok for *_, ok in rows)
    failed = [n for n, *_, ok in rows if not ok]
    head = (
        r"\textbf{Verification:} \textbf{PASS}, all "
        f"{len(rows)} criteria met"
        if passed
        else r"\textbf{Verification:} \textbf{FAIL}, "
        + f"{len(failed)} of {len(rows)} criteria not met ("
        + ", ".join(rf"\texttt{{{latex_escape(n)}}}" for n in failed)
        + ")"
    )
    lines = [
        "% written by balance verify: its verdict on the artifacts of this directory",
        head
        + r" (\texttt{balance verify}, Drake, from the files of \texttt{"
        + latex_escape(name)
        + r"}; \texttt{design.json} SHA-256 \texttt{"
        + sha[:12]
        + r"}\dots)"
        + ("." if dynamic_run else r"; the dynamic check (SAP simulation) was not run."),
    ]
    # two criteria a row when there are many, so that the verdict stays on page 1
    cols = 2 if len(rows) > 8 else 1
    half = -(-len(rows) // cols)
    cells = [
        rf"\texttt{{{latex_escape(n)}}} & ${_math(value)}$ & ${_math(limit)}$ & "
        + ("pass" if ok else r"\textbf{fail}")
        for n, value, limit, ok in rows
    ]
    lines += [
        r"\begin{center}" + (r"\scriptsize" if cols == 2 else r"\footnotesize"),
        r"\begin{tabular}{@{}" + r" @{\quad}".join(["l r r l"] * cols) + "@{}}",
        r"\toprule",
        " & ".join([r"criterion & value & limit &"] * cols) + r" \\",
        r"\midrule",
    ]
    for i in range(half):
        row = [cells[i + k * half] if i + k * half < len(cells) else "& & &" for k in range(cols)]
        lines.append(" & ".join(row) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", r"\end{center}", ""]
    return "\n".join(lines)


def write_verdict(files: DirectoryFiles | Path | str, report: Any) -> bool:
    """Write verification.tex and verification.json into the compiled directory that
    `report` judged, as `files` read it; False (nothing written) when it has no compile
    manifest of the tool. Under the lock compile holds while it replaces a directory, and
    only if the directory still holds every byte verify read (else `ChangedWhileRead`):
    the verdict and its design.json hash always belong to the files beside them."""
    if not isinstance(files, DirectoryFiles):
        files = DirectoryFiles(files)  # the files as they are now
    directory = files.directory
    with parent_lock(directory):
        if not _claims_verify_files(files):
            return False
        changed = files.changed()
        if changed:
            raise ChangedWhileRead(directory, changed)
        _write(directory, report, files.sha256("design.json"))
    return True


def _write(directory: Path, report: Any, sha: str) -> None:
    rows = _criteria(report)
    dynamic_run = getattr(report, "dynamic", True) is not None  # None: --no-dynamic
    doc = {
        "tool": TOOL,
        "writer": "balance verify",
        "design_sha256": sha,
        "passed": all(ok for *_, ok in rows),
        "dynamic_check_run": dynamic_run,
        "criteria": [
            {"name": n, "value": v if math.isfinite(v) else None, "limit": lim, "passed": ok}
            for n, v, lim, ok in rows
        ],
    }
    write_report_file(directory / VERDICT_JSON, json.dumps(doc, indent=2) + "\n")
    write_report_file(
        directory / VERDICT_TEX, verdict_tex(str(report.name), rows, sha, dynamic_run)
    )
