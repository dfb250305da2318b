"""Coverage-guided fuzz target (atheris, libFuzzer) over `orc lsp`'s input stream: the bytes
an editor writes to the server's stdin, read by orc/lsp/framing.py and answered by
orc/lsp/rpc.py and the handlers of orc/lsp/server.py (issue 30, item 18).

    python tests/fuzz/fuzz_lsp.py [libFuzzer options] CORPUS_DIR tests/fuzz/seeds_lsp

Each input is run twice in one process, with no subprocess and no check of a spec (the front
end has its own target, fuzz_frontend.py; here the index of one spec is made once and given to
every server): as it is, then with those of the bodies between its `Content-Length` headers
that are JSON framed again with their true lengths. A crash is an exception out of the framer, the session or a
handler (pygls turns a handler's into an internal error, -32603, or an error shown to the user:
both count), an output that is not LSP frames of JSON-RPC 2.0 objects, and, on the second run,
a request not answered exactly once. `run_one(data)` is the check itself, also used by
tests/test_fuzz_lsp.py to replay tests/fuzz/regressions_lsp/ without atheris.
"""
from __future__ import annotations

import asyncio
import atexit
import contextlib
import json
import os
import re
import shutil
import tempfile
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from fuzz_common import fuzz_main  # tests/fuzz/fuzz_common.py, beside this script

ROOT = Path(__file__).resolve().parents[2]
# The seeds name the spec's folder by a placeholder uri; the work copy of specs/ is made at a
# path whose uri has the same length, so that replacing one by the other keeps every
# Content-Length of a seed true.
SEED_ROOT = "file:///orc-fuzz-lsp-work".ljust(120, "-")
SEED_URI = SEED_ROOT + "/shoulder_2.rt"


def _work_folder() -> Path:
    base = Path(tempfile.mkdtemp(prefix="orc-fuzz-lsp-")).resolve()
    atexit.register(shutil.rmtree, base, True)
    pad = len(SEED_ROOT) - len((base / "w").as_uri())
    assert pad >= 0 and base.as_uri().isascii(), f"the temporary folder's path is too long: {base}"
    work = base / ("w" + "-" * pad)
    shutil.copytree(ROOT / "specs", work)
    assert len(work.as_uri()) == len(SEED_ROOT)
    return work


SPEC = _work_folder() / "shoulder_2.rt"
_HEADER = re.compile(rb"Content-Length: *\d+\r?\n(?:[!-~]+: *[^\r\n]*\r?\n)*\r?\n")
INTERNAL_ERROR = -32603


def _imports() -> None:
    global Framer, Session, make_server, analyse, parse_json, NOT_JSON
    from orc.lsp.analysis import analyse
    from orc.lsp.framing import NOT_JSON, Framer, parse_json
    from orc.lsp.rpc import Session
    from orc.lsp.server import make_server


class Harness:
    """One server, in this process: bytes in (`send`), the server's frames out (`messages`).
    Checks never run (`prepare` gives no work) unless `checks` is True; the scheduler's
    debounce and bookkeeping do."""

    def __init__(self, checks: bool = False, delay: float = 0.0) -> None:
        # one converter for every server of the process: cattrs generates its (un)structuring
        # code once per converter, which costs more than the rest of an input
        self.server = make_server(lambda: _CONVERTER)
        self.out = bytearray()
        self.server.protocol.set_writer(self)
        self.session = Session(self.server, self.server.checks.stop)
        self.framer = Framer()
        self.server.checks.delay = delay
        if not checks:
            self.server.checks.prepare = lambda uri: None

    def write(self, data: bytes) -> None:  # pygls's writer
        self.out += data

    def close(self) -> None:
        pass

    def send(self, data: bytes) -> None:
        self._frames(self.framer.feed(data))

    def end(self) -> None:
        """The input paused, then ended (framing.Framer.stall, then eof)."""
        self._frames(self.framer.stall())
        self._frames(self.framer.eof())

    def _frames(self, frames: list[Any]) -> None:
        for frame in frames:
            if self.session.exit_code is None:  # rpc._serve reads nothing after exit
                self.session.frame(frame)

    def request(self, msg_id: int, method: str, params: Any = None) -> None:
        self.send(frame({"jsonrpc": "2.0", "id": msg_id, "method": method, "params": params}))

    def notify(self, method: str, params: Any = None) -> None:
        self.send(frame({"jsonrpc": "2.0", "method": method, "params": params}))

    def messages(self) -> list[dict[str, Any]]:
        return read_frames(bytes(self.out))


