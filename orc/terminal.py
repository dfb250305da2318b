"""The terminal sink: text from a spec (paths, names, source lines) printed by orc.

`field` makes one line of a message: every character that is not printable (line breaks, tabs,
escape codes, C1 controls, bidi overrides) becomes `\\xNN` (`\\uNNNN`), so a file name can
neither colour the terminal nor forge a `file:line:col: error:` line. `guard` wraps orc's
output streams (installed by orc.cli.main) so that no escape code reaches the terminal even
from a message built without `field`: control characters other than line breaks and tabs are
escaped there too.

The guarded streams also outlive their reader: when it goes away (`orc ... | head -1`, a
closed pipe) a write or flush gets EPIPE; the stream is then pointed at /dev/null and the
command runs on, so that its exit status is that of what it did (a fault stays exit 8), never
a traceback or a 0 made up by the broken pipe. Any other failure to write (a full disk,
`> /dev/full`) is remembered: orc.cli.main reports it and fails the command (`lost_output`).
"""
from __future__ import annotations

import os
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


_LOST: dict[str, str] = {}  # stream name -> why its output could not be written (not EPIPE)


def _discard(inner: TextIO, name: str, err: OSError) -> None:
    """From now on `inner`'s bytes, those still buffered too, go to /dev/null."""
    if not isinstance(err, BrokenPipeError):  # the reader is there: the output is lost
        _LOST.setdefault(name, err.strerror or str(err))
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, inner.fileno())
        os.close(null)
    except (OSError, ValueError):  # no descriptor (a test's StringIO): nothing to point elsewhere
        pass


class _Guarded:
    """A text stream whose writes lose their control characters (line breaks and tabs kept),
    and that survives its reader going away (see the module's docstring)."""

    def __init__(self, inner: TextIO, name: str = "stdout") -> None:
        self._inner = inner
        self._name = name

    def write(self, text: str) -> int:
        try:
            self._inner.write(_stream_text(text))
        except OSError as err:
            _discard(self._inner, self._name, err)
        return len(text)

    def flush(self) -> None:
        try:
            self._inner.flush()
        except OSError as err:
            _discard(self._inner, self._name, err)
            try:  # the bytes still buffered now go to /dev/null
                self._inner.flush()
            except (OSError, ValueError):
                pass
        except ValueError:  # closed
            pass

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


def guard() -> None:
    """Wrap sys.stdout and sys.stderr (once)."""
    for name in ("stdout", "stderr"):
        stream = getattr(sys, name)
        if stream is not None and not isinstance(stream, _Guarded):
            setattr(sys, name, _Guarded(stream, name))


def open_standard_descriptors() -> None:
    """/dev/null on descriptors 0, 1 and 2 when they are closed (`orc ... >&-`): else the first
    file orc opens would take the number, and a child's output (the compiler's, the
    simulator's) would be written into it; and a stream on it where Python left None."""
    for fd, name in ((0, "stdin"), (1, "stdout"), (2, "stderr")):
        try:
            os.fstat(fd)
        except OSError:
            null = os.open(os.devnull, os.O_RDWR)
            if null != fd:  # the lowest free number: fd itself, as the lower ones are open
                os.dup2(null, fd)
                os.close(null)
        if getattr(sys, name) is None:  # Python found it closed at start: every write() would raise
            setattr(sys, name, os.fdopen(fd, "r" if fd == 0 else "w", encoding="utf-8", closefd=False))


def finish_output() -> str | None:
    """Flush stdout and stderr; why the output could not be written (not EPIPE: a reader that
    left is no failure of the command), or None."""
    for name in ("stdout", "stderr"):
        stream = getattr(sys, name)
        if stream is not None:
            try:
                stream.flush()
            except (OSError, ValueError):  # an unguarded stream (a test's own)
                pass
    names = {"stdout": "standard output", "stderr": "standard error"}
    return next((f"cannot write the {names[n]}: {why}" for n, why in _LOST.items()), None)


def error(message: str) -> int:
    """Print `orc: error: MESSAGE` (one line, escaped) on stderr; returns the exit status 1."""
    print(f"orc: error: {field(message)}", file=sys.stderr)
    return 1
