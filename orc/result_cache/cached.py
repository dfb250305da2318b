"""Run a command's front end through the cache: replay a verified entry, or compute and keep it.

What a computation printed is captured while it runs (both streams, in order) and replayed
through the same streams, so a hit prints the same bytes as the miss that wrote it.
"""
from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

from .. import memo_store
from . import record
from .key import context_digest, environment, front_key, orc_folders

T = TypeVar("T")
SYSTEM_FOLDERS = ("/proc", "/sys", "/dev")


def enabled() -> bool:
    return os.environ.get("ORC_FRONT_CACHE", "1") != "0"


def ignored_folders() -> tuple[str, ...]:
    """Not recorded: orc (hashed into the key), the Python's library and packages (their names
    and versions are in the key), the front end's own caches (each verifies its entries) and
    the kernel's folders. Only those folders: a project kept inside a venv's or the cache's
    folder is still recorded."""
    import sysconfig

    paths = sysconfig.get_paths()
    python = tuple(paths[k] for k in ("stdlib", "platstdlib", "purelib", "platlib") if k in paths)
    caches = tuple(str(memo_store.folder().parent / name) for name in ("grammar", "jinja", "front"))
    return orc_folders() + python + caches + SYSTEM_FOLDERS


class _Tee:
    """A stream that also appends what is written to `chunks` as (stream name, text)."""

    def __init__(self, inner: Any, name: str, chunks: list[tuple[str, str]]) -> None:
        self._inner, self._name, self._chunks = inner, name, chunks

    def write(self, text: str) -> int:
        self._chunks.append((self._name, text))
        return int(self._inner.write(text))

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


@contextlib.contextmanager
def _captured() -> Iterator[list[tuple[str, str]]]:
    chunks: list[tuple[str, str]] = []
    saved = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = _Tee(sys.stdout, "stdout", chunks), _Tee(sys.stderr, "stderr", chunks)  # type: ignore[assignment]
    try:
        yield chunks
    finally:
        sys.stdout, sys.stderr = saved


def lookup(key: str) -> dict[str, Any] | None:
    """The entry's payload when it is sound and every read it recorded still holds."""
    payload = memo_store.read(key)
    if payload is None or not isinstance(payload.get("reads"), dict) or not record.still_holds(payload["reads"]):
        return None
    return payload


def replay(payload: dict[str, Any]) -> int:
    """Print what the computation printed; its exit status."""
    for name, text in payload.get("output", []):
        # print, not write: a stream Python found closed at start (`orc check ... >&-`) is None,
        # and print to None writes nothing, as the computation's own prints did
        print(text, end="", file=sys.stdout if name == "stdout" else sys.stderr, flush=True)
    return int(payload.get("status", 1))


def compute(key: str | None, run: Callable[[], tuple[int, dict[str, Any] | None, T]],
            context: str | None = None) -> T:
    """Run the front end (`run` -> (exit status, the JSON the entry keeps, its result)),
    recording its reads and output, and store them under `key` when it succeeded. A failure is
    not kept: its user is editing the spec, and an error may come from a bound that is not an
    input (the automaton's construction time, orc/esterel/automaton.py Limits). An exception
    stores nothing; key None: no cache (run only). `context` (key.context_digest()): the
    checker's numeric kernels are memoized under it (orc/memo.py)."""
    if key is None:
        return run()[2]
    from .. import memo  # a hit replays without it

    # the ORC_* environment too: the automaton's limits (ORC_MAX_STATES ...) bound a kernel's result
    kernels = memo.MemoStore(memo_store.folder() / "memo", f"{context} {environment()}") if context is not None else None
    with record.recording(ignored_folders()) as reads, _captured() as output, memo.active(kernels):
        status, data, result = run()
    if status == 0:
        memo_store.write(key, {"reads": reads.to_json(), "output": [list(c) for c in output], "status": status,
                          "data": data})
    return result


def keys(command: str, options: dict[str, Any], tops: list[str]) -> tuple[str | None, str | None]:
    """(the entry's key, the context digest), or Nones when they cannot be made (the current
    folder deleted, an unreadable orc file): then the command runs without the cache."""
    try:
        context = context_digest()
        return front_key(command, options, tops, context), context
    except (OSError, ValueError):
        return None, None
