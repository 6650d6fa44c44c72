"""The files of a compiled directory as `balance verify` reads them: once, hashed as read,
and only the directory's own.

`DirectoryFiles(directory)` reads the files verify needs (design.json, the manifest,
plant.py, the models) at once, under the lock compile holds while it replaces a directory
(compiler.output.parent_lock), so that what verify judges is one directory's bytes, never
half of an old design and half of a new one. The verifiers read through it (`read_bytes`,
`read_text`, `model_text` of a path in a directory made `active`); it records the names
they read (`used`), and the verdict is written beside them only if the directory still
holds exactly those bytes (`changed`, compiler.verify.verdict). A symbolic link, a
directory, a device or a named pipe among the files read is refused (exit 2, located), as
is a file larger than MAX_FILE_BYTES; nothing is followed out of the directory. An
SDFormat model that names other files (`<include>`, any `<uri>`) is refused by
`model_text`: Drake would load them.
"""

from __future__ import annotations

import contextlib
import contextvars
import errno
import hashlib
import os
import re
import stat
from collections.abc import Iterator
from pathlib import Path

from compiler.errors import CompilerError, Diagnostic

MAX_FILE_BYTES = 64 * 2**20  # a compiled directory's files are far smaller (KB to a few MB)
MAX_ENTRIES = 256  # looked at when the snapshot is taken; others are read when asked for
MAX_SNAPSHOT_BYTES = 256 * 2**20  # read at once, at most; the rest when asked for
# what verify reads, read at once (anything else of the directory only when asked for)
_VERIFIED = re.compile(r"design\.json|plant\.py|\.balance-manifest\.json|[^/]+\.sdf")
_OPEN = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
_DIR = os.O_RDONLY | getattr(os, "O_DIRECTORY", 0)


class RefusedFile(CompilerError):
    """A file verify will not read (a link, not a regular file, too large): exit 2."""

    def __init__(self, path: Path | str, message: str, line: int = 1, col: int = 1):
        super().__init__([Diagnostic(str(path), line, col, "", message)])


def _kind(mode: int) -> str:
    if stat.S_ISLNK(mode):
        return "is a symbolic link: verify reads only the directory's own files"
    if stat.S_ISDIR(mode):
        return "is a directory, not a file"
    return "is not a regular file (a device, a named pipe or a socket)"


def _read_at(name: str, dir_fd: int | None, shown: Path) -> bytes:
    """The bytes of the regular file `name` (in the directory `dir_fd`, or a path),
    refusing a symbolic link, anything not a regular file, and a file too large."""
    try:
        fd = os.open(name, _OPEN, dir_fd=dir_fd)
    except OSError as e:
        if e.errno == errno.ELOOP:
            raise RefusedFile(shown, _kind(stat.S_IFLNK)) from None
        raise OSError(e.errno, e.strerror, str(shown)) from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise RefusedFile(shown, _kind(st.st_mode))
        if st.st_size > MAX_FILE_BYTES:
            raise RefusedFile(shown, f"is larger than {MAX_FILE_BYTES // 2**20} MiB")
        chunks, size = [], 0
        while chunk := os.read(fd, 1 << 20):
            chunks.append(chunk)
            size += len(chunk)
            if size > MAX_FILE_BYTES:
                raise RefusedFile(shown, f"is larger than {MAX_FILE_BYTES // 2**20} MiB")
        return b"".join(chunks)
    finally:
        os.close(fd)


