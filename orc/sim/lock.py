"""File locks that are waited for with a bound, and that name their holder.

A lock is an advisory `flock` on a file of orc's (it dies with its process, however it dies).
While held, the file holds its mark line, then one JSON line: the holder's pid, its start time
(/proc: a pid reused by another process is not taken for the holder), when it took the lock and
its command; released, the file holds the mark line only. A process that wants the lock polls
it (LOCK_NB) instead of blocking: after NOTICE_S it says once, on stderr, who holds it and since
when (a holder stopped by Ctrl-Z or SIGSTOP is said to be stopped: it will not let go by
itself), and after the bound (`ORC_LOCK_TIMEOUT` seconds, DEFAULT_TIMEOUT_S when unset) it gives
up with one error line (LockTimeout: `orc: error: ...`, exit 1). A build of the same code by a
running orc takes seconds to minutes, hence a bound of minutes, not seconds. Threads of one
process (orc test) take turns on a lock of their own first, within the same bound: a flock
would make one wait for its own process and name it as the holder.
"""
from __future__ import annotations

import contextlib
import fcntl
import json
import math
import os
import shlex
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from .. import files as files_mod
from .. import terminal
from ..cache_root import CacheError

__all__ = ["DEFAULT_TIMEOUT_S", "ENV", "NOTICE_S", "LockTimeout", "held", "holder_text", "timeout_s"]

ENV = "ORC_LOCK_TIMEOUT"
DEFAULT_TIMEOUT_S = 600.0  # ten minutes: longer than any build of one task seen (about 1 min)
NOTICE_S = 2.0  # a build that reuses the first one's waits well under this: silence till then
_POLL_S = (0.02, 0.25)  # the first and the longest pause between two tries
_RECORD_LIMIT = 4096  # bytes of a lock file read back (the command is cut to _COMMAND_CHARS)
_COMMAND_CHARS = 300


class LockTimeout(CacheError):
    """Waited for a lock past the bound: `orc: error: ...` exit 1 (orc.cli, as CacheError)."""


def timeout_s() -> float:
    """The bound from ORC_LOCK_TIMEOUT (seconds in ASCII digits, 0: do not wait), else
    DEFAULT_TIMEOUT_S."""
    from ..envvars import env_float

    return env_float(ENV, DEFAULT_TIMEOUT_S, 0.0, "seconds")


@contextlib.contextmanager
def held(path: Path, mark: bytes, what: str) -> Iterator[None]:
    """Hold the lock of file `path` (created, never through a link; its first line `mark`)
    while the block runs. `what` names it in the messages ("the build lock")."""
    with _thread_held(path, what):
        fd = os.open(path, os.O_RDWR | os.O_CREAT | files_mod.NOFOLLOW, 0o666)
        with os.fdopen(fd, "r+b") as handle:
            _acquire(handle, path, mark, what)
            _write(handle, path, mark, _record())  # a user's file of that name: refused, left as it is
            try:
                yield
            finally:
                with contextlib.suppress(OSError):  # a full disk: the lock still goes with the unlock
                    _write(handle, path, mark, b"")
                fcntl.flock(handle, fcntl.LOCK_UN)


_THREAD_LOCKS: dict[str, threading.Lock] = {}
_THREAD_LOCKS_GUARD = threading.Lock()


@contextlib.contextmanager
def _thread_held(path: Path, what: str) -> Iterator[None]:
    """The lock of `path` among this process's threads (orc test runs builds on threads): a
    flock of another open of the file would make a thread wait for its own process, and name
    it as the holder. Bounded like the wait for another process, without a notice."""
    with _THREAD_LOCKS_GUARD:
        mine = _THREAD_LOCKS.setdefault(os.path.abspath(path), threading.Lock())
    limit = timeout_s()
    if not mine.acquire(timeout=limit):
        raise LockTimeout(f"gave up after {limit:g} s waiting for {what} {str(path)!r}, held by another thread "
                          f"of this orc (pid {os.getpid()}); wait longer with {ENV}=SECONDS")
    try:
        yield
    finally:
        mine.release()


def _try(handle: IO[bytes]) -> bool:
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True