def frame(value: Any) -> bytes:
    body = json.dumps(value).encode()
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def read_frames(out: bytes) -> list[dict[str, Any]]:
    """The server's output, read strictly: `Content-Length: N`, pygls's Content-Type, a blank
    line, N bytes of a JSON-RPC 2.0 object."""
    messages = []
    pos = 0
    while pos < len(out):
        m = re.compile(rb"Content-Length: (\d+)\r\nContent-Type: [^\r\n]+\r\n\r\n").match(out, pos)
        assert m, f"not a frame at byte {pos}: {out[pos:pos + 80]!r}"
        end = m.end() + int(m.group(1))
        assert end <= len(out), "a frame cut short"
        value = json.loads(out[m.end():end])
        assert isinstance(value, dict) and value.get("jsonrpc") == "2.0", value
        messages.append(value)
        pos = end
    return messages


def _faults(messages: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """An internal error answered, or pygls's "Error in server" shown to the user."""
    return [m for m in messages
            if (m.get("error") or {}).get("code") == INTERNAL_ERROR
            or (m.get("method") == "window/showMessage" and "Error in server" in str(m.get("params")))]


def _requests(bodies: list[bytes]) -> Counter[Any]:
    """The ids the server must answer, as rpc.Session reads an envelope: every JSON object with
    an integer or string id (a malformed one is answered with an error), but a response to the
    server and what comes after `exit`."""
    ids: Counter[Any] = Counter()
    for body in bodies:
        value = parse_json(body)
        if not isinstance(value, dict):
            continue
        msg_id = value.get("id")
        valid_id = isinstance(msg_id, (int, str)) and not isinstance(msg_id, bool)
        if "id" in value and not valid_id:
            continue
        rpc2 = value.get("jsonrpc") == "2.0"
        if rpc2 and value.get("method") == "exit":
            break
        response = "method" not in value and ("result" in value) != ("error" in value)
        if valid_id and not (rpc2 and response):
            ids[json.dumps(msg_id)] += 1
    return ids


async def _run(data: bytes) -> list[dict[str, Any]]:
    harness = Harness()
    harness.server.state.indexes[SPEC.as_uri()] = _INDEX
    harness.send(data)
    harness.end()
    for _ in range(5):  # pending callbacks: the scheduler's timer, orc/waitForChecks
        await asyncio.sleep(0)
    harness.server.checks.stop()
    messages = harness.messages()
    assert not _faults(messages), _faults(messages)
    return messages


@contextlib.contextmanager
def _in_work() -> Iterator[None]:
    """In the work copy, as a client's root makes it; back where it was after (initialize
    moves to the client's root)."""
    here = os.getcwd()
    os.chdir(SPEC.parent)
    try:
        yield
    finally:
        os.chdir(here)


def replay(data: bytes) -> list[dict[str, Any]]:
    """The server's messages for the stream `data` (the seeds' placeholder uri made the work
    copy's), checked for faults."""
    data = data.replace(SEED_URI.encode(), SPEC.as_uri().encode())
    data = data.replace(SEED_ROOT.encode(), SPEC.parent.as_uri().encode())
    with _in_work():
        return _LOOP.run_until_complete(_run(data))


def run_one(data: bytes) -> None:
    replay(data)
    # the JSON bodies only: a body that is not JSON may hold a header the server resumes at
    bodies = [b for b in _HEADER.split(data) if parse_json(b) is not NOT_JSON]
    messages = replay(b"".join(b"Content-Length: %d\r\n\r\n" % len(b) + b for b in bodies))
    answered = Counter(json.dumps(m["id"]) for m in messages if "method" not in m and m.get("id") is not None)
    expected = _requests(bodies)
    assert answered == expected, (dict(expected), dict(answered))


def _setup(quiet: bool) -> None:
    """The work copy as the current directory (as a client's root would make it), one loop for
    every input, the index of the spec the seeds open."""
    global _LOOP, _INDEX, _CONVERTER
    from pygls.protocol import default_converter

    from orc.lsp import rpc, server

    rpc.quiet_pygls()
    if quiet:  # a line per refused message would cost more than the message
        rpc.log = server.log = lambda message: None  # type: ignore[assignment]
    _LOOP = asyncio.new_event_loop()
    _CONVERTER = default_converter()
    with _in_work():
        _INDEX = analyse(SPEC.name, {}).index


def _uninstrumented() -> None:
    """The rest of orc first, not instrumented: the front end has its own target, and
    instrumenting its hundred modules costs more than the budget of `make test`."""
    import orc.classes
    import orc.diagnostics
    import orc.files
    import orc.pipeline
    import orc.project.settings  # noqa: F401


def main() -> None:
    fuzz_main(run_one, _imports, include=("orc.lsp", "pygls"), before=_uninstrumented,
              after=lambda: _setup(quiet=True))


if __name__ == "__main__":
    main()
else:
    _imports()
    _setup(quiet=False)
