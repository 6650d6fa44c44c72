"""`balance study`: the points of a study in batches, streamed to disk, resumable.

Layout of the output directory (claimed with compiler.output, manifest-listed):

    study.json           what is being run: the spec's and the study file's SHA-256, the
                         number of points and the batch size (a resumed run must match it)
    parts/batch-N.csv    the rows of batch N, each written whole (temporary file + rename)
                         as soon as its task finishes, its SHA-256 recorded first in
                         parts/digests.sha256 (compiler/design_space/parts.py)
    table.csv            every row in point order, when all batches are done
    table.columns.json   units and meaning of every column
    *.png                the plots (compiler/design_space/plots.py)

A study killed at any point is resumed by the same command: the batches already on disk
(of the same study, with the digest recorded when they were written: a part cut short or
edited is run again) are kept and only the others run, so the final table is the
uninterrupted run's, byte for byte. A different spec or study file in the same directory
starts over (removing only the parts the tool wrote; a user's file there is refused).
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from compiler.design_space import backend
from compiler.design_space.evaluate import PointResult, evaluate_batch
from compiler.design_space.model import Study
from compiler.design_space.parts import Parts
from compiler.design_space.sampling import design_matrix
from compiler.design_space.table import (
    COLUMNS,
    TABLE,
    column_metadata,
    header_text,
    parse_part,
    rows_text,
)
from compiler.output import claim_directory, finish_claim, write_report_file

WRITER = "balance study"
RUN = "study.json"


@dataclass(frozen=True)
class StudyRun:
    points: int
    batches: int
    resumed_batches: int
    feasible: int
    balanced: int
    seconds: float
    where: str
    table: Path
    figures: tuple[Path, ...]

    def line(self) -> str:
        return (
            f"{self.points} points ({self.feasible} feasible, {self.balanced} balanced) in "
            f"{self.batches} batches, {self.resumed_batches} resumed from disk; "
            f"{self.seconds:.2f} s, {self.rate:.1f} points/s ({self.where})"
        )

    @property
    def rate(self) -> float:
        done = self.points * (self.batches - self.resumed_batches) / max(self.batches, 1)
        return done / self.seconds if self.seconds > 0 else float("inf")


def _sha(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def identity(study: Study, spec_text: str) -> str:
    from compiler.version import tool_version

    doc = {
        "tool": "balance-compiler",
        "version": tool_version(),
        "spec_sha256": _sha(spec_text),
        "study_sha256": _sha(study.text),
        "points": study.points,
        "batch_size": study.batch_size,
    }
    return json.dumps(doc, indent=2) + "\n"


def batches(study: Study) -> list[tuple[int, list[int]]]:
    b = study.batch_size
    return [
        (k, list(range(s, min(s + b, study.points))))
        for k, s in enumerate(range(0, study.points, b))
    ]


def _done(study: Study, parts: Parts, batch: list[tuple[int, list[int]]]) -> dict[int, str]:
    """The text of every batch whose part is on disk as the study wrote it (its recorded
    digest), whole, with exactly its points."""
    done = {}
    for k, idx in batch:
        text = parts.verified(k)
        if text is None:
            continue
        try:
            rows = parse_part(study, text)
        except ValueError:
            continue
        if [r[0] for r in rows] == [str(i) for i in idx]:
            done[k] = text
    return done


def run_study(
    study: Study,
    spec_text: str,
    spec_path: str,
    out: Path,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int], None] | None = None,
) -> StudyRun:
    """Run (or resume) `study` on the spec into `out` (checked replaceable by the caller)."""
    ident = identity(study, spec_text)
    claim_directory(out, WRITER)
    try:
        run_file = out / RUN
        same = run_file.is_file() and run_file.read_text(encoding="utf-8") == ident
        parts = Parts(out)
        if not same:
            parts.clear()  # only the tool's parts; a user's file there: refused
        parts.create()
        if not same:
            write_report_file(run_file, ident)
        finish_claim(out, WRITER)
        batch = batches(study)
        done = _done(study, parts, batch) if same else {}
        texts = dict(done)
        X = design_matrix(study)
        names = tuple(p.name for p in study.parameters)
        paths = tuple(p.path for p in study.parameters)
        tasks = [
            (spec_text, spec_path, names, paths, idx, [tuple(map(float, X[i])) for i in idx])
            for k, idx in batch
            if k not in done
        ]
        if progress is not None and done:
            progress(sum(len(idx) for k, idx in batch if k in done))

        def on_done(results: list[PointResult]) -> None:
            k = results[0].index // study.batch_size
            texts[k] = rows_text(study, results)
            parts.write(k, texts[k])
            if progress is not None:
                progress(len(results))

        t0 = time.perf_counter()
        where = backend.run(evaluate_batch, tasks, on_done, workers, scheduler)
        seconds = time.perf_counter() - t0
        rows_of = [texts[k] for k, _ in batch]  # as written or checked: read once
        table = header_text(study) + "".join(rows_of)
        write_report_file(out / TABLE, table)
        write_report_file(out / COLUMNS, column_metadata(study))
        from compiler.design_space.plots import plot_study

        figures = tuple(plot_study(study, table, out))
        rows = [r for p in rows_of for r in parse_part(study, p)]
        feasible = sum(r[len(study.parameters) + 1] == "1" for r in rows)
        balanced = sum(r[len(study.parameters) + 2] == "1" for r in rows)
    finally:
        finish_claim(out, WRITER)
    return StudyRun(
        study.points,
        len(batch),
        len(done),
        feasible,
        balanced,
        seconds,
        where,
        out / TABLE,
        figures,
    )


def summary(run: StudyRun) -> dict[str, Any]:
    return {
        "points": run.points,
        "feasible": run.feasible,
        "balanced": run.balanced,
        "batches": run.batches,
        "resumed_batches": run.resumed_batches,
        "seconds": run.seconds,
        "points_per_second": run.rate,
        "ran": run.where,
        "table": str(run.table),
        "figures": [str(f) for f in run.figures],
    }
