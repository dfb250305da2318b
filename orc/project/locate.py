"""Where a key of a TOML file is written: tomllib gives values without positions, so a
validation error finds its line and column in the text (table headers, then `key =` lines and
inline tables). A key it cannot find points at its table's header, else at line 1."""
from __future__ import annotations

import re

from ..source import Span

_HEADER = re.compile(r"^\s*\[\[?\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
_PART = re.compile(r'"((?:[^"\\]|\\.)*)"|\'([^\']*)\'|([A-Za-z0-9_-]+)')


def _parts(dotted: str) -> tuple[str, ...]:
    """`run."a b".tolerance` -> ('run', 'a b', 'tolerance')."""
    return tuple(m.group(1) or m.group(2) or m.group(3) or "" for m in _PART.finditer(dotted))


def _key_at(line: str, key: str, start: int = 0) -> int | None:
    """The 0-based column of `key` written as a key (`key =`, `"key" =`, `key.x =`) in `line`."""
    for form in (re.escape(key), re.escape(f'"{key}"'), re.escape(f"'{key}'")):
        m = re.compile(rf"(^|[\s{{,])({form})\s*[=.]").search(line, start)
        if m:
            return m.start(2)
    return None


def locate(path: str, text: str, keys: tuple[str, ...]) -> Span:
    """The span of the innermost of `keys` (a path of table and key names) found in `text`."""
    lines = text.split("\n")
    best = (0, 1, 1, 1)  # (components matched, line, col, length)
    table: tuple[str, ...] = ()
    for n, line in enumerate(lines, start=1):
        header = _HEADER.match(line)
        if header and not line.lstrip().startswith("#"):
            table = _parts(header.group(1))
            if keys[:len(table)] == table and len(table) > best[0]:
                best = (len(table), n, line.index("[") + 1, len(line.rstrip()))
            continue
        if keys[:len(table)] != table:
            continue
        depth, col = len(table), 0
        while depth < len(keys):
            found = _key_at(line, keys[depth], col)
            if found is None:
                break
            depth, col = depth + 1, found + 1
        if depth > best[0]:
            best = (depth, n, col, len(keys[depth - 1]))
    _, line_no, col, length = best
    return Span(path, line_no, col, line_no, col + max(1, length))
