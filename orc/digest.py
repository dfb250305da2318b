"""The content hash of a set of generated files: the key of the build cache (orc/sim/build.py).

Kept apart from the code generator (orc/codegen/render.py re-exports it) so that a cached
`orc run` can key its build without importing jinja2, the class units or numpy
(docs/performance.md, the front end's budget).
"""
from __future__ import annotations

import hashlib


def content_hash(files: dict[str, str], extra: str = "") -> str:
    h = hashlib.sha256()
    for name, text in sorted(files.items()):
        h.update(name.encode() + b"\0" + text.encode() + b"\0")
    h.update(extra.encode())
    return h.hexdigest()[:20]
