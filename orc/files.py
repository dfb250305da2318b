"""Writing files safely: only what orc owns, never half-written, never through a symbolic link.

What orc writes or removes is recognised by orc's own markers, never by a name a user's file
could have:

- a temporary lives in a *scratch folder* `.orc-tmp-<token>` that orc made itself, holding the
  marker `.orc` (`orc temporary 1`, the pid and start time of the process, the token); a scratch
  folder is removed later only when its marker says so and its process is gone (`clean_stale`);
- a folder orc creates for itself (the caches' `front/`, `grammar/`, `jinja/`) holds the marker
  `.orc` (`orc folder 1`), and orc uses such a folder only when it carries the marker;
- an output folder (`orc run -o`, `orc compile -o`, figures, pages, studies) holds the manifest
  `.orc-files`: the names orc wrote there. A file orc would write that exists and is not listed
  is a user's: orc refuses (`UnsafePath`) and leaves it; orc prunes only listed names;
- a path below the folder orc writes is walked one component at a time with lstat: a symbolic
  link or a `..` on the way is refused, never followed out of the folder.
"""
from __future__ import annotations

import contextlib
import errno
import itertools
import json
import os
import secrets
import shutil
import stat
from collections.abc import Iterable, Iterator
from pathlib import Path, PurePosixPath
from typing import Any

MARK = ".orc"  # the marker file of every folder orc makes
TEMP_PREFIX = ".orc-tmp-"
TEMP_FORMAT = "orc temporary 1"
FOLDER_FORMAT = "orc folder 1"
MANIFEST = ".orc-files"
MANIFEST_FORMAT = "orc output files 1"
NOFOLLOW = getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
_MARK_LIMIT = 4096
_MANIFEST_LIMIT = 4 * 1024 * 1024
_serial = itertools.count()


class UnsafePath(OSError):
    """A write or removal orc refuses: the path is a user's, or leads out of the folder through a
    symbolic link or `..`. An OSError whose strerror is the whole message, so that the callers'
    `cannot write ...: {err.strerror}` lines say why."""

    def __init__(self, message: str) -> None:
        super().__init__(errno.EPERM, message)


def _shown(path: Path | str) -> str:
    return repr(str(path))


def write_new(path: Path, data: bytes, mode: int = 0o666) -> None:
    """Create `path` (never an existing file, never through a link) holding `data`."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | NOFOLLOW, mode)
    with os.fdopen(fd, "wb") as f:
        f.write(data)


def open_new(path: Path) -> Any:
    """A text file created at `path` for writing (never an existing one, never through a link)."""
    return os.fdopen(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | NOFOLLOW, 0o666), "w")


def read_nofollow(path: Path, limit: int | None = None) -> bytes | None:
    """The bytes of a regular file (None: missing, a link, not a regular file, over `limit`)."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | NOFOLLOW)
    except (OSError, ValueError):
        return None
    with os.fdopen(fd, "rb") as f:
        st = os.fstat(f.fileno())
        if not stat.S_ISREG(st.st_mode) or (limit is not None and st.st_size > limit):
            return None
        return f.read() if limit is None else f.read(limit + 1)


def lstat(path: Path) -> os.stat_result | None:
    try:
        return os.lstat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None


def check_path(path: Path | str) -> None:
    """A path the system cannot take (a NUL) is refused with a message, never a ValueError."""
    if "\0" in str(path):
        raise UnsafePath(f"{_shown(path)} contains a NUL character")


