"""Output directories: the tool replaces only what it wrote itself, whole or not at all.

Ownership. Every directory balance writes (`compile`, `verify`, `sweep`; the emitted plant.py
follows the same rule) carries `MANIFEST`, a small JSON file naming the tool, its version, the
writer and every entry written. An output path may be used when it does not exist, is an
empty directory, or is a directory whose manifest is the tool's and lists every entry in it
(a compile output from before manifests, exactly the five artifacts with the tool's
design.json, counts as the tool's too). Anything else is refused with an `OutputError`
naming the path (exit 2) before anything is touched: a non-empty directory the tool did not
create, a directory holding an entry the tool did not write, a regular file, a device node,
a symbolic link.

Atomicity (`write_atomically`). The new content is written into a temporary directory beside
the output (every file fsync'd, then the directory), and put in place with one
`renameat2(RENAME_EXCHANGE)` (Linux; a plain `rename` when nothing is there yet): the output
name points at the complete old directory until that call and at the complete new one after
it, so a kill -9 at any instant leaves one or the other. The old content, now under the
temporary name, is removed afterwards; one stranded by a kill is removed by the next write.
Where the exchange is not available the fallback is two renames (old aside, new in place),
which has a window in which the output name is missing. Concurrent writers into one parent
directory serialise on an `flock` of that directory (nothing is left behind to clean up).

Write failures (permission, read-only file system, a parent that is a file, a full disk) are
`OutputError`s too: one line with the path and the reason, the old output intact.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import json
import os
import re
import shutil
import stat
import sys
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from compiler.errors import CompilerError, Diagnostic
from compiler.ownership import MANIFEST, TOOL, VERIFY_FILES, foreign, listed, own_directory

__all__ = ["MANIFEST", "TOOL", "VERIFY_FILES"]

_TMP = ".tmp-"  # temporary siblings: .<name>.tmp-XXXXXXXX
_PART = MANIFEST + ".part"  # the manifest while it is written
# VERIFY_FILES: what `balance verify` writes into a compiled directory it checked (its
# verdict, which derivation.tex inputs: compiler/verify/verdict.py). A compiled directory
# (its manifest is the tool's and lists design.json) owns these too: compile may replace the
# directory (which drops a verdict of the old artifacts), and compile --check does not count
# them stray. The manifest itself is compile's and is never rewritten by verify.


class OutputError(CompilerError):
    """An output path the tool may not or cannot write (exit code 2)."""

    def __init__(self, path: Path | str, message: str):
        super().__init__([Diagnostic(str(path), 0, 0, "", message)])


def _abs(path: Path | str) -> Path:
    """Absolute and lexically normalised ('.' and '..' folded); a final symlink is kept,
    so that it can be refused rather than followed."""
    return Path(os.path.abspath(path))


def _reason(e: OSError) -> str:
    return e.strerror or type(e).__name__


def write_error(e: OSError, path: Path | str) -> OutputError:
    """An OSError while writing `path` as the user's problem: the path the user gave (not
    the temporary one beside it) and the reason."""
    return OutputError(path, f"cannot write: {_reason(e)}")


def manifest_text(
    writer: str,
    files: Mapping[str, str] | None = None,
    entries: list[str] | None = None,
    digests: Mapping[str, str] | None = None,
    **extra: Any,
) -> str:
    """The manifest's bytes (deterministic): `files` (name -> text) are listed with their
    SHA-256, `digests` (name -> SHA-256) as given, `entries` (directories, files written by
    others of the tool) by name. `log=NAME` (in `extra`) continues it in that append-only
    file (compiler.ownership, `append_log`)."""
    from compiler.version import tool_version

    names: dict[str, str | None] = {n: None for n in entries or ()}
    names |= dict(digests or {})
    for name, text in (files or {}).items():
        names[name] = hashlib.sha256(text.encode("utf-8")).hexdigest()
    doc = {
        "tool": TOOL,
        "version": tool_version(),
        "writer": writer,
        **extra,
        "entries": {n: names[n] for n in sorted(names)},
    }
    return json.dumps(doc, indent=2, sort_keys=False) + "\n"


def append_log(path: Path, name: str, digest: str) -> None:
    """Add the entry `name` with SHA-256 `digest` to a manifest's log (one line, appended
    and fsync'd: a kill leaves at most a last line without its newline, which is ignored)."""
    line = f"{digest}  {name}\n".encode()
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW, 0o644)
        try:
            os.write(fd, line)
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError as e:
        raise write_error(e, path) from None


