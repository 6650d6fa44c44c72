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

from compiler.emit.latex import render_tex
from compiler.emit.tex import Tex, math_number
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


def _number(x: float) -> dict[str, object]:
    """A criterion's value or limit as the template prints it: 3 significant digits, or
    infinite (`inf` +1 or -1)."""
    if not math.isfinite(x):
        return {"inf": 1 if x > 0 else -1, "text": ""}
    return {"inf": 0, "text": Tex(math_number(x, 3))}


def verdict_tex(
    name: str,
    criteria: Iterable[tuple[str, float, float, bool]],
    sha: str,
    dynamic_run: bool = True,
) -> str:
    """verification.tex (templates/verification.tex.j2): the verdict line and every
    criterion, two to a row when there are many, so that the verdict stays on page 1."""
    rows = list(criteria)
    cols = 2 if len(rows) > 8 else 1
    half = -(-len(rows) // cols)
    cells = [
        {"name": n, "value": _number(value), "limit": _number(limit), "ok": ok}
        for n, value, limit, ok in rows
    ]
    table = [
        [cells[i + k * half] if i + k * half < len(cells) else None for k in range(cols)]
        for i in range(half)
    ]
    return render_tex(
        "verification.tex.j2",
        name=name,
        sha=sha[:12],
        passed=all(ok for *_, ok in rows),
        failed=[n for n, *_, ok in rows if not ok],
        count=len(rows),
        dynamic_run=dynamic_run,
        cols=cols,
        table=table,
    )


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
