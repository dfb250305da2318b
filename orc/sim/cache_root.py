"""Where the user's build cache lives (no imports: the front end reads its grammar tables from
there before anything heavy is loaded)."""
from __future__ import annotations

import os
from pathlib import Path


class CacheError(Exception):
    """The cache folder itself is unusable (a file, not writable): a user error of the
    environment, `orc: error: ...` exit 1 (orc.cli.main), never a build failure."""


def cache_root() -> Path:
    """`$ORC_CACHE_DIR`, else `$XDG_CACHE_HOME/orc`, else `~/.cache/orc` (docs/simulation.md)."""
    if os.environ.get("ORC_CACHE_DIR"):
        return Path(os.environ["ORC_CACHE_DIR"])
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return base / "orc"