class DirectoryFiles:
    """The top-level files of one compiled directory, read once (see the module doc)."""

    def __init__(self, directory: Path | str):
        from compiler.output import parent_lock

        self.directory = Path(directory)
        self.used: set[str] = set()
        self._bytes: dict[str, bytes] = {}
        self._refused: dict[str, RefusedFile] = {}
        self._errors: dict[str, OSError] = {}  # unreadable (permission, I/O): as raised
        self._fd: int | None = None
        with parent_lock(self.directory, required=False):
            try:
                self._fd = os.open(self.directory, _DIR)
            except OSError:
                return  # every read reports the missing directory, located
            total = 0
            with contextlib.suppress(OSError), os.scandir(self._fd) as it:
                for k, entry in enumerate(it):
                    if k >= MAX_ENTRIES or total > MAX_SNAPSHOT_BYTES:
                        break
                    if _VERIFIED.fullmatch(entry.name):
                        self._load(entry.name)
                        total += len(self._bytes.get(entry.name, b""))

    def _load(self, name: str) -> None:
        try:
            self._bytes[name] = _read_at(name, self._fd, self.directory / name)
        except RefusedFile as e:
            self._refused[name] = e
        except FileNotFoundError:
            pass  # gone: reported if asked for
        except OSError as e:
            self._errors[name] = e

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __del__(self) -> None:
        self.close()

    def read_bytes(self, name: str) -> bytes:
        shown = self.directory / name
        if name in ("", ".", "..") or "/" in name or "\0" in name:
            raise RefusedFile(shown, "is not a file name of the directory")
        self.used.add(name)
        if name in self._refused:
            raise self._refused[name]
        if name not in self._bytes and self._fd is not None:
            self._load(name)  # beyond the first MAX_ENTRIES
            if name in self._refused:
                raise self._refused[name]
        if name in self._errors:
            raise self._errors[name]
        if name not in self._bytes:
            raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), str(shown))
        return self._bytes[name]

    def holds(self, name: str) -> bool:
        if name not in self._bytes and name not in self._refused and self._fd is not None:
            self._load(name)
        return name in self._bytes or name in self._refused

    def sha256(self, name: str) -> str:
        return hashlib.sha256(self.read_bytes(name)).hexdigest()

    def changed(self) -> list[str]:
        """The names read whose bytes the directory no longer holds (missing, replaced,
        edited, now a link); call with compiler.output.parent_lock held."""
        out = []
        for name in sorted(self.used):
            try:
                now = _read_at(str(self.directory / name), None, self.directory / name)
            except (OSError, RefusedFile):
                now = None
            if now != self._bytes.get(name):
                out.append(name)
        return out

    @contextlib.contextmanager
    def active(self) -> Iterator[DirectoryFiles]:
        """Within: `read_bytes` of a path in this directory reads this snapshot."""
        token = _ACTIVE.set((*_ACTIVE.get(), self))
        try:
            yield self
        finally:
            _ACTIVE.reset(token)


_ACTIVE: contextvars.ContextVar[tuple[DirectoryFiles, ...]] = contextvars.ContextVar(
    "balance_verify_files", default=()
)


def _snapshot_of(directory: Path) -> DirectoryFiles | None:
    key = os.path.abspath(directory)
    for files in reversed(_ACTIVE.get()):
        if os.path.abspath(files.directory) == key:
            return files
    return None


def read_bytes(path: Path | str) -> bytes:
    """The bytes of the file `path` of a compiled directory: from the active snapshot of
    its directory, else read now (a symbolic link, not a regular file, too large: refused)."""
    path = Path(path)
    files = _snapshot_of(path.parent)
    if files is not None:
        return files.read_bytes(path.name)
    return _read_at(str(path), None, path)


def is_file(path: Path | str) -> bool:
    """Whether the directory holds a file `path` (in the active snapshot, if any: a link or
    a non-regular file counts, and is refused when read)."""
    path = Path(path)
    files = _snapshot_of(path.parent)
    if files is None:
        return os.path.lexists(path)
    return files.holds(path.name)


def read_text(path: Path | str) -> str:
    """`read_bytes` as UTF-8 text (UnicodeDecodeError, a ValueError, when it is not)."""
    return read_bytes(path).decode("utf-8")


# an element of SDFormat that makes Drake open another file or a URL (any namespace prefix)
_EXTERNAL = re.compile(r"<\s*(?:[A-Za-z_][\w.-]*:)?(include|uri)\b")


def model_text(path: Path | str) -> str:
    """An SDFormat model of the directory as text, refused (exit 2, located at the element)
    when it names another file: `<include>` or `<uri>`, which Drake would open and load."""
    text = read_text(path)
    m = _EXTERNAL.search(text)
    if m is not None:
        line = text.count("\n", 0, m.start()) + 1
        col = m.start() - (text.rfind("\n", 0, m.start()) + 1) + 1
        raise RefusedFile(
            path,
            f"<{m.group(1)}>: a model that names other files (includes, URIs) is refused; "
            "verify reads only the directory's own files",
            line,
            col,
        )
    return text
