"""`orc lsp` as a good citizen (issue 30, item 18): every request answered, a result or the
JSON-RPC error the LSP names; a misframed message answered and the next one heard; a bounded
Content-Length; shutdown and exit as the protocol says; checks debounced and cancelled, the
latest text winning; memory bounded over 10,000 edits.

The process itself is driven over its stdio where the process matters (exit codes, framing
on a real pipe, a stall); the rest runs the same server in this process
(tests/fuzz/fuzz_lsp.py's Harness), where a check can be held in the middle."""
from __future__ import annotations

import asyncio
import gc
import json
import os
import queue
import re
import shutil
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import psutil  # imported here: its import inside the measurement would count as growth
import pytest
from doc_blocks import check_block

from orc.lsp import server as lsp_server
from orc.lsp.framing import MAX_BODY

sys.path.insert(0, str(Path(__file__).resolve().parent / "fuzz"))
import fuzz_lsp as fuzz_target  # noqa: E402
from fuzz_lsp import Harness, frame  # noqa: E402

sys.path.pop(0)

ROOT = Path(__file__).resolve().parent.parent
SPEC = "shoulder_2.rt"
INVALID_REQUEST, INVALID_PARAMS, METHOD_NOT_FOUND, PARSE_ERROR = -32600, -32602, -32601, -32700
NOT_INITIALIZED = -32002
EDITS = 10_000
BLOCKS_BOUND = 2000  # memory blocks the server may gain between 1,000 and 10,000 edits
RSS_BOUND = 8 * 2**20  # bytes of RSS, likewise (freed memory is not always given back)


def _project(where: Path) -> Path:
    for sub in ("common", "robots"):
        shutil.copytree(ROOT / "specs" / sub, where / sub)
    shutil.copy(ROOT / "specs" / SPEC, where / SPEC)
    return where


def _hover(msg_id: Any, uri: str = "file:///nowhere/x.rt", line: int = 0) -> dict[str, Any]:
    return {"jsonrpc": "2.0", "id": msg_id, "method": "textDocument/hover",
            "params": {"textDocument": {"uri": uri}, "position": {"line": line, "character": 0}}}


def _initialize(root: Path) -> dict[str, Any]:
    return {"jsonrpc": "2.0", "id": 1, "method": "initialize",
            "params": {"processId": None, "rootUri": root.as_uri(), "capabilities": {}}}


