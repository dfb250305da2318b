"""Where the build cache lives, and `orc cache info|clean`.

The cache is the user's, shared by every working folder: `$ORC_CACHE_DIR`, else
`$XDG_CACHE_HOME/orc`, else `~/.cache/orc` (docs/simulation.md, "Build cache").
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import sys
from pathlib import Path


def cache_root() -> Path:
    if os.environ.get("ORC_CACHE_DIR"):
        return Path(os.environ["ORC_CACHE_DIR"])
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return base / "orc"


_ENTRY = re.compile(r"[0-9a-f]{8,64}(\.tmp-[0-9]+)?")  # <key> and <key>.tmp-<pid> (orc/sim/build.py)


def _entries(root: Path) -> list[Path]:
    """The cache's own entries: nothing else in the folder is counted or removed."""
    if not root.is_dir():
        return []
    return sorted(p for p in root.iterdir() if p.is_dir() and _ENTRY.fullmatch(p.name))


def _size(p: Path) -> int:
    return sum(f.stat().st_size for f in p.rglob("*") if f.is_file() and not f.is_symlink())


def cmd_cache(args: argparse.Namespace) -> int:
    """`orc cache info`: the folder, its entries and their size; `orc cache clean`: remove them."""
    root = cache_root()
    entries = _entries(root)
    if args.action == "info":
        total = sum(_size(e) for e in entries)
        print(f"orc: build cache {root}: {len(entries)} entries, {total / 1e6:.1f} MB")
        return 0
    for e in entries:
        shutil.rmtree(e, ignore_errors=True)
    print(f"orc: removed {len(entries)} entries from {root}", file=sys.stderr)
    return 0
