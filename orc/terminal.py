"""The terminal sink: text from a spec (paths, names, source lines) printed by orc.

`field` makes one line of a message: every character that is not printable (line breaks, tabs,
escape codes, C1 controls, bidi overrides) becomes `\\xNN` (`\\uNNNN`), so a file name can
neither colour the terminal nor forge a `file:line:col: error:` line. `guard` wraps orc's
output streams (installed by orc.cli.main) so that no escape code reaches the terminal even
from a message built without `field`: control characters other than line breaks and tabs are
escaped there too.
"""
from __future__ import annotations

import sys
from typing import Any, TextIO


def _escape(c: str) -> str:
    o = ord(c)
    return f"\\x{o:02x}" if o < 0x100 else f"\\u{o:04x}" if o < 0x10000 else f"\\U{o:08x}"


def field(text: str) -> str:
    """One line of text for the terminal: no control character, no backslash ambiguity."""
    if text.isprintable() and "\\" not in text:
        return text
    return "".join(c if c.isprintable() and c != "\\" else _escape(c) for c in text)


_KEEP = {"\n", "\t"}


def _stream_text(text: str) -> str:
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() or c in _KEEP else _escape(c) for c in text)


class _Guarded:
    """A text stream whose writes lose their control characters (line breaks and tabs kept)."""

    def __init__(self, inner: TextIO) -> None:
        self._inner = inner

    def write(self, text: str) -> int:
        self._inner.write(_stream_text(text))
        return len(text)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


def guard() -> None:
    """Wrap sys.stdout and sys.stderr (once)."""
    for name in ("stdout", "stderr"):
        stream = getattr(sys, name)
        if stream is not None and not isinstance(stream, _Guarded):
            setattr(sys, name, _Guarded(stream))


def error(message: str) -> int:
    """Print `orc: error: MESSAGE` (one line, escaped) on stderr; returns the exit status 1."""
    print(f"orc: error: {field(message)}", file=sys.stderr)
    return 1
