"""The parts of a study on disk (`parts/batch-N.csv`), each with its SHA-256.

`parts/` carries its own manifest (compiler/output.py's format, writer `balance study`),
continued in an append-only log (`digests.sha256`, one line `<sha256>  <name>` a part,
compiler.ownership): the line is appended before the part is written, so every part on
disk is listed with the digest of the bytes the study wrote. A resumed study keeps a part
only if its bytes hash to that digest (a part cut short, or with an edited value, is run
again), and builds the table from the bytes it checked, read once. When the study changes
its parts are removed: only the entries this tool wrote (the listed parts, regular files,
and its own temporary files); if `parts/` holds anything else (a user's file, a directory,
a link) nothing is removed and the run is refused, naming it (exit 2).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import stat
from pathlib import Path

from compiler.output import MANIFEST, OutputError, append_log, manifest_text, write_report_file
from compiler.ownership import manifest, temporary_of

PARTS = "parts"
WRITER = "balance study"
LOG = "digests.sha256"
_NAME = re.compile(r"batch-\d{6}\.csv")


def part_name(k: int) -> str:
    return f"batch-{k:06d}.csv"


class Parts:
    """The `parts/` directory of the study output `out`."""

    def __init__(self, out: Path):
        self.dir = Path(out) / PARTS
        self.digests = manifest(self.dir)  # None: no manifest (none yet, or an old run's)

    def clear(self) -> None:
        """Remove the parts of another study: only what this tool wrote (see the module
        doc); OutputError, nothing removed, when `parts/` holds anything else."""
        try:
            st = os.lstat(self.dir)
        except FileNotFoundError:
            return
        if not stat.S_ISDIR(st.st_mode):
            raise OutputError(self.dir, "is not a directory balance wrote: refusing to replace it")
        listed = self.digests or {}
        ours: list[str] = []
        theirs: list[str] = []
        for entry in os.scandir(self.dir):
            n = entry.name
            known = n in listed or n == MANIFEST or temporary_of(n, listed)
            if self.digests is None:
                known = known or bool(_NAME.fullmatch(n))  # parts from before the manifest
            (ours if known and entry.is_file(follow_symlinks=False) else theirs).append(n)
        if theirs:
            shown = ", ".join(json.dumps(n, ensure_ascii=True) for n in sorted(theirs)[:5])
            raise OutputError(
                self.dir,
                f"holds entries balance did not write ({shown}): the study changed, so its "
                "parts would be removed; refusing (move them away or choose another directory)",
            )
        for name in sorted(ours, key=lambda n: n == MANIFEST):  # the manifest last
            with contextlib.suppress(FileNotFoundError):
                os.unlink(self.dir / name)
        self.digests = None

    def create(self) -> None:
        """`parts/` with its manifest (and an empty log), if not there yet."""
        self.dir.mkdir(exist_ok=True)
        if self.digests is None:
            # the manifest first: a directory with it and nothing else is the tool's
            write_report_file(self.dir / MANIFEST, manifest_text(WRITER, entries=[LOG], log=LOG))
            write_report_file(self.dir / LOG, "")
            self.digests = {LOG: None}

    def verified(self, k: int) -> str | None:
        """The text of part `k` if it is on disk with its recorded digest, else None."""
        name = part_name(k)
        want = (self.digests or {}).get(name)
        if want is None:
            return None
        try:
            fd = os.open(self.dir / name, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
            with os.fdopen(fd, "rb") as f:
                data = f.read()
            if hashlib.sha256(data).hexdigest() != want:
                return None
            return data.decode("utf-8")
        except (OSError, UnicodeDecodeError):
            return None

    def write(self, k: int, text: str) -> None:
        """Record part `k`'s digest, then write it (a kill between leaves no unlisted part)."""
        assert self.digests is not None
        digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
        append_log(self.dir / LOG, part_name(k), digest)
        self.digests[part_name(k)] = digest
        write_report_file(self.dir / part_name(k), text)
