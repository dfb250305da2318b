"""Writing generated files: only when their content changed, and never half-written."""
from __future__ import annotations

import os
import stat
from pathlib import Path


def write_if_changed(path: Path, text: str) -> bool:
    """Write `text` to `path` unless it already holds it; True when written.

    Unchanged files keep their mtimes, so `make` in a generated folder rebuilds nothing. The
    text goes to a temporary file renamed over the target: a reader (or an interrupted run)
    sees the old content or the new one, never a mix.
    """
    if path.is_file() and path.read_text() == text:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)
    return True


def write_tree(files: dict[str, str], out: Path, prune: bool = False) -> list[str]:
    """Writes the files (relative path -> text) under `out`; returns the names written.

    prune: also delete the files under `out` that are not in `files`.
    """
    changed = [name for name, text in files.items() if write_if_changed(out / name, text)]
    if prune and out.exists():
        for p in sorted(out.rglob("*")):
            if p.is_file() and p.relative_to(out).as_posix() not in files:
                p.unlink()
    return changed


class ReadError(Exception):
    """A source that cannot be read (message: the reason, for `cannot read 'X': reason`)."""


def read_text_file(path: str, limit: int) -> str:
    """The UTF-8 text of a *regular* file of at most `limit` bytes.

    Opened without blocking (a named pipe without a writer opens at once) and checked with
    fstat on the open descriptor: a named pipe, a device (`/dev/zero`), a socket or a directory
    is refused before anything is read, and never more than `limit` + 1 bytes are read.
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise ReadError("no such file") from None
    except IsADirectoryError:
        raise ReadError("is a directory") from None
    except OSError as err:
        raise ReadError((err.strerror or type(err).__name__).lower()) from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise ReadError("is a directory")
        if not stat.S_ISREG(st.st_mode):
            raise ReadError("not a regular file (a pipe, a device or a socket)")
        if st.st_size > limit:
            raise ReadError(f"larger than {_size(limit)}")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(limit + 1)
    except OSError as err:
        raise ReadError((err.strerror or type(err).__name__).lower()) from None
    finally:
        os.close(fd)
    if len(data) > limit:
        raise ReadError(f"larger than {_size(limit)}")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ReadError("not a UTF-8 text file") from None


def _size(n: int) -> str:
    return f"{n // (1024 * 1024)} MiB" if n % (1024 * 1024) == 0 else f"{n} bytes"
