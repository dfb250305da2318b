"""The LSP's base protocol, read without trusting it: header blocks (`Content-Length: N`, then
a blank line), then N bytes of JSON. Sans-IO: `feed` takes the bytes as they come, `stall` says
that none came for a while; both return the frames found.

pygls's reader believes every Content-Length: a wrong one swallows the next messages or waits
for bytes that never come (the server goes deaf), and 10^12 is allocated. Here a body is at
most `max_body` bytes, and a misframed message is found again by the next header: the text
`Content-Length: 12` followed by a line break cannot occur inside a JSON body (a JSON string
holds no raw line break, and outside strings the words are not JSON), so it marks where the
next message begins whatever the previous Content-Length said.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from typing import Any

MAX_BODY = 64 * 1024 * 1024  # bytes; the largest buffer orc checks is 4 MiB (orc/syntax/loader.py)
MAX_HEADER = 8 * 1024  # bytes of one header block
_MARKER = re.compile(rb"Content-Length[ \t]*:[ \t]*\d+[ \t]*\r?\n", re.I)
_HEADER = re.compile(rb"([!-9;-~]+)[ \t]*:[ \t]*(.*?)[ \t]*")  # a token, a colon, a value
_KEEP = 64  # bytes kept when discarding: a marker split between two reads is still found
NOT_JSON = object()  # a frame's value when its body is not one JSON text


@dataclass
class Frame:
    """A message's parsed body (`NOT_JSON` if it is not JSON; None: nothing but a note, such
    as skipped bytes) and, when its framing was wrong, why."""
    value: Any
    defect: str | None = None


def parse_json(body: bytes) -> Any:
    """One JSON text in UTF-8, or NOT_JSON (NaN and Infinity are not JSON; nesting past
    Python's recursion limit, 5,000-digit integers and bad UTF-8 are refused, not raised)."""
    try:
        return json.loads(body.decode("utf-8"), parse_constant=_no_constant)
    except (ValueError, RecursionError):
        return NOT_JSON


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON")


class Framer:
    def __init__(self, max_body: int = MAX_BODY, max_header: int = MAX_HEADER) -> None:
        self.max_body, self.max_header = max_body, max_header
        self.buf = bytearray()
        self.in_body = False
        self.length: int | None = None  # the declared length, None when unusable
        self.defect: str | None = None  # what was wrong with the current header block
        self.scanned = 0  # how far the current body was searched for a marker
        self.discarding = False  # a body past max_body: dropped until the next header

    @property
    def pending(self) -> bool:
        """Bytes wait for more (a stall may then resolve them)."""
        return self.in_body or bool(self.buf.strip())

    def feed(self, data: bytes) -> list[Frame]:
        self.buf += data
        out: list[Frame] = []
        while self._headers(out) if not self.in_body else self._body(out):
            pass
        return out

    def stall(self) -> list[Frame]:
        """No byte came for a while: a complete JSON text already there is the message (its
        Content-Length was too large, or there was no header); else keep waiting."""
        out: list[Frame] = []
        if self.in_body and not self.discarding:
            value = parse_json(bytes(self.buf))
            if value is not NOT_JSON:
                have = len(self.buf)
                why = self.defect or f"Content-Length {self.length} but the message is {have} bytes"
                self._end_body(have, out, value, why)
        elif not self.in_body and self.buf.lstrip()[:1] in (b"{", b"["):
            self._start_body(None, "a message without a Content-Length header")
            return self.stall()
        return out

    def eof(self) -> list[Frame]:
        out = self.stall()
        if self.buf.strip() or self.in_body:
            out.append(Frame(None, f"the input ended inside a message ({len(self.buf)} bytes dropped)"))
        self.buf.clear()
        self.in_body = False
        return out

    # -- header blocks --------------------------------------------------------------------
    def _headers(self, out: list[Frame]) -> bool:
        """Parse one header block if it is all here; True when something was consumed."""
        lead = len(self.buf) - len(self.buf.lstrip(b"\r\n"))
        if lead:  # blank lines between messages (a body followed by a line break)
            del self.buf[:lead]
        headers: dict[bytes, list[bytes]] = {}
        bad: list[str] = []
        pos = 0
        while True:
            end = self.buf.find(b"\n", pos, self.max_header + 1)
            if end < 0:
                return self._overflow(out)
            line = bytes(self.buf[pos:end]).rstrip(b"\r")
            if not line:
                pos = end + 1
                break
            if line.lstrip().startswith((b"{", b"[")):  # a body with no blank line before it
                bad.append("no blank line between the headers and the body")
                break
            junk = self._junk_before_marker(pos, end)
            if junk:
                out.append(Frame(None, f"skipped {junk} bytes before a header"))
                del self.buf[pos:pos + junk]
                return True
            m = _HEADER.fullmatch(line)
            if m:
                headers.setdefault(m.group(1).lower(), []).append(m.group(2))
            else:
                bad.append(f"a header line without a colon: {line[:60]!r}")
            pos = end + 1
        del self.buf[:pos]
        length, defect = self._length(headers, bad)
        self._start_body(length, defect)
        return True

    def _junk_before_marker(self, start: int, end: int) -> int:
        """Bytes before a `Content-Length:` inside a line (the tail of a misframed body)."""
        m = _MARKER.search(self.buf, start, end + 1)
        return m.start() - start if m and m.start() > start else 0

    def _overflow(self, out: list[Frame]) -> bool:
        """No line end yet: wait, unless the block is past its bound (then skip to a marker)."""
        if len(self.buf) <= self.max_header:
            return False
        m = _MARKER.search(self.buf, 1)
        drop = m.start() if m else len(self.buf) - _KEEP
        out.append(Frame(None, f"a header block longer than {self.max_header} bytes: skipped {drop} bytes"))
        del self.buf[:drop]
        return True

    def _length(self, headers: dict[bytes, list[bytes]], bad: list[str]) -> tuple[int | None, str | None]:
        values = set(headers.get(b"content-length", []))
        defect = bad[0] if bad else None
        if not values:
            return None, "no Content-Length header"
        if len(values) > 1:
            return None, "two different Content-Length headers"
        value = values.pop()
        shown = value[:30].decode("ascii", "replace")
        if not value.isdigit() or not value.isascii():
            return None, f"Content-Length {shown!r} is not a number of bytes"
        if len(value) > 12 or int(value) > self.max_body:
            return None, f"Content-Length {shown} is above the bound of {self.max_body} bytes"
        return int(value), defect

    # -- bodies ---------------------------------------------------------------------------
    def _start_body(self, length: int | None, defect: str | None) -> None:
        self.in_body, self.length, self.defect, self.scanned = True, length, defect, 0

    def _body(self, out: list[Frame]) -> bool:
        marker = self._next_marker()
        if self.length is not None and len(self.buf) >= self.length and (marker is None or marker >= self.length):
            value = parse_json(bytes(self.buf[:self.length]))
            if value is not NOT_JSON:
                self._end_body(self.length, out, value, self.defect)
                return True
            if marker is None:  # understated, or not JSON: the next header says which
                return self._bound(out)
        if marker is None:
            return self._bound(out)
        value = parse_json(bytes(self.buf[:marker]))
        declared = "no usable Content-Length" if self.length is None else f"Content-Length {self.length}"
        why = self.defect or f"{declared} but the message is {marker} bytes"
        self._end_body(marker, out, value, why if value is not NOT_JSON else self.defect or "the body is not JSON")
        return True

    def _next_marker(self) -> int | None:
        """Where the next header begins in the body's bytes; searched once per byte."""
        m = _MARKER.search(self.buf, max(self.scanned - _KEEP, 0))
        self.scanned = len(self.buf)
        return m.start() if m else None

    def _bound(self, out: list[Frame]) -> bool:
        """Waiting for a body: past the bound, its bytes are dropped until the next header."""
        if len(self.buf) <= self.max_body + self.max_header:
            return False
        if not self.discarding:
            out.append(Frame(NOT_JSON, self.defect or f"a body longer than {self.max_body} bytes"))
            self.discarding = True
        del self.buf[:len(self.buf) - _KEEP]
        self.scanned = 0
        return False

    def _end_body(self, size: int, out: list[Frame], value: Any, defect: str | None) -> None:
        if not self.discarding:
            out.append(Frame(value, defect))
        del self.buf[:size]
        self.in_body = self.discarding = False
        self.length = self.defect = None
