"""Test-session settings: the compile cache (compiler/cache.py) goes to a directory of
this session, never the user's ~/.cache; subprocesses inherit it through the
environment."""

from __future__ import annotations

import os
import tempfile

_CACHE = tempfile.mkdtemp(prefix="balance-test-cache-")
os.environ["BALANCE_CACHE_DIR"] = _CACHE
os.environ.pop("BALANCE_CACHE", None)
