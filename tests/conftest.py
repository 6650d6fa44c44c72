"""Test-session settings: the compile cache (compiler/cache.py) goes to a directory of
this session, never the user's ~/.cache; subprocesses inherit it through the
environment. Figures are drawn off-screen (Agg), in this process and in subprocesses.

Session fixtures over tests/shipped.py: each shipped spec compiled once a session, in this
process (`shipped_result(stem)`, `shipped_dir(stem)`: read-only; `shipped_copy(stem,
dest)` for a directory a test edits)."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

_CACHE = tempfile.mkdtemp(prefix="balance-test-cache-")
os.environ["BALANCE_CACHE_DIR"] = _CACHE
os.environ.pop("BALANCE_CACHE", None)
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def shipped_result() -> Callable[[str], Any]:
    """stem -> the compile result of specs/<stem>.yaml (compiled once a session)."""
    from tests import shipped

    return shipped.result


@pytest.fixture(scope="session")
def shipped_dir() -> Callable[[str], Path]:
    """stem -> specs/<stem>.yaml compiled into a directory, as `balance compile -o` writes
    it (once a session; read-only)."""
    from tests import shipped

    return shipped.directory


@pytest.fixture(scope="session")
def shipped_copy() -> Callable[[str, Path], Path]:
    """(stem, dest) -> a copy of shipped_dir(stem) at dest, for a test that edits it."""
    from tests import shipped

    return shipped.copy


@pytest.fixture(autouse=True)
def _no_leaked_warning_sink() -> Any:
    """Each test starts without the CLI's warning sink: a command run in this process sets
    it for the rest of its context (compiler.errors.set_warning_sink), which would swallow
    the located warnings a later test expects as Python warnings."""
    from compiler.errors import _SINK

    token = _SINK.set(None)
    yield
    _SINK.reset(token)
