"""The key of a front-end entry: everything a command's result depends on that is not a file the
computation reads (those are recorded and checked again, orc/result_cache/record.py).

- orc itself: its version and the sha256 of every file of the package, the grammar and the
  templates (a checkout keeps the last two beside the package: orc/resources.py);
- the Python that runs it and the packages installed beside orc (lark, jinja2, numpy: their
  `*.dist-info` folder names carry the versions);
- the current folder (names in diagnostics and the project root are relative to it), the
  environment variables orc reads (`ORC_*`), the command and its options;
- the bytes of the files named on the command line.
"""
from __future__ import annotations

import hashlib
import json
import os
import sys
from collections.abc import Sequence
from typing import Any

from .. import resources
from ..release import __version__

FORMAT = "orc-front 1"
SKIPPED_DIRS = ("__pycache__",)
NOT_KEYED_ENV = ("ORC_FRONT_CACHE",)  # on/off, not an input


def orc_folders() -> tuple[str, ...]:
    """orc's own code and data: hashed whole into the key, not recorded file by file."""
    package = os.path.dirname(os.path.abspath(resources.__file__))
    return tuple(dict.fromkeys([package, str(resources.GRAMMAR), str(resources.TEMPLATES)]))


def _tree_files(top: str) -> list[tuple[str, os.stat_result]]:
    """Every file under `top` (sorted relative paths) with its stat, bytecode and temporaries aside."""
    out = []
    for folder, dirs, names in os.walk(top):
        dirs[:] = sorted(d for d in dirs if d not in SKIPPED_DIRS)
        for name in sorted(names):
            if not name.endswith((".pyc", ".pyo")) and ".tmp-" not in name:
                path = os.path.join(folder, name)
                out.append((path, os.stat(path)))
    return out


def _content_digest(files: list[tuple[str, os.stat_result]]) -> str:
    h = hashlib.sha256(__version__.encode())
    for path, _ in files:
        with open(path, "rb") as f:
            h.update(path.encode() + b"\0" + hashlib.file_digest(f, "sha256").digest())
    return h.hexdigest()


def orc_digest() -> str:
    """sha256 of orc's sources and data (about 250 files). Reading them all costs more than the
    rest of a cached command, so the digest is kept in the cache under a signature of every
    file's path, size, modification time (ns) and inode: a file edited since, even to the same
    size, has another mtime and the files are read and hashed again."""
    files = [f for top in orc_folders() for f in _tree_files(top)]
    sig = hashlib.sha256(repr([(p, s.st_size, s.st_mtime_ns, s.st_ino) for p, s in files]).encode()).hexdigest()
    memo = _memo_folder() / f"orc-{sig}.txt"
    try:
        known = memo.read_text()
        if len(known) == 64 and all(c in "0123456789abcdef" for c in known):
            return known
    except OSError:
        pass
    digest = _content_digest(files)
    from ..memo_store import write_atomic

    write_atomic(memo, digest)
    return digest


def _memo_folder() -> Any:
    from ..cache_root import cache_root

    return cache_root() / "front" / "orc"


def installed() -> list[str]:
    """The Python and the distributions on sys.path (folder names hold their versions)."""
    found = [sys.version, sys.prefix]
    for entry in dict.fromkeys(sys.path):  # a folder on the path twice is one input
        try:
            names = os.listdir(entry or ".")
        except OSError:
            continue
        found += sorted(n for n in names if n.endswith((".dist-info", ".egg-info", ".pth")))
    return found


def environment() -> list[tuple[str, str]]:
    return sorted((k, v) for k, v in os.environ.items() if k.startswith("ORC_") and k not in NOT_KEYED_ENV)


def top_digests(tops: Sequence[str]) -> list[str | None]:
    from .record import file_digest

    return [file_digest(t) for t in tops]


def context_digest() -> str:
    """orc and the Python it runs in: what every result of orc's code depends on (the memo of
    the checker's numeric kernels is named under it, orc/memo.py)."""
    blob = json.dumps([FORMAT, __version__, orc_digest(), installed()], sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


def front_key(command: str, options: dict[str, Any], tops: Sequence[str], context: str | None = None) -> str:
    """The entry's name: sha256 of everything above (`context`: context_digest(), if known)."""
    blob = json.dumps([FORMAT, context or context_digest(), os.getcwd(), environment(),
                       command, options, list(tops), top_digests(tops)], sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()
