"""Where the build cache lives, `orc cache info|clean`, and entries that verify themselves.

The cache is the user's, shared by every working folder: `$ORC_CACHE_DIR`, else
`$XDG_CACHE_HOME/orc`, else `~/.cache/orc` (docs/simulation.md, "Build cache").

An entry `<cache>/<key>/` holds the generated sources, the `task` binary and `manifest.json`:
the key, the sha256 and size of the binary and the sha256 of the sources as built. Before an
entry is reused, its manifest must name its own key (an entry copied or moved under another
key is refused) and the binary must have the recorded size and checksum (a truncated, empty or
swapped binary is refused). A refused entry is reported once (`orc: warning: ...`), moved
aside and rebuilt. The entries of the precompiled part (orc/sim/precompiled.py) are verified
alike, their precompiled header and object in place of the binary.
"""
from __future__ import annotations

import argparse
import contextlib
import fcntl
import json
import os
import re
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path

from ..digest import content_hash
from .cache_root import CacheError, cache_root
from .commit import sha256_file

__all__ = ["cache_root", "cmd_cache", "discard", "problem", "write_manifest"]

MANIFEST = "manifest.json"


def write_manifest(entry: Path, key: str, files: dict[str, str], artifacts: tuple[str, ...] = ("task",)) -> None:
    """The key, the sources' hash and the sha256 and size of each built file (`task`, or the
    precompiled part's header and object, orc/sim/precompiled.py)."""
    data: dict[str, object] = {"key": key, "sources_sha256": content_hash(files)}
    for name in artifacts:
        path = entry / name
        prefix = "binary" if name == "task" else name
        data[f"{prefix}_sha256"], data[f"{prefix}_bytes"] = sha256_file(path), path.stat().st_size
    (entry / MANIFEST).write_text(json.dumps(data, indent=1) + "\n")


def problem(entry: Path, key: str, artifacts: tuple[str, ...] = ("task",)) -> str | None:
    """Why the entry cannot be reused (None: it can; 'missing': there is none)."""
    if not entry.exists():
        return "missing"
    try:
        data = json.loads((entry / MANIFEST).read_text())
        if not isinstance(data, dict):
            return "its manifest is not an object"
        if data.get("key") != key:
            return f"its manifest names another key ({str(data.get('key'))[:20]})"
        for name in artifacts:
            why = _artifact_problem(entry / name, data, "binary" if name == "task" else name)
            if why:
                return why
    except FileNotFoundError:
        return "it has no manifest"
    except (OSError, ValueError) as err:
        return f"it cannot be read ({type(err).__name__})"
    return None


def _artifact_problem(path: Path, data: dict[str, object], prefix: str) -> str | None:
    what = "its binary" if prefix == "binary" else f"its {prefix}"
    if not path.is_file():
        return "it has no binary" if prefix == "binary" else f"it has no {prefix}"
    size = path.stat().st_size
    if size != data.get(f"{prefix}_bytes"):
        return f"{what} has {size} bytes, {data.get(f'{prefix}_bytes')} were built"
    if sha256_file(path) != data.get(f"{prefix}_sha256"):
        return f"{what}'s checksum differs from the one built"
    return None


def discard(entry: Path) -> None:
    """Move a refused entry aside (atomic for a concurrent reader), then delete it."""
    aside = entry.with_name(f"{entry.name}.bad.tmp-{os.getpid()}")
    with contextlib.suppress(OSError):
        os.replace(entry, aside)
    shutil.rmtree(aside, ignore_errors=True)
    if entry.is_file() or entry.is_symlink():
        with contextlib.suppress(OSError):
            entry.unlink()


@contextlib.contextmanager
def entry_lock(root: Path, key: str) -> Iterator[None]:
    """Held while one process checks and builds the entry `key`: a second process building the
    same code (parallel test workers, two terminals) waits, then reuses the first one's build
    instead of compiling it again. The lock is advisory (flock) and dies with its process."""
    root.mkdir(parents=True, exist_ok=True)
    with open(root / f"{key}.lock", "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


FRONT = ("grammar", "jinja", "front")  # the front end's caches (orc/grammar_cache.py, orc/templating.py, orc/front/)


_ENTRY = re.compile(r"[0-9a-f]{8,64}((\.bad)?\.tmp-[0-9]+)?")  # <key>, <key>[.bad].tmp-<pid> (build.py)


def _entries(root: Path) -> list[Path]:
    """The cache's own entries: nothing else in the folder is counted or removed."""
    if not root.is_dir():
        return []
    return sorted(p for p in root.iterdir() if p.is_dir() and (_ENTRY.fullmatch(p.name) or p.name in FRONT))


def _size(p: Path) -> int:
    return sum(f.stat().st_size for f in p.rglob("*") if f.is_file() and not f.is_symlink())


def cmd_cache(args: argparse.Namespace) -> int:
    """`orc cache info`: the folder, its entries and their size; `orc cache clean`: remove them."""
    root = cache_root()
    if root.exists() and not root.is_dir():  # said, not "0 entries" (a build would refuse it too)
        raise CacheError(f"the build cache '{root}' is not a directory (ORC_CACHE_DIR)")
    entries = _entries(root)
    if args.action == "info":
        total = sum(_size(e) for e in entries)
        print(f"orc: build cache {root}: {len(entries)} entries, {total / 1e6:.1f} MB")
        return 0
    for e in entries:
        shutil.rmtree(e, ignore_errors=True)
    for lock in root.glob("*.lock") if root.is_dir() else ():
        if _ENTRY.fullmatch(lock.stem):
            with contextlib.suppress(OSError):
                lock.unlink()
    print(f"orc: removed {len(entries)} entries from {root}", file=sys.stderr)
    return 0