_KINDS = (
    (stat.S_ISREG, "a regular file"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a named pipe"),
    (stat.S_ISSOCK, "a socket"),
)


# What `verify` and `sweep` wrote before manifests existed (recognised by `claim_directory`
# only, which adds files and never removes any): their result files, and `model/`.
_LEGACY_RESULTS = re.compile(
    r"verify_\w+\.(?:csv|png|json)|\w+_alpha_sweep\.csv|\w+_fig\d+_(?:parameters|torque)\.png"
)


def _legacy_results(target: Path, names: set[str]) -> bool:
    for n in names:
        p = target / n
        if n == "model" and p.is_dir() and not p.is_symlink():
            if not own_directory(p):
                return False
        elif not (_LEGACY_RESULTS.fullmatch(n) and p.is_file() and not p.is_symlink()):
            return False
    return True


def check_replaceable(path: Path | str, results: bool = False) -> bool:
    """Raise `OutputError` unless the tool may replace `path` (with `results`: write into
    it, where outputs of verify and sweep from before manifests count as the tool's); True
    if it exists."""
    target = _abs(path)
    if target.name in ("", ".", ".."):
        raise OutputError(path, "cannot be an output directory (the file system root)")
    try:
        st = os.lstat(target)
    except FileNotFoundError:
        return False
    except NotADirectoryError:
        raise OutputError(path, "cannot be created: a parent is not a directory") from None
    except OSError as e:
        raise OutputError(path, f"cannot be examined: {_reason(e)}") from None
    if stat.S_ISLNK(st.st_mode):
        raise OutputError(
            path, "is a symbolic link: refusing to replace it (give the directory it names)"
        )
    if not stat.S_ISDIR(st.st_mode):
        kind = next(
            (k for test, k in _KINDS if test(st.st_mode)), "not a regular file or directory"
        )
        raise OutputError(path, f"exists and is not a directory ({kind}): refusing to replace it")
    try:
        names = set(os.listdir(target))
    except OSError as e:
        raise OutputError(path, f"cannot be listed: {_reason(e)}") from None
    if not names:
        return True
    entries = listed(target, names)
    if entries is None and results and _legacy_results(target, names):
        entries = dict.fromkeys(names)
    if entries is None:
        raise OutputError(
            path,
            "is a non-empty directory that balance did not create (it has no "
            f"{MANIFEST}): refusing to replace it; choose a new or empty directory",
        )
    extra = foreign(target, names, entries)  # by name, type and content
    if extra:
        shown = ", ".join(extra[:5])
        more = f" and {len(extra) - 5} more" if len(extra) > 5 else ""
        raise OutputError(
            path,
            f"holds entries balance did not write ({shown}{more}): refusing to replace it; "
            "move them away or choose another directory",
        )
    return True


@contextlib.contextmanager
def _locked(directory: Path, required: bool = True) -> Iterator[None]:
    """Exclusive flock on `directory` for the duration (blocks while another holds it)."""
    try:
        fd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError as e:
        if required:
            raise write_error(e, directory) from None
        yield
        return
    try:
        try:
            import fcntl

            fcntl.flock(fd, fcntl.LOCK_EX)
        except (ImportError, OSError):  # no flock here: unserialised, as before
            pass
        yield
    finally:
        os.close(fd)


def parent_lock(path: Path | str, required: bool = True) -> contextlib.AbstractContextManager[None]:
    """The lock compile holds while it replaces the directory `path` (the flock of its
    parent, the real one when `path` goes through a symbolic link): held, no compile puts
    another directory at `path` and none deletes the old one. `required=False` (a reader):
    a parent that cannot be opened is not locked rather than an error."""
    return _locked(Path(os.path.realpath(path)).parent, required)


def _make_parent(parent: Path, shown: Path | str) -> None:
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise OutputError(shown, "cannot be created: a parent is not a directory") from None
    except OSError as e:
        raise write_error(e, parent) from None
    if not parent.is_dir():
        raise OutputError(shown, "cannot be created: a parent is not a directory")


def _write_file(path: Path, text: str) -> None:
    data = text.encode("utf-8")
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view) :]
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(directory: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap the entries `a` and `b`; False where the system cannot."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    renameat2.argtypes = [
        ctypes.c_int,
        ctypes.c_char_p,
        ctypes.c_int,
        ctypes.c_char_p,
        ctypes.c_uint,
    ]
    renameat2.restype = ctypes.c_int
    if renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _remove_leftovers(parent: Path, name: str) -> None:
    """Temporary siblings of `name` stranded by a killed writer: named as this module
    names them (mkdtemp's eight characters) and holding only the tool's entries (by type
    and content, `_stranded`); called with the parent locked, so no live writer uses them.
    A user's directory of a similar name (`.o2.tmp-mine`) or content is left alone."""
    pattern = re.compile(re.escape(f".{name}{_TMP}") + r"[a-z0-9_]{8}")
    with contextlib.suppress(OSError):
        for entry in os.scandir(parent):
            if not pattern.fullmatch(entry.name) or not entry.is_dir(follow_symlinks=False):
                continue
            if _stranded(Path(entry.path)):
                _remove_tree(Path(entry.path))


def _stranded(p: Path) -> bool:
    """A temporary directory of the tool: empty, or holding only the manifest being
    written, or a manifest (written first) and only entries it lists, of their kind, or
    (the fallback swap) an old output of the tool under `old`."""
    names = set(os.listdir(p))
    if not names or names == {_PART} and os.path.isfile(p / _PART):
        return True
    if names == {"old"} and (p / "old").is_dir() and not (p / "old").is_symlink():
        return own_directory(p / "old")
    entries = listed(p, names)
    return entries is not None and not foreign(p, names, entries)


