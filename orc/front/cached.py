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

from . import record, store
from .key import orc_folders

T = TypeVar("T")
SYSTEM_FOLDERS = ("/proc", "/sys", "/dev")


def enabled() -> bool:
    return os.environ.get("ORC_FRONT_CACHE", "1") != "0"


def ignored_folders() -> tuple[str, ...]:
    """Not recorded: orc (hashed into the key), the Python installation (its packages are in
    the key), the caches (each verifies its own entries) and the kernel's folders."""
    return orc_folders() + (sys.prefix, sys.base_prefix, sys.exec_prefix, str(store.folder().parent)) \
        + SYSTEM_FOLDERS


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
    payload = store.read(key)
    if payload is None or not isinstance(payload.get("reads"), dict) or not record.still_holds(payload["reads"]):
        return None
    return payload


def replay(payload: dict[str, Any]) -> int:
    """Print what the computation printed; its exit status."""
    for name, text in payload.get("output", []):
        getattr(sys, "stdout" if name == "stdout" else "stderr").write(text)
    sys.stdout.flush()
    return int(payload.get("status", 1))


def compute(key: str, run: Callable[[], tuple[int, dict[str, Any] | None, T]]) -> T:
    """Run the front end (`run` -> (exit status, the JSON the entry keeps, its result)),
    recording its reads and output, and store them under `key`. An exception stores nothing."""
    with record.recording(ignored_folders()) as reads, _captured() as output:
        status, data, result = run()
    store.write(key, {"reads": reads.to_json(), "output": [list(c) for c in output], "status": status,
                      "data": data})
    return result
