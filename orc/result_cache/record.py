"""What a computation read from the file system, recorded while it runs, and checked again later.

Three kinds of reads, each kept with what it saw:
- a file opened for reading: the sha256 of its bytes (None: it could not be read);
- a path whose existence or type was tested (`os.stat`, `os.lstat`, hence `os.path.isfile`,
  `exists`, `realpath`, `Path.is_file` ...): what it was (file, dir, link, other, missing);
- a folder listed (`os.listdir`, `os.scandir`, hence `glob`): its sorted names.

Opens and listings are seen through an audit hook (sys.addaudithook: it sees every `open`,
orc's or a library's); stats through `os.stat` and `os.lstat` wrapped for the duration of the
recording. Paths under `ignored` folders (orc's own sources and data, which the key hashes
whole; the Python installation; the caches) are not recorded. A recording is exact for what it
sees: a computation that read a file by another route (a C extension's fopen) would escape it,
and orc's front end reads nothing that way.
"""
from __future__ import annotations

import contextlib
import hashlib
import os
import stat
import sys
from collections.abc import Callable, Iterator
from typing import Any

Kinds = dict[tuple[str, bool], str]  # (absolute path, follow symlinks) -> kind


class Reads:
    """The reads of one computation (absolute paths)."""

    def __init__(self, ignored: tuple[str, ...] = ()) -> None:
        self.ignored = tuple(os.path.join(os.path.abspath(d), "") for d in ignored)
        self.files: dict[str, str | None] = {}
        self.kinds: Kinds = {}
        self.listings: dict[str, list[str] | None] = {}

    def wanted(self, path: Any) -> str | None:
        """The absolute path to record, or None (a descriptor, an ignored folder)."""
        if isinstance(path, int) or path is None:
            return None
        try:
            p = os.path.abspath(os.fsdecode(os.fspath(path)))
        except (TypeError, ValueError):
            return None
        return None if p.startswith(self.ignored) else p

    def to_json(self) -> dict[str, Any]:
        return {"files": sorted(self.files.items()),
                "kinds": sorted([p, f, k] for (p, f), k in self.kinds.items()),
                "listings": sorted(self.listings.items())}


MAX_HASHED_BYTES = 64 * 1024 * 1024  # larger files (orc reads none) are known by size and mtime


def file_digest(path: str) -> str | None:
    """sha256 of the file's bytes; None when it is not a readable regular file. Opened without
    blocking and checked on the descriptor, like orc/files.py: a named pipe is never waited on."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except OSError:
        return None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            return None
        if st.st_size > MAX_HASHED_BYTES:
            return f"large {st.st_size} {st.st_mtime_ns} {st.st_ino}"
        with os.fdopen(fd, "rb", closefd=False) as f:
            return hashlib.file_digest(f, "sha256").hexdigest()
    except OSError:
        return None
    finally:
        os.close(fd)


def kind(path: str, follow: bool) -> str:
    try:
        return _kind_of(os.stat(path, follow_symlinks=follow).st_mode)
    except OSError as err:
        return _kind_of_error(err)


def _kind_of(mode: int) -> str:
    return ("file" if stat.S_ISREG(mode) else "dir" if stat.S_ISDIR(mode)
            else "link" if stat.S_ISLNK(mode) else "other")


def _kind_of_error(err: OSError) -> str:
    return "missing" if isinstance(err, (FileNotFoundError, NotADirectoryError)) else "error"


def listing(path: str) -> list[str] | None:
    try:
        return sorted(os.listdir(path))
    except OSError:
        return None


def still_holds(data: dict[str, Any]) -> bool:
    """Whether every read recorded (Reads.to_json) would see the same thing now."""
    try:
        return (all(file_digest(p) == d for p, d in data["files"])
                and all(kind(p, bool(f)) == k for p, f, k in data["kinds"])
                and all(listing(p) == names for p, names in data["listings"]))
    except (TypeError, ValueError, KeyError):  # a damaged entry: not reused
        return False


# ---------------------------------------------------------------- recording
_active: list[Reads] = []  # the recordings under way (innermost last)
_busy = False  # set while the hook itself reads: its own opens are not recorded
_hooked = False


def _write_mode(mode: Any, flags: Any) -> bool:
    if isinstance(mode, str):
        return any(c in mode for c in "wax+")
    return isinstance(flags, int) and bool(flags & (os.O_WRONLY | os.O_RDWR | os.O_CREAT))


def _audit(event: str, args: tuple[Any, ...]) -> None:
    global _busy
    if not _active or _busy or event not in ("open", "os.listdir", "os.scandir"):
        return
    reads = _active[-1]
    path = reads.wanted(args[0] if args else None)
    if path is None or (event == "open" and _write_mode(args[1], args[2])):
        return
    _busy = True
    try:
        if event == "open":
            reads.files.setdefault(path, file_digest(path))
        else:
            reads.listings.setdefault(path, listing(path))
    finally:
        _busy = False


def _recording_stat(real: Callable[..., os.stat_result], lstat: bool) -> Callable[..., os.stat_result]:
    """`os.stat` (or `os.lstat`) that records the kind it found (from its own result)."""
    def recorded(path: Any, *args: Any, **kwargs: Any) -> os.stat_result:
        follow = bool(not lstat and kwargs.get("follow_symlinks", True))
        where = None if _busy or not _active or kwargs.get("dir_fd") is not None else _active[-1].wanted(path)
        try:
            result = real(path, *args, **kwargs)
        except OSError as err:
            if where is not None:
                _active[-1].kinds.setdefault((where, follow), _kind_of_error(err))
            raise
        if where is not None:
            _active[-1].kinds.setdefault((where, follow), _kind_of(result.st_mode))
        return result
    return recorded


@contextlib.contextmanager
def recording(ignored: tuple[str, ...]) -> Iterator[Reads]:
    """Record the reads of the block (not thread-safe: the front end runs in one thread)."""
    global _hooked
    if not _hooked:  # an audit hook cannot be removed: one for the process, idle between recordings
        sys.addaudithook(_audit)
        _hooked = True
    reads = Reads(ignored)
    real_stat, real_lstat = os.stat, os.lstat
    os.stat, os.lstat = _recording_stat(real_stat, False), _recording_stat(real_lstat, True)  # type: ignore[assignment]
    _active.append(reads)
    try:
        yield reads
    finally:
        _active.pop()
        os.stat, os.lstat = real_stat, real_lstat  # type: ignore[assignment]
