"""A build cache entry that verifies itself (issue 10, item 4).

An entry `<cache>/<key>/` holds the generated sources, the `task` binary and `manifest.json`:
the key, the sha256 and size of the binary and the sha256 of the sources as built. Before an
entry is reused, its manifest must name its own key (an entry copied or moved under another
key is refused) and the binary must have the recorded size and checksum (a truncated, empty or
swapped binary is refused). A refused entry is reported once (`orc: warning: ...`), moved
aside and rebuilt.
"""
from __future__ import annotations

import contextlib
import json
import os
import shutil
from pathlib import Path

from ..codegen.render import content_hash
from .commit import sha256_file

MANIFEST = "manifest.json"


def write_manifest(entry: Path, key: str, files: dict[str, str]) -> None:
    binary = entry / "task"
    data = {"key": key, "binary_sha256": sha256_file(binary), "binary_bytes": binary.stat().st_size,
            "sources_sha256": content_hash(files)}
    (entry / MANIFEST).write_text(json.dumps(data, indent=1) + "\n")


def problem(entry: Path, key: str) -> str | None:
    """Why the entry cannot be reused (None: it can; 'missing': there is none)."""
    binary = entry / "task"
    if not entry.exists():
        return "missing"
    try:
        data = json.loads((entry / MANIFEST).read_text())
        if not isinstance(data, dict):
            return "its manifest is not an object"
        if data.get("key") != key:
            return f"its manifest names another key ({str(data.get('key'))[:20]})"
        if not binary.is_file():
            return "it has no binary"
        size = binary.stat().st_size
        if size != data.get("binary_bytes"):
            return f"its binary has {size} bytes, {data.get('binary_bytes')} were built"
        if sha256_file(binary) != data.get("binary_sha256"):
            return "its binary's checksum differs from the one built"
    except FileNotFoundError:
        return "it has no manifest"
    except (OSError, ValueError) as err:
        return f"it cannot be read ({type(err).__name__})"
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
