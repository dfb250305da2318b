"""The checker's numeric kernels, memoized by the content of their inputs (JSON, never pickle).

The checks that need numpy (a joint's inertia eigenvalues, the mass matrix sampled over the
joint ranges, a frame's rotation check and projection, FK of the initial configuration, the
trajectory's spline solve) are pure functions of a few numbers. `memoized(kernel, *args)` is
`kernel(*args)` with its result passed through JSON, so a result read back from the memo and
one just computed are the same Python values (floats round-trip exactly; tuples become lists:
the callers read lists). While a front-end computation runs (orc/result_cache/cached.py compute), the
results are kept in `<cache>/front/memo/<sha256>.json`, named by the kernel, its inputs'
canonical text and the computation's context (orc's digest, the Python and the installed
packages: numpy's version among them), and verified like the front-end entries
(orc/memo_store.py). So a rerun whose changed values reach no kernel (a new `SING.det_s`)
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
MAX_MEMOS = 5000  # a kernel's result: about 1 kB each
MAX_TREES = 500  # a file's syntax tree (orc/syntax/tree_memo.py): 20-100 kB each, in trees/


class _NotCanonical(TypeError):
    """An input the key cannot name exactly: the kernel runs without the memo."""


def canonical(x: Any) -> Any:
    """`x` as JSON data that tells apart every two different inputs (types included: a str or
    float subclass, a lark Token, is refused). Every JSON object it makes is one of
    {"t": [items]} (a tuple), {"d": [[key, value], ...]} (a dict), {"c": class, "f": [fields]}
    (a dataclass, its fields in order)."""
    kind = type(x)
    if x is None or kind in (str, bool, int, float):
        return x
    if kind is list:
        return [canonical(v) for v in x]
    if kind is tuple:
        return {"t": [canonical(v) for v in x]}
    if kind is dict:
        return {"d": [[canonical(k), canonical(v)] for k, v in x.items()]}
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {"c": f"{kind.__module__}.{kind.__qualname__}",
                "f": [canonical(getattr(x, f.name)) for f in dataclasses.fields(x)]}
    raise _NotCanonical(kind.__name__)


def _decoder(classes: dict[str, type]) -> Callable[[dict[str, Any]], Any]:
    """json's object_hook inverting `canonical` for dataclasses of `classes` (name -> class,
    built with their fields in order) only: any other object is a damaged text (ValueError)."""
    def decode(x: dict[str, Any]) -> Any:
        if len(x) == 1 and "t" in x:
            return tuple(x["t"])
        if len(x) == 1 and "d" in x:
            return {k: v for k, v in x["d"]}
        if len(x) == 2 and "c" in x and "f" in x and x["c"] in classes:
            return classes[x["c"]](*x["f"])
        raise ValueError("not a canonical text")
    return decode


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

    def get(self, key: str, kind: str = "") -> tuple[bool, Any]:
        """(found, the result kept under `key`); `kind` "trees": the syntax trees' folder."""
        from . import memo_store

        if key in self.seen:
            return True, self.seen[key]
        payload = memo_store.read_in(self.folder / kind if kind else self.folder, key)
        if payload is None or "result" not in payload:
            return False, None
        self.seen[key] = payload["result"]
        return True, payload["result"]

    def put(self, key: str, result: Any, kind: str = "") -> None:
        from . import memo_store

        self.seen[key] = result
        memo_store.write_in(self.folder / kind if kind else self.folder, key, {"result": result},
                       MAX_TREES if kind else MAX_MEMOS)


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


def memoized_tree(classes: dict[str, type], kernel: Callable[..., T], *args: Any) -> T:
    """kernel(*args) for a kernel whose result is a tree of the dataclasses `classes` (the syntax
    tree of a file), through its canonical text: read from the active memo when it holds it. A
    result that is no such tree is returned as computed, and not kept."""
    decode = _decoder(classes)
    memo = _active[-1] if _active else None
    key = memo.key(f"{kernel.__module__}.{kernel.__qualname__}", canonical(list(args))) if memo is not None else None
    if memo is not None and key is not None:
        found, text = memo.get(key, "trees")
        if found and isinstance(text, str):
            # a damaged entry (not JSON, nested past recursion, a field a class lacks) is recomputed
            with contextlib.suppress(ValueError, TypeError, KeyError, RecursionError):
                return json.loads(text, object_hook=decode)  # type: ignore[no-any-return]
    result = kernel(*args)
    try:
        text = json.dumps(canonical(result))
        tree = json.loads(text, object_hook=decode)
    except ValueError:  # _NotCanonical is a TypeError, a class outside `classes` a ValueError
        return result
    except TypeError:
        return result
    if memo is not None and key is not None:
        memo.put(key, text, "trees")
    return tree  # type: ignore[no-any-return]
