"""What every figure balance writes shares: matplotlib's object-oriented API on the Agg
canvas, without pyplot (its import is about a third of a figure's cost, and no figure
manager keeps figures alive), and PNG bytes that depend on the figure only (no matplotlib
version in the metadata), so that the same data give the same file."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from compiler.output import write_report_file

DPI = 110


def new_figure(figsize: tuple[float, float]) -> Any:
    """A matplotlib Figure with constrained layout on an Agg canvas (matplotlib imported
    here, never by `compile`)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def png_bytes(fig: Any, dpi: int = DPI) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


def save_png(fig: Any, path: Path, dpi: int = DPI) -> Path:
    """Write `fig` to `path` whole (compiler.output.write_report_file)."""
    write_report_file(path, png_bytes(fig, dpi))
    return path