# -- the process, over its stdio ----------------------------------------------------------
class Stdio:
    """`orc lsp` in a subprocess; its output read strictly, frame by frame, on a thread."""

    def __init__(self, cwd: Path) -> None:
        env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
        self.proc = subprocess.Popen([sys.executable, "-m", "orc", "lsp"], cwd=cwd, env=env,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.messages: queue.Queue[dict[str, Any] | None] = queue.Queue()
        self.stderr: list[bytes] = []
        threading.Thread(target=self._read, daemon=True).start()
        threading.Thread(target=lambda: self.stderr.extend(self.proc.stderr or []), daemon=True).start()

    def _read(self) -> None:
        out = self.proc.stdout
        assert out is not None
        while header := out.readline():
            length = re.fullmatch(rb"Content-Length: (\d+)\r\n", header)
            assert length, header
            while out.readline() != b"\r\n":
                pass
            self.messages.put(json.loads(out.read(int(length.group(1)))))
        self.messages.put(None)

    def send(self, data: bytes) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write(data)
        self.proc.stdin.flush()

    def answer(self, msg_id: Any, timeout: float = 10) -> dict[str, Any]:
        """The response to `msg_id` (notifications and other answers before it are skipped)."""
        end = time.monotonic() + timeout
        while (left := end - time.monotonic()) > 0:
            try:
                message = self.messages.get(timeout=left)
            except queue.Empty:
                break
            assert message is not None, f"the server ended before answering {msg_id}: {self.log()}"
            if "method" not in message and message.get("id") == msg_id:
                return message
        raise AssertionError(f"no answer to {msg_id} in {timeout} s: {self.log()}")

    def answers_until(self, msg_id: Any) -> dict[Any, dict[str, Any]]:
        """Every response up to and with the one to `msg_id`, by id."""
        found: dict[Any, dict[str, Any]] = {}
        while True:
            message = self.messages.get(timeout=10)
            assert message is not None, self.log()
            if "method" not in message:
                found[message.get("id")] = message
                if message.get("id") == msg_id:
                    return found

    def until(self, msg_id: Any, timeout: float = 60) -> list[tuple[float, dict[str, Any]]]:
        """(arrival time, message) of every message up to and with the answer to `msg_id`."""
        found = []
        end = time.monotonic() + timeout
        while True:
            message = self.messages.get(timeout=max(end - time.monotonic(), 0.01))
            assert message is not None, self.log()
            found.append((time.monotonic(), message))
            if "method" not in message and message.get("id") == msg_id:
                return found

    def exit_code(self, timeout: float = 10) -> int:
        return self.proc.wait(timeout)

    def log(self) -> str:
        return b"".join(self.stderr).decode(errors="replace")[-2000:]

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()


@pytest.fixture
def stdio(tmp_path: Path) -> Iterator[Stdio]:
    server = Stdio(_project(tmp_path))
    server.send(frame(_initialize(tmp_path)))
    assert "result" in server.answer(1)
    server.send(frame({"jsonrpc": "2.0", "method": "initialized", "params": {}}))
    yield server
    server.close()


@pytest.fixture(scope="module")
def shared(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Stdio]:
    """One process for every framing: the stream must resynchronise after each of them."""
    root = _project(tmp_path_factory.mktemp("lsp_framing"))
    server = Stdio(root)
    server.send(frame(_initialize(root)))
    assert "result" in server.answer(1)
    yield server
    server.close()


def _body(msg_id: int) -> bytes:
    return json.dumps(_hover(msg_id)).encode()


# Each of these, found by the probe of issue 30, left pygls's own reader (pygls/io_.py) deaf:
# the next messages unanswered (checked by hand against `LanguageServer.start_io`). The first
# three are read as the message meant; the others are answered InvalidRequest, naming what
# was wrong with the framing.
FRAMINGS: dict[str, tuple[Callable[[bytes], bytes], int | None]] = {
    "line feeds without carriage returns": (lambda b: b"Content-Length: %d\n\n" % len(b) + b, None),
    "a lower-case header without a space": (lambda b: b"content-length:%d\r\n\r\n" % len(b) + b, None),
    "a Content-Type before the length": (
        lambda b: b"Content-Type: application/vscode-jsonrpc; charset=utf-8\r\nContent-Length: %d\r\n\r\n" % len(b) + b,
        None),
    "a length 40 bytes too large": (lambda b: b"Content-Length: %d\r\n\r\n" % (len(b) + 40) + b, INVALID_REQUEST),
    "a length 10 bytes too small": (lambda b: b"Content-Length: %d\r\n\r\n" % (len(b) - 10) + b, INVALID_REQUEST),
    "no header at all": (lambda b: b, INVALID_REQUEST),
    "a length that is not a number": (lambda b: b"Content-Length: abc\r\n\r\n" + b, INVALID_REQUEST),
    "a negative length": (lambda b: b"Content-Length: -5\r\n\r\n" + b, INVALID_REQUEST),
    "a length of 0": (lambda b: b"Content-Length: 0\r\n\r\n" + b, INVALID_REQUEST),
    "two different lengths": (lambda b: b"Content-Length: 3\r\nContent-Length: %d\r\n\r\n" % len(b) + b,
                              INVALID_REQUEST),
    "no blank line after the header": (lambda b: b"Content-Length: %d\r\n" % len(b) + b, INVALID_REQUEST),
    "a line of junk before the header": (lambda b: b"junk\r\nContent-Length: %d\r\n\r\n" % len(b) + b,
                                         INVALID_REQUEST),
    "a length of 10^12": (lambda b: b"Content-Length: 1000000000000\r\n\r\n" + b, INVALID_REQUEST),
}


@pytest.mark.parametrize("name", FRAMINGS)
def test_a_misframed_message_is_answered_and_the_next_heard(shared: Stdio, name: str) -> None:
    msg_id = 100 + list(FRAMINGS).index(name)
    make, code = FRAMINGS[name]
    shared.send(make(_body(msg_id)))
    for k in range(3):  # the next messages, sent at once after it
        shared.send(frame(_hover(1000 * msg_id + k)))
    found = shared.answers_until(1000 * msg_id + 2)
    bad = found.get(msg_id)
    assert bad is not None, f"{name}: the misframed request was not answered: {found}"
    if code is None:
        assert bad.get("result", "missing") is None, bad  # a hover of a document not open
    else:
        assert bad["error"]["code"] == code and "framing" in bad["error"]["message"], bad
    assert all(found[1000 * msg_id + k].get("result", "missing") is None for k in range(3)), found
    assert shared.proc.poll() is None


def test_a_huge_content_length_is_refused_with_its_bound(shared: Stdio) -> None:
    shared.send(b"Content-Length: 1000000000000\r\n\r\n" + _body(7))
    bad = shared.answer(7)["error"]
    assert bad["code"] == INVALID_REQUEST and f"above the bound of {MAX_BODY} bytes" in bad["message"]
    shared.send(frame(_hover(8)))
    assert shared.answer(8)["result"] is None and shared.proc.poll() is None


def test_a_length_too_large_with_nothing_after_it_is_answered(shared: Stdio) -> None:
    """No next header to resynchronise at: after a pause (rpc.STALL_S) the bytes there are read."""
    shared.send(b"Content-Length: 5000\r\n\r\n" + _body(9))
    start = time.monotonic()
    assert shared.answer(9)["error"]["code"] == INVALID_REQUEST
    assert time.monotonic() - start < 5
    shared.send(frame(_hover(10)))
    assert shared.answer(10)["result"] is None


def test_exit_without_shutdown_exits_1(stdio: Stdio) -> None:
    stdio.send(frame({"jsonrpc": "2.0", "method": "exit"}))
    assert stdio.exit_code() == 1


def test_the_input_ending_without_shutdown_exits_1(stdio: Stdio) -> None:
    assert stdio.proc.stdin is not None
    stdio.proc.stdin.close()
    assert stdio.exit_code() == 1


def test_requests_after_shutdown_are_refused_then_exit_exits_0(stdio: Stdio) -> None:
    stdio.send(frame({"jsonrpc": "2.0", "id": 2, "method": "shutdown"}))
    assert stdio.answer(2) == {"jsonrpc": "2.0", "id": 2, "result": None}
    after = [_hover(3), {"jsonrpc": "2.0", "id": 4, "method": "initialize", "params": {"capabilities": {}}},
             {"jsonrpc": "2.0", "id": 5, "method": "shutdown"}, {"jsonrpc": "2.0", "id": 6, "method": "no/such"}]
    for request in after:
        stdio.send(frame(request))
    for msg_id in (3, 4, 5, 6):
        error = stdio.answer(msg_id)["error"]
        assert error["code"] == INVALID_REQUEST and "shut down" in error["message"]
    stdio.send(frame({"jsonrpc": "2.0", "method": "exit"}))
    assert stdio.exit_code() == 0


def test_exit_while_a_check_runs_does_not_wait_for_it(stdio: Stdio, tmp_path: Path) -> None:
    spec = tmp_path / SPEC
    stdio.send(frame({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {
        "uri": spec.as_uri(), "languageId": "orc", "version": 1, "text": spec.read_text()}}}))
    time.sleep(0.25)  # past the debounce: the check has begun
    stdio.send(frame({"jsonrpc": "2.0", "id": 2, "method": "shutdown"}))
    stdio.send(frame({"jsonrpc": "2.0", "method": "exit"}))
    start = time.monotonic()
    assert stdio.exit_code() == 0 and time.monotonic() - start < 5


