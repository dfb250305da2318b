"""Blocks of a document produced by the test run (docs/reliability.md's tables and measurements).

A block sits between `<!-- NAME: SOURCE -->` and `<!-- end of NAME -->`; the test that makes it
calls `check_block` with what its own runs gave. On every run the document must hold exactly
that (the test fails when it differs); `ORC_WRITE_DOCS=1` rewrites the block instead, to be
reviewed with git diff.

What depends on the machine (inputs tried in a fuzzing budget, wall time, a memory high-water
mark) cannot be compared exactly: the block names it `{key}` and the test passes `measured`
(key -> text). Under ORC_WRITE_DOCS=1 the measurement is written; on a normal run the rest of
the block must match exactly and the test checks the current measurement against the bound
the block states (and `recorded`, returned here, against it too: the page never claims a number
the bound contradicts).
"""
from __future__ import annotations

import fcntl
import os
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RELIABILITY = ROOT / "docs" / "reliability.md"


def writing() -> bool:
    return os.environ.get("ORC_WRITE_DOCS") == "1"


def _markers(name: str, source: str) -> tuple[str, str]:
    return f"<!-- {name}: {source} -->", f"<!-- end of {name} -->"


def _block(text: str, begin: str, end: str) -> str | None:
    head, found, rest = text.partition(begin)
    body, closed, _ = rest.partition(end)
    return body.strip("\n") if found and closed else None


def _rewrite(doc: Path, begin: str, end: str, body: str) -> None:
    """Replace the block in place under an exclusive lock: under pytest-xdist several workers
    rewrite blocks of one document at once."""
    with open(doc, "r+", encoding="utf-8") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        text = f.read()
        head, found, rest = text.partition(begin)
        _, closed, tail = rest.partition(end)
        assert found and closed, f"{doc.name} lacks the markers {begin} ... {end}"
        f.seek(0)
        f.write(f"{head}{begin}\n{body}\n{end}{tail}")
        f.truncate()


def check_block(name: str, source: str, body: str, measured: dict[str, str] | None = None,
                doc: Path = RELIABILITY) -> dict[str, str]:
    """Check (or, under ORC_WRITE_DOCS=1, write) block `name` of `doc`: `body` with each
    `{key}` of `measured` standing for a machine-dependent value. Returns the values the
    document records for those keys."""
    measured = measured or {}
    begin, end = _markers(name, source)
    if writing():
        filled = body
        for key, value in measured.items():
            filled = filled.replace("{" + key + "}", value)
        _rewrite(doc, begin, end, filled)
    with open(doc, encoding="utf-8") as f:
        fcntl.flock(f, fcntl.LOCK_SH)  # not while another worker rewrites it
        found = _block(f.read(), begin, end)
    assert found is not None, f"{doc.name} lacks the markers {begin} ... {end}"
    pattern = re.escape(body)
    for key in measured:
        pattern = pattern.replace(re.escape("{" + key + "}"), f"(?P<{key}>.+?)", 1)
    match = re.fullmatch(pattern, found, re.S)
    assert match is not None, (f"{doc.name}'s block '{name}' differs from what {source} gives "
                               f"(ORC_WRITE_DOCS=1 rewrites it: review with git diff)\n--- expected\n{body}")
    return {key: match.group(key) for key in measured}
