"""A C++ build shows its progress on a terminal (a pseudo-terminal here) and prints nothing when
its output is piped. The build is orc/sim/build.py's own, on a one-rule Makefile that takes
about a second, in a cache folder of the test's own (so it is never a cache hit)."""
from __future__ import annotations

import fcntl
import os
import pty
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LABEL = b"orc: building the simulator (C++)"
MAKEFILE = "task:\n\tsleep 1.5\n\tprintf 'built' > task\n"  # 1.5 s: several redraws (0.5 s each)
CHILD = ("import sys; from orc.sim.build import build; "
         f"path, cached = build({{'Makefile': {MAKEFILE!r}}}, progress=sys.argv[1] == 'on'); "
         "print('cached' if cached else 'built', path.read_text())")


def _env(cache: Path) -> dict[str, str]:
    return {**os.environ, "ORC_CACHE_DIR": str(cache), "TERM": "xterm",
            "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}


def _on_pty(cmd: list[str], env: dict[str, str], timeout_s: float = 60.0) -> tuple[int, bytes]:
    """Run `cmd` with a pseudo-terminal as its stdin, stdout and stderr; (status, all it wrote)."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))  # 24 x 80, as a terminal
    proc = subprocess.Popen(cmd, stdin=slave, stdout=slave, stderr=slave, env=env, cwd=ROOT)
    os.close(slave)
    out, deadline = b"", time.monotonic() + timeout_s
    try:
        while time.monotonic() < deadline:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # EIO: the child closed the terminal
                break
            if not chunk:
                break
            out += chunk
        return proc.wait(timeout=max(1.0, deadline - time.monotonic())), out
    finally:
        os.close(master)
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_a_build_on_a_terminal_shows_progress(tmp_path: Path) -> None:
    status, out = _on_pty([sys.executable, "-c", CHILD, "on"], _env(tmp_path / "cache"))
    assert status == 0, out
    assert LABEL in out
    assert out.count(b"\r") >= 2  # redrawn in place while make runs
    assert b"built built" in out


def test_a_piped_build_prints_nothing(tmp_path: Path) -> None:
    r = subprocess.run([sys.executable, "-c", CHILD, "on"], env=_env(tmp_path / "cache"), cwd=ROOT,
                       capture_output=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stderr == b""
    assert r.stdout == b"built built\n"


def test_progress_off_on_a_terminal_prints_nothing_but_the_result(tmp_path: Path) -> None:
    status, out = _on_pty([sys.executable, "-c", CHILD, "off"], _env(tmp_path / "cache"))
    assert status == 0, out
    assert LABEL not in out and out.strip() == b"built built"
