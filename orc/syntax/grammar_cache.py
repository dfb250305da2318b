"""The LALR tables of a grammar, built once and kept as JSON in the user's cache.

Building orc's parser (lark's LALR analysis of grammar/*.lark) costs about 0.5 s of CPU, more
than the rest of `orc check`; loading the same tables back costs about 20 ms. Lark's own
`cache=` option would do this with pickle, which runs code from whatever file it reads: the
tables are stored as plain JSON instead (lark's `memo_serialize` data with tuples and
non-string keys tagged), so a damaged or foreign file can at worst fail to load, and then the
parser is built as before and the file rewritten.

A file is named by the sha256 of the grammar text, the Lark options and lark's version, and
names that key inside: a changed grammar or another lark never meets an old table.
`ORC_FRONT_CACHE=0` turns the cache off (the benchmark's baseline, bench/bench_front.py).
Tables are written only into a `grammar/` folder that is orc's (orc/cache_root.py front_folder:
made and marked by orc), through a scratch folder of its own (orc/files.py).
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import os
from pathlib import Path
from typing import Any

import lark

from ..cache_root import cache_root

FORMAT = 1  # of the JSON below: in the key, so another layout is never read


def _key(text: str, options: dict[str, Any]) -> str:
    blob = json.dumps([FORMAT, lark.__version__, text, sorted(options.items())], default=repr)
    return hashlib.sha256(blob.encode()).hexdigest()


def _encode(x: Any) -> Any:
    """JSON with the two things it lacks: tuples and dicts whose keys are not all strings."""
    if isinstance(x, tuple):
        return {"t": [_encode(v) for v in x]}
    if isinstance(x, list):
        return [_encode(v) for v in x]
    if isinstance(x, dict):
        return {"d": [[_encode(k), _encode(v)] for k, v in x.items()]}
    if x is None or isinstance(x, (str, int, float, bool)):
        return x
    raise TypeError(f"cannot store {type(x).__name__} in a grammar table")


def _decode_object(x: dict[str, Any]) -> Any:
    """The inverse of _encode as json's object_hook: called on every JSON object of the file,
    innermost first (its items already decoded); the file's own record is left a dict."""
    if len(x) == 1 and "t" in x:
        return tuple(x["t"])
    if len(x) == 1 and "d" in x:
        return {k: v for k, v in x["d"]}
    return x


def _path(key: str) -> Path:
    return cache_root() / "grammar" / f"{key}.json"


def _read(key: str) -> lark.Lark | None:
    try:
        stored = json.loads(_path(key).read_text(), object_hook=_decode_object)
        if not isinstance(stored, dict) or stored.get("key") != key:
            return None
        return lark.Lark._load_from_dict(stored["data"], stored["memo"])
    except Exception:  # noqa: BLE001 - any damage means: build it again
        return None


def _write(key: str, parser: lark.Lark) -> None:
    """Atomically (a concurrent reader sees the old file or the new one); failures are silent:
    a read-only cache, or a `grammar` folder that is not orc's, only costs the build next time."""
    from .. import files
    from ..cache_root import front_folder

    with contextlib.suppress(OSError, TypeError, ValueError):
        where = front_folder("grammar")
        if where is None:
            return
        data, memo = parser.memo_serialize([lark.lexer.TerminalDef, lark.grammar.Rule])
        with files.scratch(where) as tmp:
            (tmp / "new").write_text(json.dumps({"key": key, "data": _encode(data), "memo": _encode(memo)}))
            os.replace(tmp / "new", where / f"{key}.json")


def cached_lark(text: str, **options: Any) -> lark.Lark:
    """Lark(text, **options), its tables read from the cache when they were built before."""
    if os.environ.get("ORC_FRONT_CACHE", "1") == "0":
        return lark.Lark(text, **options)
    key = _key(text, options)
    parser = _read(key)
    if parser is None:
        parser = lark.Lark(text, **options)
        _write(key, parser)
    return parser
