"""`balance view SPEC|DIR`: the page of a compiled directory, or of a spec compiled in
memory into a temporary directory (nothing is written anywhere else).

A spec is compiled by its document format (compiler.documents: a linkage or serial arm, a
robot, a Scott-Russell block).
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from compiler.view.motion import ViewMotion, load_motion


@dataclass(frozen=True)
class ViewResult:
    html: str
    motion: ViewMotion
    seconds: float  # closing the motion, building the scene and the page


def compiled_files(spec: Path) -> dict[str, str]:
    """The artifacts of the spec at `spec` (name -> text), compiled in memory by its
    document format (compiler.documents)."""
    from compiler.documents import compile_path

    return dict(compile_path(str(spec)).files)


def steps(target: Path) -> int:
    """How many times `view` calls its `step` for `target`."""
    return 2 if target.is_dir() else 3


def view(target: Path, step: Callable[[str], None] = lambda what: None) -> ViewResult:
    """The page of `target`: a compiled directory (read only) or a spec; `step(what)`
    after each stage of the work (for a progress line)."""
    from compiler.view.page import page
    from compiler.view.scene import build_html

    if target.is_dir():
        t0 = time.perf_counter()
        motion = load_motion(target)
    else:
        files = compiled_files(target)
        step("compiled")
        with tempfile.TemporaryDirectory(prefix="balance-view-") as tmp:
            for name, text in files.items():
                (Path(tmp) / name).write_text(text, encoding="utf-8")
            t0 = time.perf_counter()
            motion = load_motion(Path(tmp))
    step("motion closed from the files")
    scene, lay = build_html(motion)
    step("scene recorded")
    html = page(scene, motion, lay)
    return ViewResult(html, motion, time.perf_counter() - t0)
