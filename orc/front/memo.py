"""The checker's numeric kernels, memoized by the content of their inputs (JSON, never pickle).

The checks that need numpy (a joint's inertia eigenvalues, the mass matrix sampled over the
joint ranges, a frame's rotation check and projection, FK of the initial configuration, the
trajectory's spline solve) are pure functions of a few numbers. `memoized(kernel, *args)` is
`kernel(*args)` with its result passed through JSON, so a result read back from the memo and
one just computed are the same Python values (floats round-trip exactly; tuples become lists:
the callers read lists). While a front-end computation runs (orc/front/cached.compute), the
results are kept in `<cache>/front/memo/<sha256>.json`, named by the kernel, its inputs'
canonical text and the computation's context (orc's digest, the Python and the installed
packages: numpy's version among them), and verified like the front-end entries
(orc/front/store.py). So a rerun whose changed values reach no kernel (a new `SING.det_s`)
runs the whole checker without importing numpy. Outside such a computation (the library, the
tests, `ORC_FRONT_CACHE=0`) nothing is read or written: the kernel runs.

Inputs are encoded by `canonical`: numbers, strings, booleans, None, lists, tuples (tagged),
dicts with string keys and frozen dataclasses (the IR's robot, spans), field by field; any other
type is not memoized (the kernel runs), so a key can never alias two different inputs.
"""
from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, TypeVar

T = TypeVar("T")
FORMAT = "orc-memo 1"
MAX_MEMOS = 5000  # about 1 kB each


class _NotCanonical(TypeError):
    """An input the key cannot name exactly: the kernel runs without the memo."""


def canonical(x: Any) -> Any:
    """`x` as JSON data that tells apart every two different inputs (types included)."""
    if x is None or isinstance(x, (str, bool, int, float)):
        return x
    if isinstance(x, list):
        return [canonical(v) for v in x]
    if isinstance(x, tuple):
        return {"t": [canonical(v) for v in x]}
    if isinstance(x, dict) and all(isinstance(k, str) for k in x):
        return {"d": {k: canonical(v) for k, v in x.items()}}
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        kind = type(x)
        return {"c": f"{kind.__module__}.{kind.__qualname__}",
                "f": [canonical(getattr(x, f.name)) for f in dataclasses.fields(x)]}
    raise _NotCanonical(type(x).__name__)


def _through_json(value: Any) -> Any:
    return json.loads(json.dumps(value))


class MemoStore:
    """The memo of one front-end computation: its context digest and an in-process copy."""

    def __init__(self, folder: Path, context: str) -> None:
        self.folder, self.context = folder, context
        self.seen: dict[str, Any] = {}

    def key(self, name: str, args: Any) -> str:
        blob = json.dumps([FORMAT, self.context, name, args], sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()

    def get(self, key: str) -> tuple[bool, Any]:
        from . import store

        if key in self.seen:
            return True, self.seen[key]
        payload = store.read_in(self.folder, key)
        if payload is None or "result" not in payload:
            return False, None
        self.seen[key] = payload["result"]
        return True, payload["result"]

    def put(self, key: str, result: Any) -> None:
        from . import store

        self.seen[key] = result
        store.write_in(self.folder, key, {"result": result}, MAX_MEMOS)


_active: list[MemoStore] = []


@contextlib.contextmanager
def active(store: MemoStore | None) -> Iterator[None]:
    """Memoize the kernels called in the block in `store` (None: run them)."""
    if store is None:
        yield
        return
    _active.append(store)
    try:
        yield
    finally:
        _active.pop()


def memoized(kernel: Callable[..., T], *args: Any) -> T:
    """kernel(*args) through JSON, read from the active memo when it holds it."""
    memo = _active[-1] if _active else None
    key = None
    if memo is not None:
        try:
            key = memo.key(f"{kernel.__module__}.{kernel.__qualname__}", canonical(list(args)))
        except (_NotCanonical, ValueError):  # ValueError: a circular value
            key = None
    if memo is not None and key is not None:
        found, result = memo.get(key)
        if found:
            return result  # type: ignore[no-any-return]
    result = _through_json(kernel(*args))
    if memo is not None and key is not None:
        memo.put(key, result)
    return result  # type: ignore[no-any-return]
