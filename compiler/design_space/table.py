"""The results table of a study: CSV, one row per point in index order, with a sidecar
`table.columns.json` giving every column's unit and meaning (the column metadata).

Why CSV rather than Parquet: the table must be byte-identical whatever the number of
workers and whether the run was resumed (the tests compare bytes), which a text format with
shortest round-trip floats (`repr`) gives by construction; it streams batch by batch as
plain appends of the same lines; it needs no 40 MB dependency (pyarrow); and any tool reads
it. A point's floats read back to the same doubles. Missing figures (an infeasible point)
are empty cells; the point's reason is the last column.
"""

from __future__ import annotations

import csv
import io
import json
import math
from typing import Any

from compiler.design_space.evaluate import FIGURE_COLUMNS, PointResult
from compiler.design_space.model import Study

TABLE = "table.csv"
COLUMNS = "table.columns.json"


def header(study: Study) -> list[str]:
    return [
        "index",
        *[p.name for p in study.parameters],
        "feasible",
        "balanced",
        *study.figures,
        "reason",
    ]


def column_metadata(study: Study) -> str:
    cols: dict[str, Any] = {"index": {"unit": "1", "description": "point number (0-based)"}}
    for p in study.parameters:
        cols[p.name] = {
            "unit": p.unit,
            "description": f"spec path {p.path}, sampled in [{p.low!r}, {p.high!r}] {p.unit}",
        }
    cols["feasible"] = {"unit": "bool", "description": "the spec compiled (1) or not (0)"}
    cols["balanced"] = {
        "unit": "bool",
        "description": "the exact check passed: the strategy's claims within the spec's "
        "verify tolerances",
    }
    for f in study.figures:
        unit, what = FIGURE_COLUMNS[f]
        cols[f] = {"unit": unit, "description": what}
    cols["reason"] = {
        "unit": "text",
        "description": "why the point is infeasible or not balanced (the compiler's diagnostic)",
    }
    doc = {"study": study.name, "method": study.method, "seed": study.seed, "columns": cols}
    return json.dumps(doc, indent=2) + "\n"


def _num(x: float) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else repr(float(x))


def rows_text(study: Study, results: list[PointResult]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    for r in sorted(results, key=lambda r: r.index):
        w.writerow(
            [
                r.index,
                *[_num(v) for v in r.values],
                int(r.feasible),
                int(r.balanced),
                *[_num(r.figures.get(f, math.nan)) for f in study.figures],
                r.reason,
            ]
        )
    return buf.getvalue()


def header_text(study: Study) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(header(study))
    return buf.getvalue()


def read_rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


def parse_part(study: Study, text: str) -> list[list[str]]:
    """The rows of a stored batch, or ValueError if it is not whole."""
    rows = list(csv.reader(io.StringIO(text)))
    n = len(header(study))
    if any(len(r) != n for r in rows):
        raise ValueError("malformed batch")
    return rows


def numeric_columns(study: Study, text: str) -> dict[str, list[float]]:
    """The table's numeric columns (NaN for empty cells)."""
    rows = read_rows(text)
    names = [p.name for p in study.parameters] + ["feasible", "balanced", *study.figures]
    return {c: [float(r[c]) if r[c] != "" else math.nan for r in rows] for c in names}