# ---------------------------------------------------------------- processes, markers
def _start_time(pid: int) -> str:
    """The process's start time (Linux /proc; '' elsewhere): a pid reused by another process
    after orc died does not keep orc's temporaries alive."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            return f.read().rsplit(b")", 1)[1].split()[19].decode()
    except (OSError, IndexError):
        return ""


def _alive(pid: int, start: str) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    now = _start_time(pid)
    return not (start and now and now != start)


def read_marker(folder: Path) -> tuple[str, dict[str, object]] | None:
    """(format line, data) of the marker orc wrote in `folder`, None when there is none."""
    data = read_nofollow(folder / MARK, _MARK_LIMIT)
    if data is None or len(data) > _MARK_LIMIT:
        return None
    head, _, rest = data.decode("utf-8", "replace").partition("\n")
    if not head.startswith("orc "):
        return None
    try:
        fields = json.loads(rest) if rest.strip() else {}
    except ValueError:
        return None
    return (head, fields) if isinstance(fields, dict) else None


def make_scratch(parent: Path) -> Path:
    """A new scratch folder of this process in `parent`, marked (see the module's text)."""
    token = secrets.token_hex(8)
    path = parent / f"{TEMP_PREFIX}{token}"
    os.mkdir(path, 0o700)
    me = os.getpid()
    mark = {"pid": me, "start": _start_time(me), "token": token, "uid": os.getuid()}
    write_new(path / MARK, f"{TEMP_FORMAT}\n{json.dumps(mark)}\n".encode())
    return path


@contextlib.contextmanager
def scratch(parent: Path) -> Iterator[Path]:
    """A scratch folder in `parent` for the temporaries of one step, removed after it."""
    path = make_scratch(parent)
    try:
        yield path
    finally:
        shutil.rmtree(path, ignore_errors=True)


def stale(entry: Path) -> bool:
    """Whether `entry` is a scratch folder orc made whose process is gone (only those go)."""
    st = lstat(entry)
    if not entry.name.startswith(TEMP_PREFIX) or st is None or not stat.S_ISDIR(st.st_mode):
        return False
    if st.st_uid != os.getuid():
        return False  # another user's (a shared /tmp)
    mark = read_marker(entry)
    if mark is None or mark[0] != TEMP_FORMAT:
        return False
    data = mark[1]
    pid, start = data.get("pid"), data.get("start", "")
    if data.get("token") != entry.name[len(TEMP_PREFIX):] or not isinstance(pid, int) or pid <= 0:
        return False
    return pid != os.getpid() and not _alive(pid, str(start))


def clean_stale(folder: Path) -> list[str]:
    """Remove the scratch folders in `folder` of orc processes that are gone (killed with
    SIGKILL); the names removed. Nothing else is looked at."""
    try:
        names = [n for n in os.listdir(folder) if n.startswith(TEMP_PREFIX)]
    except (OSError, ValueError):
        return []
    out = []
    for name in names:
        if stale(folder / name):
            shutil.rmtree(folder / name, ignore_errors=True)
            out.append(name)
    return out


def own_folder(path: Path, legacy: bool = False) -> bool:
    """Whether orc may keep its files in the folder `path`: made now (and marked), or carrying
    orc's marker; `legacy`: an unmarked folder is taken too (the parent is orc's own)."""
    try:
        os.mkdir(path)
    except FileExistsError:
        st = lstat(path)
        if st is None or not stat.S_ISDIR(st.st_mode):
            return False
        return legacy or read_marker(path) is not None
    except (OSError, ValueError):
        return False
    with contextlib.suppress(OSError):
        write_new(path / MARK, f"{FOLDER_FORMAT}\n".encode())
    return True


# ---------------------------------------------------------------- paths inside a folder
def inside(base: Path, name: str, make: bool = True) -> Path:
    """`base/name` for a relative `name` without `..`, its folders made (`make`) one at a time:
    a symbolic link, or a file, on the way is refused, so nothing is written out of `base`."""
    check_path(name)
    rel = PurePosixPath(name)
    if rel.is_absolute() or not rel.parts or any(p in ("..", ".", "") for p in rel.parts):
        raise UnsafePath(f"{_shown(name)} is not a path inside {_shown(base)}")
    cur = base
    for part in rel.parts[:-1]:
        cur = cur / part
        st = lstat(cur)
        if st is None and make:
            with contextlib.suppress(FileExistsError):  # another process made it meanwhile
                os.mkdir(cur)
            st = lstat(cur)  # and what stands there now is judged as any other
        if st is not None and stat.S_ISLNK(st.st_mode):
            raise UnsafePath(f"{_shown(cur)} is a symbolic link: orc does not write through it")
        elif st is not None and not stat.S_ISDIR(st.st_mode):
            raise UnsafePath(f"{_shown(cur)} is not a folder")
    return cur / rel.parts[-1]


class Manifest:
    """The names orc wrote in `folder` (relative paths), kept in `folder/.orc-files`."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.path = folder / MANIFEST
        self.names: set[str] = set()
        st = lstat(self.path)
        self.foreign = st is not None  # an existing file must prove itself orc's manifest
        data = read_nofollow(self.path, _MANIFEST_LIMIT)
        try:
            doc = json.loads(data) if data is not None else None
        except ValueError:
            doc = None
        if isinstance(doc, dict) and doc.get("format") == MANIFEST_FORMAT and isinstance(doc.get("files"), list):
            self.names = {n for n in doc["files"] if isinstance(n, str)}
            self.foreign = False

    def check(self, names: Iterable[str]) -> None:
        """Refuse when one of `names` exists in the folder and orc did not write it."""
        if self.foreign:
            raise UnsafePath(f"{_shown(self.path)} is not orc's list of its files: orc leaves "
                             "the folder alone; give another folder")
        for name in names:
            if name not in self.names and lstat(self.folder / name) is not None:
                raise UnsafePath(f"{_shown(self.folder / name)} was not written by orc (not listed in "
                                 f"{MANIFEST}): orc leaves it; move it away or give another folder")

    def save(self, add: Iterable[str] = (), drop: Iterable[str] = ()) -> None:
        new = (self.names | set(add)) - set(drop)
        if new == self.names and lstat(self.path) is not None:
            return
        self.check(())
        self.names = new
        text = json.dumps({"format": MANIFEST_FORMAT, "files": sorted(new)}, indent=0) + "\n"
        with scratch(self.folder) as tmp:
            write_new(tmp / MANIFEST, text.encode())
            os.replace(tmp / MANIFEST, self.path)


def replace_file(path: Path, data: bytes) -> Path:
    """Write `data` as `path` in an output folder: whole or not at all, only over a file orc
    wrote there (its manifest), the name recorded; returns `path`."""
    check_path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    clean_stale(path.parent)
    with scratch(path.parent) as tmp:
        new = tmp / f"new-{next(_serial)}"
        write_new(new, data)
        owned = Manifest(path.parent)
        owned.check([path.name])
        owned.save(add=[path.name])
        os.replace(new, path)
    return path


def place(src: Path, folder: Path, name: str) -> Path:
    """Move the file `src` (a temporary of orc's) to `folder/name`, like replace_file."""
    check_path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    owned = Manifest(folder)
    owned.check([name])
    owned.save(add=[name])
    os.replace(src, folder / name)
    return folder / name


# ---------------------------------------------------------------- generated files
def write_if_changed(path: Path, text: str, tmp: Path | None = None) -> bool:
    """Write `text` to `path` unless it already holds it; True when written.

    Unchanged files keep their mtimes, so `make` in a generated folder rebuilds nothing. The
    text goes to a temporary file (in `tmp`, a scratch folder, or one of its own) renamed over
    the target: a reader (or an interrupted run) sees the old content or the new one, never a
    mix; a symbolic link at `path` is replaced, never written through.
    """
    check_path(path)
    data = text.encode()
    if read_nofollow(path) == data:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    with contextlib.nullcontext(tmp) if tmp is not None else scratch(path.parent) as where:
        new = where / f"new-{next(_serial)}"
        write_new(new, data)
        os.replace(new, path)
    return True


def write_tree(files: dict[str, str], out: Path, prune: bool = False, manifest: bool = False) -> list[str]:
    """Writes the files (relative path -> text) under `out`; returns the names written.

    manifest: `out` is an output folder (orc compile -o): a file orc would change that exists and
    is not in its manifest is refused before anything is written, and the names are recorded.
    prune: also delete the files under `out` that are not in `files` (with a manifest: only
    those it lists; without one the caller owns the whole folder).
    """
    check_path(out)
    out.mkdir(parents=True, exist_ok=True)
    clean_stale(out)
    targets = {name: inside(out, name, make=False) for name in files}  # refused before anything is made
    owned = Manifest(out) if manifest else None
    if owned is not None:
        owned.check(n for n, p in targets.items() if read_nofollow(p) != files[n].encode())
    targets = {name: inside(out, name) for name in files}
    with scratch(out) as tmp:
        changed = [name for name, text in files.items() if write_if_changed(targets[name], text, tmp)]
    if owned is not None:
        gone = sorted(owned.names - set(files)) if prune else []
        for name in gone:
            with contextlib.suppress(OSError, UnsafePath):
                p = inside(out, name, make=False)
                st = lstat(p)
                if st is not None and not stat.S_ISDIR(st.st_mode):
                    p.unlink()
        owned.save(add=files, drop=gone)
    elif prune:
        for p in sorted(out.rglob("*")):
            rel = p.relative_to(out)
            if rel.parts[0].startswith(TEMP_PREFIX) or rel.as_posix() in files:
                continue
            if p.is_symlink() or p.is_file():
                p.unlink()
    return changed


# ---------------------------------------------------------------- reading sources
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
