"""Front-end entries on disk: JSON only (never pickle: reading must not run code), verified,
written atomically.

`<cache>/front/<key>.json` holds {"format", "key", "sha256" (of the canonical payload text),
"payload"}; an entry whose format, key or checksum is wrong, or that does not parse, is
ignored (the command takes the full path and writes it again). The generated files of a
compiled task are kept once per content in `<cache>/front/code/<hash>.json` (every run-time
value of one task shares them), named by orc.digest.content_hash of the files and checked
against it when read. At most MAX_ENTRIES entries and MAX_CODES code files are kept: beyond,
the oldest half goes (an entry whose code went is recomputed). Nothing is written or pruned
unless `front/` is orc's (made and marked by orc, orc/files.py own_folder; or an earlier orc's
in a cache folder that is orc's own, orc/cache_root.py), and its subfolders are reached without
following a link: a user's folder named `front` in ORC_CACHE_DIR is left alone.
"""
from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
from pathlib import Path
from typing import Any

from . import files
from .cache_root import cache_root
from .digest import content_hash

FORMAT = "orc-front-entry 1"
MAX_ENTRIES = 2000  # about 20 kB each
MAX_CODES = 200  # about 300 kB each


def folder() -> Path:
    return cache_root() / "front"


def _checksum(payload: Any) -> str:
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


@functools.cache
def _usable(where: Path) -> bool:
    """Whether orc may write in `where`: front/ (orc's own) or a folder below it, made here."""
    from .cache_root import cache_folder

    front = folder()
    try:
        rel = where.relative_to(front)
    except ValueError:  # a folder of its own (a memo given by its caller): made and marked by orc
        return _own_chain(where)
    if cache_folder(front) is None:
        return False
    try:
        if rel.parts:
            files.inside(front, f"{rel.as_posix()}/-")  # the folders made, no link followed
    except OSError:
        return False
    return True


def _own_chain(where: Path) -> bool:
    """Whether `where` is orc's (orc/files.py own_folder), its missing parents made (and marked)
    first; an existing folder orc did not mark is never written in."""
    parent = where.parent
    if parent != where and not os.path.lexists(parent) and not _own_chain(parent):
        return False
    return files.own_folder(where)


def write_atomic(path: Path, text: str) -> None:
    """A concurrent reader sees the old file or the new one; a failure (read-only cache, full
    disk, a folder that is not orc's) only costs the full path next time."""
    if not _usable(path.parent):
        return
    with contextlib.suppress(OSError):
        with files.scratch(path.parent) as tmp:
            (tmp / "new").write_text(text)
            os.replace(tmp / "new", path)


def read(key: str) -> dict[str, Any] | None:
    """The payload stored under `key`, or None (missing, damaged, foreign)."""
    return read_in(folder(), key)


def read_in(where: Path, key: str) -> dict[str, Any] | None:
    """The payload stored under `key` in folder `where` (entries, orc/memo.py's results)."""
    try:
        stored = json.loads((where / f"{key}.json").read_text())
        if not isinstance(stored, dict) or stored.get("format") != FORMAT or stored.get("key") != key:
            return None
        payload = stored.get("payload")
        if not isinstance(payload, dict) or stored.get("sha256") != _checksum(payload):
            return None
        return payload
    except (OSError, ValueError):
        return None


def write(key: str, payload: dict[str, Any]) -> None:
    write_in(folder(), key, payload, MAX_ENTRIES)


def write_in(where: Path, key: str, payload: dict[str, Any], most: int) -> None:
    entry = {"format": FORMAT, "key": key, "sha256": _checksum(payload), "payload": payload}
    write_atomic(where / f"{key}.json", json.dumps(entry, sort_keys=True))
    _prune(where, most)


def _prune(where: Path, most: int) -> None:
    if not _usable(where):
        return
    with contextlib.suppress(OSError):
        names = [n for n in os.listdir(where) if n.endswith(".json")]  # no stat below the bound
        if len(names) <= most:
            return
        entries = sorted((where / n for n in names), key=lambda p: p.stat().st_mtime)
        for p in entries[: len(entries) // 2]:
            with contextlib.suppress(OSError):
                p.unlink()


def write_code(files: dict[str, str]) -> str:
    """Keep a task's generated files; their name (content hash)."""
    name = content_hash(files)
    path = folder() / "code" / f"{name}.json"
    if (path, name) not in _verified and read_code(name) is None:
        write_atomic(path, json.dumps(files, sort_keys=True))
        _prune(path.parent, MAX_CODES)
    return name


_verified: set[tuple[Path, str]] = set()  # code files this process read and checked (write_code skips them)


def read_code(name: str) -> dict[str, str] | None:
    """The generated files kept under `name`, if they are there and hash to it."""
    path = folder() / "code" / f"{name}.json"
    _verified.discard((path, name))
    try:
        files = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(files, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in files.items()):
        return None
    if content_hash(files) != name:
        return None
    _verified.add((path, name))
    return files
