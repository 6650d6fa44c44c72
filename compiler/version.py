"""The tool's name and version (light: the output writer and the compile cache's hit path
use it without importing the emitters)."""

from __future__ import annotations

import tomllib
from importlib import metadata
from pathlib import Path

TOOL = "balance-compiler"


def tool_version() -> str:
    """The installed distribution's version; from the source tree (PYTHONPATH), the version
    pyproject.toml declares."""
    try:
        return metadata.version(TOOL)
    except metadata.PackageNotFoundError:
        pyproject = Path(__file__).resolve().parents[1] / "pyproject.toml"
        try:
            return str(tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]["version"])
        except (OSError, KeyError, tomllib.TOMLDecodeError):
            return "unknown"