def _slow_template(project: Path, observers: int) -> tuple[Path, str]:
    """The template with `observers` more observers: a check of seconds (issue 30, item 17)."""
    template = project / "common" / "se3_tracking.rt"
    text = template.read_text()
    extra = "".join(f"  observer S{i} : OBS_SING {{ in J: mat6; measure = det; emits a{i}, b{i}; }}\n"
                    f"  DIF.J -> S{i}.J : async/async;\n" for i in range(observers))
    at = text.index("  observer SING")
    return template, text[:at] + extra + text[at:]


def test_requests_are_answered_while_a_real_check_runs_and_its_stale_result_is_dropped(
        stdio: Stdio, tmp_path: Path) -> None:
    """In the process itself: a check of seconds runs (800 more observers: 2.6 s on the
    development machine; the test needs more than 0.5 s); hovers are answered before it ends,
    a newer text replaces it, and only the newer text's diagnostics are published."""
    template, slow = _slow_template(tmp_path, 800)
    uri = template.as_uri()
    stdio.send(frame({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {
        "uri": uri, "languageId": "orc", "version": 1, "text": slow}}}))
    time.sleep(0.3)  # past the debounce: the check of version 1 has begun
    sent = {}
    for msg_id in (2, 3, 4):
        sent[msg_id] = time.monotonic()
        stdio.send(frame(_hover(msg_id, uri, line=8)))
        time.sleep(0.05)
    stdio.send(frame({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
        "textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": template.read_text()}]}}))
    stdio.send(frame({"jsonrpc": "2.0", "id": 5, "method": "orc/waitForChecks"}))
    found = stdio.until(5)
    order = [m.get("id", m.get("method")) for _, m in found]
    published = [m["params"].get("version") for _, m in found
                 if m.get("method") == "textDocument/publishDiagnostics" and m["params"]["uri"] == uri]
    assert published == [2], (published, order)
    assert order.index(4) < order.index("textDocument/publishDiagnostics"), order
    latency = {m["id"]: at - sent[m["id"]] for at, m in found if m.get("id") in sent}
    assert max(latency.values()) < 1.0, latency
    assert re.search(r"check of .*se3_tracking.rt (\(version 1\) dropped|stopped)", stdio.log()), stdio.log()