def _remove_tree(p: Path) -> None:
    """Remove the tool's directory `p`, its manifest last: a kill part-way leaves a
    directory that is still recognisably the tool's (and removed by the next writer)."""
    with contextlib.suppress(OSError):
        for entry in os.scandir(p):
            if entry.name == MANIFEST:
                continue
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path, ignore_errors=True)
            else:
                with contextlib.suppress(OSError):
                    os.unlink(entry.path)
    with contextlib.suppress(OSError):
        os.unlink(p / MANIFEST)
    with contextlib.suppress(OSError):
        os.rmdir(p)
    shutil.rmtree(p, ignore_errors=True)


def write_atomically(
    out_dir: Path | str, files: Mapping[str, str], manifest: str | None = None
) -> None:
    """Replace the output directory `out_dir` by exactly `files` (+ `manifest` as MANIFEST),
    atomically (see the module docstring). Raises `OutputError` if `out_dir` is not the
    tool's to replace or cannot be written; the old content is then intact."""
    target = _abs(out_dir)
    check_replaceable(out_dir)  # before anything is created
    parent = target.parent
    _make_parent(parent, out_dir)
    with _locked(parent):
        exists = check_replaceable(out_dir)  # again, now that no other writer runs
        _remove_leftovers(parent, target.name)
        try:
            tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}{_TMP}", dir=parent))
        except OSError as e:
            raise write_error(e, out_dir) from None
        try:
            if manifest is not None:  # first, and whole: it marks the directory as the tool's
                _write_file(tmp / _PART, manifest)
                os.rename(tmp / _PART, tmp / MANIFEST)
            for name, text in files.items():
                _write_file(tmp / name, text)
            os.chmod(tmp, 0o755)
            _fsync_dir(tmp)
            if not exists:
                os.rename(tmp, target)
            elif not _exchange(tmp, target):
                aside = Path(tempfile.mkdtemp(prefix=f".{target.name}{_TMP}", dir=parent))
                os.rename(target, aside / "old")
                os.rename(tmp, target)
                tmp = aside
            _fsync_dir(parent)
        except OSError as e:
            shutil.rmtree(tmp, ignore_errors=True)
            raise write_error(e, out_dir) from None
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        _remove_tree(tmp)  # the old content


def claim_directory(out_dir: Path | str, writer: str) -> None:
    """An output directory others of the tool write into file by file (verify, sweep):
    checked replaceable, created, and claimed by a manifest before anything else is
    written; `finish_claim` lists every entry in it when done."""
    target = _abs(out_dir)
    check_replaceable(out_dir, results=True)
    _make_parent(target.parent, out_dir)
    with _locked(target.parent):
        check_replaceable(out_dir, results=True)
        try:
            target.mkdir(exist_ok=True)
            _claim(target, writer)
        except OSError as e:
            raise write_error(e, out_dir) from None


def finish_claim(out_dir: Path | str, writer: str) -> None:
    """Update the manifest of a claimed directory with every entry now in it."""
    with contextlib.suppress(OSError):
        _claim(_abs(out_dir), writer)


def _claim(target: Path, writer: str) -> None:
    entries = sorted(set(os.listdir(target)) - {MANIFEST})
    tmp = target / f"{MANIFEST}{_TMP}{os.getpid()}"
    with contextlib.suppress(FileNotFoundError):
        os.unlink(tmp)
    _write_file(tmp, manifest_text(writer, entries=entries))
    os.replace(tmp, target / MANIFEST)


def stale_files(out_dir: Path, files: Mapping[str, str]) -> list[str]:
    """Names whose bytes on disk differ from `files` (missing and extra entries included:
    files and directories alike)."""
    stale = []
    for name, text in files.items():
        p = out_dir / name
        if not p.is_file() or p.read_bytes() != text.encode("utf-8"):
            stale.append(name)
    if out_dir.is_dir():
        for p in sorted(out_dir.iterdir(), key=lambda q: q.name):
            if p.name in files or (p.name in VERIFY_FILES and p.is_file()):
                continue  # compile's own, or the verdict of balance verify
            what = "directory" if p.is_dir() and not p.is_symlink() else "file"
            stale.append(
                f"{json.dumps(p.name, ensure_ascii=True)} ({what} not produced by compile)"
            )
    return stale


def write_report_file(path: Path, data: str | bytes) -> None:
    """One file of a report directory (`balance verify`'s CSV, PNG, JSON, in a directory
    claimed with `claim_directory`), written whole: to a temporary sibling, then renamed
    over `path`. Write failures are `OutputError`s naming `path`."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}{_TMP}", dir=path.parent)
    except OSError as e:
        raise write_error(e, path) from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as e:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise write_error(e, path) from None
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