def _acquire(handle: IO[bytes], path: Path, mark: bytes, what: str) -> None:
    if _try(handle):
        return
    limit, start, said, pause = timeout_s(), time.monotonic(), False, _POLL_S[0]
    while True:
        waited = time.monotonic() - start
        if waited >= limit:
            raise LockTimeout(f"gave up after {limit:g} s waiting for {what} {str(path)!r}, "
                              f"{holder_text(path, mark)}; end that process, or wait longer with {ENV}=SECONDS")
        if not said and waited >= NOTICE_S:
            print(terminal.field(f"orc: waiting for {what} {str(path)!r}, {holder_text(path, mark)} "
                                 f"(giving up after {limit:g} s, {ENV})"), file=sys.stderr, flush=True)
            said = True
        wake = limit if said else min(limit, NOTICE_S)  # the next moment something is said
        time.sleep(max(0.001, min(pause, wake - waited)))
        pause = min(2 * pause, _POLL_S[1])
        if _try(handle):
            return


def _command() -> str:
    """This process's command as a user typed it: `orc run ...` (not the path of orc's
    __main__.py that `python -m orc` puts first), cut to _COMMAND_CHARS."""
    argv = list(sys.argv) or [sys.executable]
    head = Path(argv[0])
    argv[0] = "orc" if head.name == "__main__.py" and head.parent.name == "orc" else head.name
    return shlex.join(argv)[:_COMMAND_CHARS]


def _record() -> bytes:
    me = os.getpid()
    command = _command()
    data = {"pid": me, "start": _proc(me)[1], "since": round(time.time(), 3), "command": command}
    return (json.dumps(data) + "\n").encode()


def _write(handle: IO[bytes], path: Path, mark: bytes, record: bytes) -> None:
    """The mark line and `record`, over what the file held: an empty file (new, or an earlier
    orc's) or orc's own lock; any other file of that name is the user's and is left as it is."""
    handle.seek(0)
    head = handle.read(len(mark))
    if head not in (b"", mark):
        raise CacheError(f"{str(path)!r} is not a lock orc made: move it away or give another ORC_CACHE_DIR")
    handle.seek(0)
    handle.truncate()
    handle.write(mark + record)
    handle.flush()


def _proc(pid: int) -> tuple[str, str]:
    """(state letter, start time) of a process from /proc ('', '' when unknown)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            fields = f.read().rsplit(b")", 1)[1].split()
        return fields[0].decode(), fields[19].decode()
    except (OSError, IndexError, UnicodeDecodeError):
        return "", ""


def _holder(path: Path, mark: bytes) -> dict[str, object] | None:
    """The live holder's record in the lock file; None: none (a legacy orc's lock, a holder
    that has not written it yet, or one that is gone)."""
    data = files_mod.read_nofollow(path, _RECORD_LIMIT)
    if data is None or not data.startswith(mark):
        return None
    try:
        record = json.loads(data[len(mark):].decode())
    except (ValueError, UnicodeDecodeError):
        return None
    if not isinstance(record, dict) or not isinstance(record.get("pid"), int) or record["pid"] <= 0:
        return None
    state, start = _proc(record["pid"])
    if not state or (record.get("start") and start != record.get("start")):
        return None
    return {**record, "state": state}


def holder_text(path: Path, mark: bytes) -> str:
    """'held by pid N (COMMAND), stopped, since DATE (S s ago)', or why it cannot be said."""
    record = _holder(path, mark)
    if record is None:
        return "held by a process that left no record of itself (an earlier orc, or one starting)"
    command = str(record.get("command", ""))[:120]
    since = record.get("since")
    when = ""
    if isinstance(since, (int, float)) and math.isfinite(since):
        ago = max(0.0, time.time() - since)
        when = f", since {time.strftime('%Y-%m-%d %H:%M:%S', time.localtime(since))} ({ago:.0f} s ago)"
    stopped = ", stopped (Ctrl-Z or SIGSTOP: it will not go on until `kill -CONT` or `fg`)" \
        if record["state"] in ("T", "t") else ""
    return f"held by pid {record['pid']} ({command}){stopped}{when}"