# -- malformed requests, in this process -----------------------------------------------------
MALFORMED: list[tuple[str, bytes, Any, int]] = [  # what, body, the id answered, the error code
    ("no params", b'{"jsonrpc":"2.0","id":3,"method":"textDocument/hover"}', 3, INVALID_PARAMS),
    ("empty params", b'{"jsonrpc":"2.0","id":4,"method":"textDocument/hover","params":{}}', 4, INVALID_PARAMS),
    ("params a list", b'{"jsonrpc":"2.0","id":5,"method":"textDocument/hover","params":[1,2]}', 5, INVALID_PARAMS),
    ("a negative line", json.dumps(_hover(6, line=-1)).encode(), 6, INVALID_PARAMS),
    ("a line past 2^31", json.dumps(_hover(7, line=2**40)).encode(), 7, INVALID_PARAMS),
    ("completion without a position",
     b'{"jsonrpc":"2.0","id":8,"method":"textDocument/completion","params":{"textDocument":{"uri":"file:///x"}}}',
     8, INVALID_PARAMS),
    ("an unknown method", b'{"jsonrpc":"2.0","id":9,"method":"no/such"}', 9, METHOD_NOT_FOUND),
    ("an id that is a float", b'{"jsonrpc":"2.0","id":1.5,"method":"shutdown"}', None, INVALID_REQUEST),
    ("an id that is a boolean", b'{"jsonrpc":"2.0","id":true,"method":"shutdown"}', None, INVALID_REQUEST),
    ("an id that is null", b'{"jsonrpc":"2.0","id":null,"method":"shutdown"}', None, INVALID_REQUEST),
    ("JSON-RPC 1.0", b'{"jsonrpc":"1.0","id":10,"method":"shutdown"}', 10, INVALID_REQUEST),
    ("no jsonrpc member", b'{"id":11,"method":"shutdown"}', 11, INVALID_REQUEST),
    ("a method that is a number", b'{"jsonrpc":"2.0","id":12,"method":7}', 12, INVALID_REQUEST),
    ("a batch", b'[{"jsonrpc":"2.0","id":13,"method":"shutdown"}]', None, INVALID_REQUEST),
    ("an id and nothing else", b'{"jsonrpc":"2.0","id":14}', 14, INVALID_REQUEST),
    ("initialize twice", b'{"jsonrpc":"2.0","id":15,"method":"initialize","params":{"capabilities":{}}}',
     15, INVALID_REQUEST),
    ("not JSON", b'{"jsonrpc":"2.0","id":16,', None, PARSE_ERROR),
    ("NaN", b'{"jsonrpc":"2.0","id":17,"method":"textDocument/hover","params":NaN}', None, PARSE_ERROR),
    ("bad UTF-8", b'{"jsonrpc":"2.0","id":18,"method":"\xff"}', None, PARSE_ERROR),
    ("a notification sent with an id", b'{"jsonrpc":"2.0","id":19,"method":"$/cancelRequest","params":{"id":3}}',
     19, INVALID_REQUEST),
    ("a uri urllib cannot split", json.dumps(_hover(21, "file://[x/a.rt")).encode(), 21, INVALID_PARAMS),
    ("didSave sent with an id",
     b'{"jsonrpc":"2.0","id":20,"method":"textDocument/didSave","params":{"textDocument":{"uri":"file:///x"}}}',
     20, INVALID_REQUEST),
]


