"""What every figure balance writes shares: the non-interactive backend, and PNG bytes that
depend on the figure only (no matplotlib version in the metadata), so that the same data
give the same file."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from compiler.output import write_report_file

DPI = 110


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (imported here, never by `compile`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def png_bytes(fig: Any, dpi: int = DPI) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


def save_png(fig: Any, path: Path, dpi: int = DPI) -> Path:
    """Write `fig` to `path` whole (compiler.output.write_report_file) and close it."""
    data = png_bytes(fig, dpi)
    pyplot().close(fig)
    write_report_file(path, data)
    return path
