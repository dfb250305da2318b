"""Writing a picture or a page: to a temporary of orc's beside it, renamed when whole."""
from __future__ import annotations

from pathlib import Path

from ..files import replace_file


def write_atomic(path: Path, data: bytes) -> Path:
    """An existing file is replaced only by a complete new one, and only when orc wrote it (the
    folder's manifest, orc/files.py: a user's `joints.png` there is refused, UnsafePath);
    nothing is left on failure."""
    return replace_file(path, data)
