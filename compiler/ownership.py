"""Which entries of a directory balance wrote: by name, type and content (compiler.output).

A directory is the tool's when its manifest (MANIFEST, the tool's JSON) lists every entry
in it, and every entry is of the kind the tool wrote there:

- a file the manifest lists with a SHA-256 (compile's artifacts) is a regular file, not a
  directory, a link or a device at that name;
- an entry listed without a digest (written by others of the tool: verify's and sweep's
  results, `model/`, a study's `parts/`) is a regular file, or a directory that is itself
  the tool's by the same rule (a user's directory at a listed name is not);
- the verdict files of a compiled directory (VERIFY_FILES, owned by rule) are regular
  files whose content is verify's (its JSON's `writer`, its LaTeX's first line).

A manifest may continue in an append-only log (its `log` field names it, a file of the
same directory): lines `<sha256>  <name>`, as sha256sum writes them, each an entry listed
with that digest (a study's parts: one line a part, not a rewritten manifest a part).
"""

from __future__ import annotations

import json
import os
import re
import stat
from pathlib import Path

MANIFEST = ".balance-manifest.json"
TOOL = "balance-compiler"
_LEGACY = frozenset({"original.sdf", "balanced.sdf", "plant.py", "derivation.tex", "design.json"})
VERIFY_FILES = ("verification.tex", "verification.json")
VERDICT_TEX_HEAD = "% written by balance verify"
_MAX_DEPTH = 4  # directories of the tool inside directories of the tool
_MAX_READ = 4 * 2**20  # a manifest, a log, a verdict: far smaller
_LEGACY_PART = re.compile(r"batch-\d{6}\.csv")
_LOG_LINE = re.compile(r"([0-9a-f]{64})  ([^\n/]+)")
# a file being written whole (compiler.output: `.NAME.tmp-XXXXXXXX`, the claim's manifest
# `MANIFEST.tmp-PID`), stranded if its writer was killed
_TEMPORARY = re.compile(r"\.(.+)\.tmp-\w{1,16}")


def temporary_of(name: str, entries: dict[str, str | None]) -> bool:
    """Whether `name` is the tool's temporary file for an entry of `entries` (or the
    manifest): written to that name, then renamed over the entry."""
    m = _TEMPORARY.fullmatch(name)
    if m is None:
        return False
    of = m.group(1)
    return of in entries or of in VERIFY_FILES or MANIFEST in (of, "." + of)


def _read(path: Path) -> str | None:
    """A small regular file's text (no link followed), or None."""
    try:
        fd = os.open(
            path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
        )
    except OSError:
        return None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        data = os.read(fd, _MAX_READ + 1)
    except OSError:
        return None
    finally:
        os.close(fd)
    if len(data) > _MAX_READ:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def manifest(directory: Path) -> dict[str, str | None] | None:
    """name -> SHA-256 (None: listed without one) of every entry the tool's manifest in
    `directory` lists (with its log), or None when it has no manifest of the tool."""
    text = _read(directory / MANIFEST)
    try:
        doc = json.loads(text) if text is not None else None
    except (ValueError, RecursionError):
        return None
    if not (isinstance(doc, dict) and doc.get("tool") == TOOL):
        return None
    entries = doc.get("entries")
    if not isinstance(entries, dict):
        return None
    listed = {str(n): h if isinstance(h, str) else None for n, h in entries.items()}
    log = doc.get("log")
    if isinstance(log, str) and log in listed:
        listed |= log_entries(directory / log)
    return listed


def log_entries(path: Path) -> dict[str, str | None]:
    """The entries of a manifest's log (the last line of a name wins; a line cut short by
    a kill, without its newline, is ignored)."""
    text = _read(path) or ""
    out: dict[str, str | None] = {}
    for line in text.split("\n")[:-1]:
        m = _LOG_LINE.fullmatch(line)
        if m is not None:
            out[m.group(2)] = m.group(1)
    return out


def listed(directory: Path, names: set[str]) -> dict[str, str | None] | None:
    """The manifest's entries, or (a compile output from before manifests: exactly the
    artifacts, with the tool's design.json) every name; None if neither."""
    found = manifest(directory)
    if found is not None:
        return found
    if MANIFEST not in names and names <= _LEGACY and "design.json" in names:
        try:
            legacy = json.loads(_read(directory / "design.json") or "null")
        except (ValueError, RecursionError):
            return None
        if isinstance(legacy, dict) and (legacy.get("tool") or {}).get("name") == TOOL:
            return {n: "" for n in names}  # files, by rule
    return None


def _verdict_file(path: Path) -> bool:
    text = _read(path)
    if text is None:
        return False
    if path.name.endswith(".tex"):
        return text.startswith(VERDICT_TEX_HEAD)
    try:
        doc = json.loads(text)
    except (ValueError, RecursionError):
        return False
    return (
        isinstance(doc, dict) and doc.get("tool") == TOOL and doc.get("writer") == "balance verify"
    )


def _kind(mode: int) -> str:
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    if stat.S_ISDIR(mode):
        return "a directory"
    return "a regular file" if stat.S_ISREG(mode) else "a device, pipe or socket"


def foreign(
    directory: Path, names: set[str], entries: dict[str, str | None], depth: int = 0, at: str = ""
) -> list[str]:
    """The entries of `directory` the tool did not write, by name, type and content (see
    the module doc), each described for one line: `"plant.py" (a directory where balance
    wrote a file)`; empty when every entry is the tool's."""
    out = []
    verdicts = "design.json" in entries
    for n in sorted(names):
        shown = json.dumps(at + n, ensure_ascii=True)
        try:
            mode = os.lstat(directory / n).st_mode
        except OSError:
            continue  # gone meanwhile
        if n == MANIFEST or n in entries and entries[n] is not None:
            if not stat.S_ISREG(mode):
                out.append(f"{shown} ({_kind(mode)} where balance wrote a file)")
        elif n in entries:
            if stat.S_ISDIR(mode):
                out += _inside(directory / n, depth + 1, f"{at}{n}/")
            elif not (stat.S_ISREG(mode) or stat.S_ISDIR(mode)):
                out.append(f"{shown} ({_kind(mode)} where balance wrote a file)")
        elif verdicts and n in VERIFY_FILES:
            if not (stat.S_ISREG(mode) and _verdict_file(directory / n)):
                out.append(f"{shown} (not the verdict balance verify writes)")
        elif temporary_of(n, entries) and stat.S_ISREG(mode):
            continue
        else:
            out.append(shown)
    return out


def _inside(directory: Path, depth: int, at: str) -> list[str]:
    """`foreign` of a directory the tool lists (its entries shown under `at`)."""
    shown = json.dumps(at.rstrip("/"), ensure_ascii=True)
    if depth > _MAX_DEPTH:
        return [f"{shown} (nested too deep)"]
    try:
        names = set(os.listdir(directory))
    except OSError:
        return [f"{shown} (cannot be listed)"]
    if not names:
        return []
    entries = listed(directory, names)
    if (
        entries is None
        and directory.name == "parts"
        and all(
            _LEGACY_PART.fullmatch(n)
            and os.path.isfile(directory / n)
            and not os.path.islink(directory / n)
            for n in names
        )
    ):
        return []  # a study's parts from before they had a manifest
    if entries is None:
        return [f"{shown} (a directory balance did not write)"]
    return foreign(directory, names, entries, depth, at)


def own_directory(directory: Path) -> bool:
    """Whether every entry of `directory` is the tool's (a directory of the tool)."""
    return not _inside(directory, 0, directory.name + "/")
