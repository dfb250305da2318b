"""Writing generated files: only when their content changed, and never half-written."""
from __future__ import annotations

import os
from pathlib import Path


def write_if_changed(path: Path, text: str) -> bool:
    """Write `text` to `path` unless it already holds it; True when written.

    Unchanged files keep their mtimes, so `make` in a generated folder rebuilds nothing. The
    text goes to a temporary file renamed over the target: a reader (or an interrupted run)
    sees the old content or the new one, never a mix.
    """
    if path.is_file() and path.read_text() == text:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)
    return True


def write_tree(files: dict[str, str], out: Path, prune: bool = False) -> list[str]:
    """Writes the files (relative path -> text) under `out`; returns the names written.

    prune: also delete the files under `out` that are not in `files`.
    """
    changed = [name for name, text in files.items() if write_if_changed(out / name, text)]
    if prune and out.exists():
        for p in sorted(out.rglob("*")):
            if p.is_file() and p.relative_to(out).as_posix() not in files:
                p.unlink()
    return changed