def _session(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, checks: bool = False,
             delay: float = 0.0) -> Harness:
    monkeypatch.chdir(tmp_path)  # initialize moves to the root: back after the test
    harness = Harness(checks=checks, delay=delay)
    harness.send(frame(_initialize(tmp_path)))
    harness.notify("initialized", {})
    return harness


def _answers(harness: Harness) -> list[dict[str, Any]]:
    return [m for m in harness.messages() if "method" not in m]


@pytest.mark.parametrize("what,body,msg_id,code", MALFORMED, ids=[m[0] for m in MALFORMED])
def test_a_malformed_request_gets_its_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                            what: str, body: bytes, msg_id: Any, code: int) -> None:
    async def run() -> list[dict[str, Any]]:
        harness = _session(tmp_path, monkeypatch)
        harness.send(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        harness.request(99, "textDocument/hover", _hover(0)["params"])  # heard after it
        return _answers(harness)
    answers = asyncio.run(run())
    assert [a["id"] for a in answers] == [1, msg_id, 99], answers
    assert answers[1]["error"]["code"] == code and answers[1]["error"]["message"], answers[1]
    assert answers[2]["result"] is None


def test_invalid_params_say_which_field(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    async def run() -> dict[str, Any]:
        harness = _session(tmp_path, monkeypatch)
        harness.request(2, "textDocument/hover", {"textDocument": {"uri": "file:///x"}})
        return _answers(harness)[-1]
    error = asyncio.run(run())["error"]
    assert error["code"] == INVALID_PARAMS and "$.params.position" in error["message"], error


def test_requests_before_initialize_get_server_not_initialized(tmp_path: Path,
                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    async def run() -> list[dict[str, Any]]:
        monkeypatch.chdir(tmp_path)
        harness = Harness()
        harness.request(2, "textDocument/hover", _hover(0)["params"])
        harness.notify("textDocument/didOpen", {"textDocument": {"uri": "file:///x.rt", "languageId": "orc",
                                                                 "version": 1, "text": ""}})
        harness.send(frame(_initialize(tmp_path)))
        return harness.messages()
    messages = asyncio.run(run())
    assert messages[0]["id"] == 2 and messages[0]["error"]["code"] == NOT_INITIALIZED
    assert [m.get("id") for m in messages] == [2, 1]  # the notification dropped, not answered


def test_a_change_of_a_document_not_open_is_not_an_error_of_the_server(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """pygls raised a KeyError and showed "Error in server" to the user."""
    async def run() -> list[dict[str, Any]]:
        harness = _session(tmp_path, monkeypatch)
        uri = (tmp_path / "x.rt").as_uri()
        harness.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": 2},
                                                  "contentChanges": [{"text": "x"}]})
        harness.notify("textDocument/didClose", {"textDocument": {"uri": uri}})
        harness.request(2, "textDocument/hover", _hover(0, uri)["params"])
        return harness.messages()
    messages = asyncio.run(run())
    assert [m.get("id") for m in messages] == [1, 2] and messages[1]["result"] is None, messages


PARAM_SHAPES: list[Any] = [  # what a careless client may send as any method's params
    None, {}, [], {"textDocument": {"uri": "file:///x.rt"}},
    {"textDocument": {"uri": "file:///x.rt", "version": 1},
     "contentChanges": [{"range": {"start": {"line": 9, "character": 9}, "end": {"line": 0, "character": 0}},
                         "text": "a"}]},
    {"event": {"added": [{"uri": "file:///a", "name": "a"}], "removed": [{"uri": "file:///z", "name": "z"}]}},
    {"value": "verbose"}, {"token": "x"}, {"command": "x", "arguments": [1]},
    {"notebookDocument": {"uri": "file:///n", "notebookType": "x", "version": 1, "cells": []},
     "cellTextDocuments": []},
    {"notebookDocument": {"uri": "file:///n", "version": 2},
     "change": {"cells": {"structure": {"array": {"start": 5, "deleteCount": 3}}}}},
    {"textDocument": {"uri": "file:///a%00b.rt", "languageId": "orc", "version": 1, "text": "x"}},
    {"textDocument": {"uri": "file://[x/a.rt", "languageId": "orc", "version": 1, "text": "x"},
     "position": {"line": 0, "character": 0}},
]


def test_every_method_with_every_shape_of_params_is_answered_once() -> None:
    """Each method the server knows (pygls's built-in ones too: a notebook change of a notebook
    not open raised a KeyError shown to the user), with each shape of params, as a request
    and as a notification, after initialize: the fuzz target's check (every request answered
    exactly once, no internal error, no "Error in server")."""
    protocol = Harness().server.protocol
    methods = sorted(set(protocol.fm.features) | set(protocol.fm.builtin_features) - {"exit"})
    assert {"textDocument/hover", "notebookDocument/didChange", "orc/waitForChecks"} <= set(methods)
    init = frame({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}})
    for method in methods:
        for params in PARAM_SHAPES:
            for msg_id in (7, None):
                message = {"jsonrpc": "2.0", "method": method, "params": params}
                if msg_id is not None:
                    message["id"] = msg_id
                fuzz_target.run_one(init + frame(message) + frame({"jsonrpc": "2.0", "id": 8, "method": "shutdown"}))


# -- checks: debounced, cancelled, the latest text wins ---------------------------------------
def _open(harness: Harness, path: Path, text: str) -> None:
    harness.notify("textDocument/didOpen", {"textDocument": {
        "uri": path.as_uri(), "languageId": "orc", "version": 1, "text": text}})


def _change(harness: Harness, path: Path, text: str, version: int) -> None:
    harness.notify("textDocument/didChange", {"textDocument": {"uri": path.as_uri(), "version": version},
                                              "contentChanges": [{"text": text}]})


def _published(harness: Harness, path: Path) -> list[tuple[int | None, int]]:
    """(version, number of diagnostics) of each publication for `path`, in order."""
    return [(m["params"].get("version"), len(m["params"]["diagnostics"])) for m in harness.messages()
            if m.get("method") == "textDocument/publishDiagnostics" and m["params"]["uri"] == path.as_uri()]


def _bad(text: str) -> str:
    assert "SING.det_s = 0.025;" in text
    return text.replace("SING.det_s = 0.025;", "SING.det_z = 0.025;")


async def _until(condition: Callable[[], bool], seconds: float = 20) -> None:
    end = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < end, "timed out"
        await asyncio.sleep(0.01)


def test_a_stale_check_is_cancelled_and_never_published(tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    """The check of version 1 is held in its middle; version 2 comes: the held check is told to
    stop, a hover is answered meanwhile (requests do not wait behind checks), version 1's
    diagnostics are never published, version 2's are."""
    spec = _project(tmp_path) / SPEC
    entered, release = threading.Event(), threading.Event()
    told_to_stop: list[bool] = []
    real = lsp_server.analyse

    def held(path: str, unsaved: Any, root: Any = None, cancelled: Callable[[], bool] = lambda: False) -> Any:
        if not entered.is_set():  # the first check: the one made stale
            entered.set()
            assert release.wait(20)
            told_to_stop.append(cancelled())
        return real(path, unsaved, root, cancelled)
    monkeypatch.setattr(lsp_server, "analyse", held)

    async def run() -> tuple[Harness, float]:
        harness = _session(tmp_path, monkeypatch, checks=True, delay=0.01)
        _open(harness, spec, _bad(spec.read_text()))
        await _until(entered.is_set)
        _change(harness, spec, spec.read_text(), 2)
        start = time.monotonic()
        harness.request(2, "textDocument/hover", _hover(0, spec.as_uri())["params"])
        answered = time.monotonic() - start
        assert _answers(harness)[-1]["id"] == 2  # answered while the check of version 1 is held
        release.set()
        await harness.server.checks.wait_idle()
        return harness, answered
    harness, answered = asyncio.run(run())
    assert told_to_stop == [True]
    assert _published(harness, spec) == [(2, 0)]  # version 1's error never shown
    assert answered < 1.0


def test_a_burst_of_edits_costs_one_check_of_the_last_text(tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    spec = _project(tmp_path) / SPEC
    checked: list[str] = []
    real = lsp_server.analyse

    def counted(path: str, unsaved: Any, *args: Any, **kwargs: Any) -> Any:
        checked.append(unsaved[os.path.realpath(path)])
        return real(path, unsaved, *args, **kwargs)
    monkeypatch.setattr(lsp_server, "analyse", counted)
    good, bad = spec.read_text(), _bad(spec.read_text())

    async def run() -> Harness:
        harness = _session(tmp_path, monkeypatch, checks=True, delay=0.2)
        _open(harness, spec, good)
        for version in range(2, 52):  # faster than the debounce: one burst
            _change(harness, spec, bad if version % 2 else good + f"\n// {version}\n", version)
        await harness.server.checks.wait_idle()
        return harness
    harness = asyncio.run(run())
    assert checked == [bad] and _published(harness, spec) == [(51, 1)]  # one error: det_z


# -- memory over 10,000 edits -----------------------------------------------------------------
def _rss() -> int:
    return int(psutil.Process().memory_info().rss)


def test_memory_is_bounded_over_ten_thousand_edits(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """10,000 whole-text changes of an open spec, a check after every 1,000 (each published):
    the memory blocks Python holds (sys.getallocatedblocks: cheap, unlike tracemalloc, which
    made this test take a minute) and the process's RSS, after the first 1,000 edits and after
    all. A leak of one object an edit (pygls kept the future of every notification) is 9,000
    blocks."""
    spec = _project(tmp_path) / SPEC
    good, bad = spec.read_text(), _bad(spec.read_text())

    async def run() -> list[tuple[int, int]]:
        harness = _session(tmp_path, monkeypatch, checks=True, delay=0.0)
        _open(harness, spec, good)
        await harness.server.checks.wait_idle()
        _change(harness, spec, bad, 2)  # both kinds of text checked once: the caches are warm
        await harness.server.checks.wait_idle()
        sizes = []
        for version in range(3, EDITS + 3):
            _change(harness, spec, (bad if version % 3 else good) + f"\n// edit {version}\n", version)
            if (version - 2) % 1000 == 0:
                await harness.server.checks.wait_idle()
                harness.out.clear()  # the test's copy of what was sent, not the server's
                gc.collect()
                sizes.append((sys.getallocatedblocks(), _rss()))
        assert harness.server.checks.checks_run >= 10
        return sizes
    sizes = asyncio.run(run())
    blocks, rss = sizes[-1][0] - sizes[0][0], sizes[-1][1] - sizes[0][1]
    assert len(sizes) == 10 and blocks < BLOCKS_BOUND and rss < RSS_BOUND, str(sizes)
    _check_memory_doc(blocks, rss, sizes[0][1])


def _check_memory_doc(blocks: int, rss: int, first_rss: int) -> None:
    body = (f"{EDITS:,} whole-text changes of an open `specs/{SPEC}` in one server, a check published "
            f"after every 1,000 (`tests/test_lsp_hardening.py`). On the machine that last wrote this "
            f"page, between the first 1,000 edits and the last: {{blocks}} memory blocks more held by "
            f"Python (`sys.getallocatedblocks`) and an RSS grown by {{rss}} (from {{first}}); every run "
            f"asserts fewer than {BLOCKS_BOUND:,} blocks (a leak of one object an edit is 9,000) and "
            f"less than {RSS_BOUND // 2**20} MiB.")
    recorded = check_block("lsp memory", "tests/test_lsp_hardening.py", body,
                           {"blocks": f"{blocks:,}", "rss": f"{rss // 1024:,} KiB", "first": f"{first_rss / 2**20:.0f} MiB"})
    assert int(recorded["blocks"].replace(",", "")) < BLOCKS_BOUND


def test_closed_documents_leave_nothing_behind(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """100 distinct documents opened, checked (each a syntax error, published) and closed:
    the server keeps no entry for any of them."""
    paths = [tmp_path / f"doc_{i}.rt" for i in range(100)]

    async def run() -> Harness:
        harness = _session(tmp_path, monkeypatch, checks=True, delay=0.0)
        for path in paths:
            _open(harness, path, "robot_task {")
        await harness.server.checks.wait_idle()
        assert all(_published(harness, path) for path in paths)
        for path in paths:
            harness.notify("textDocument/didClose", {"textDocument": {"uri": path.as_uri()}})
        await harness.server.checks.wait_idle()
        return harness
    harness = asyncio.run(run())
    state = harness.server.state
    assert (state.published, state.reads, state.indexes) == ({}, {}, {})
    assert harness.server.workspace.text_documents == {} and not harness.server.checks.due
    assert _published(harness, paths[0])[-1] == (None, 0)  # withdrawn on closing
