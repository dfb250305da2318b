"""`orc cache info|clean`: where the build cache is and how big, or empty it (orc's own entries
only, by their markers: orc/sim/build_cache.py)."""
from __future__ import annotations

import argparse
import contextlib
import shutil
import sys
from pathlib import Path

from .. import terminal
from ..cache_root import CacheError, cache_root
from ..sim.build_cache import sorted_root


def _size(p: Path) -> int:
    return sum(f.stat().st_size for f in p.rglob("*") if f.is_file() and not f.is_symlink())


def cmd_cache(args: argparse.Namespace) -> int:
    """`orc cache info`: the folder, its entries and their size; `orc cache clean`: remove them,
    orc's own only (its markers), saying what it left."""
    root = cache_root()
    if root.exists() and not root.is_dir():  # said, not "0 entries" (a build would refuse it too)
        raise CacheError(f"the build cache '{root}' is not a directory (ORC_CACHE_DIR)")
    entries, locks, other = sorted_root(root) if root.is_dir() else ([], [], [])
    if args.action == "info":
        total = sum(_size(e) for e in entries)
        print(f"orc: build cache {root}: {len(entries)} entries, {total / 1e6:.1f} MB")
        return 0
    for e in entries:
        shutil.rmtree(e, ignore_errors=True)
    for lock in locks:
        with contextlib.suppress(OSError):
            lock.unlink()
    print(terminal.field(f"orc: removed {len(entries)} entries from {root}"), file=sys.stderr)
    if other:
        names = ", ".join(repr(p.name) for p in other[:10]) + (f" and {len(other) - 10} more" if len(other) > 10 else "")
        print(terminal.field(f"orc: left {len(other)} that orc did not mark as its own: {names}"), file=sys.stderr)
    return 0
