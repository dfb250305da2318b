"""Process hygiene and a verifying cache (issue 10, items 3 and 4): the simulator and make die
with orc, SIGINT/SIGTERM leave no temporary file, a summary always describes its trace, and a
damaged cache entry is reported once and rebuilt.

The children here are stand-ins (a Python script as the simulator, a tiny Makefile as the
generated code) so that each case runs in about a second."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from sim_runs import ROOT

from orc.cache_root import CacheError
from orc.files import TEMP_PREFIX
from orc.sim import build_cache
from orc.sim.build import build
from orc.sim.commit import trace_matches
from orc.sim.simulate import simulate
from orc.sim.toolchain import toolchain

PY = sys.executable
SLEEPER = f"""#!{PY}
import os, sys, time
args = sys.argv[1:]
trace = args[args.index("--trace") + 1]
with open(os.path.join(os.path.dirname(os.path.dirname(trace)), "sim.pid"), "w") as f:  # out/, beside orc's scratch folder
    f.write(str(os.getpid()))
with open(trace, "w") as f:
    f.write("t\\n")
    f.flush()
    time.sleep(60)
"""
FAKE_SIM_OK = f"""#!{PY}
import json, sys
a = sys.argv[1:]
open(a[a.index("--trace") + 1], "w").write("t\\n0\\n")
json.dump({{"spec": "x", "task": "T", "end_reason": "good_end", "t_end": 0.0}}, open(a[a.index("--summary") + 1], "w"))
"""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie is dead
        return f.read().split()[2] != "Z"


def _wait_for(path: Path, timeout: float = 20) -> None:
    end = time.monotonic() + timeout
    while not path.exists():
        assert time.monotonic() < end, f"{path} never appeared"
        time.sleep(0.05)


def _script(path: Path, text: str) -> Path:
    path.write_text(text)
    path.chmod(0o755)
    return path


def _orc_simulating(binary: Path, out: Path) -> subprocess.Popen:
    code = ("import sys; from pathlib import Path; from orc.cli import main; import orc.sim.simulate as r; "
            "import orc.cli.handlers as c; "
            f"c.HANDLERS['run'] = lambda a: r.simulate(Path({str(binary)!r}), Path({str(out)!r})) and 0; "
            "sys.exit(main(['run', 'x']))")
    # SIGINT at its default: a test run started in the background (`make test &`) inherits it
    # ignored, and Python then never raises KeyboardInterrupt
    return subprocess.Popen([PY, "-c", code], cwd=ROOT,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGKILL])
def test_the_simulator_dies_with_orc_and_leaves_no_temporary_file(tmp_path: Path, sig: int) -> None:
    out = tmp_path / "out"
    simulate(_script(tmp_path / "ok", FAKE_SIM_OK), out, quiet=True)  # a previous run: orc's trace.csv
    previous = (out / "trace.csv").read_text()
    orc = _orc_simulating(_script(tmp_path / "sim", SLEEPER), out)
    _wait_for(out / "sim.pid")
    sim = int((out / "sim.pid").read_text())
    orc.send_signal(sig)
    orc.wait(timeout=20)
    end = time.monotonic() + 10
    while _alive(sim) and time.monotonic() < end:
        time.sleep(0.05)
    assert not _alive(sim)
    assert (out / "trace.csv").read_text() == previous
    left = sorted(p.name for p in out.iterdir() if p.name.startswith(TEMP_PREFIX))
    if sig == signal.SIGKILL:  # nothing could clean up: the next run does
        assert left
        simulate(tmp_path / "ok", out, quiet=True)
        left = sorted(p.name for p in out.iterdir() if p.name.startswith(TEMP_PREFIX))
    assert left == []


def test_the_summary_names_its_trace(tmp_path: Path) -> None:
    s = simulate(_script(tmp_path / "ok", FAKE_SIM_OK), tmp_path / "out", quiet=True)
    assert s["trace_bytes"] == 4 and trace_matches(tmp_path / "out")
    (tmp_path / "out" / "trace.csv").write_text("t\n1\n")
    assert not trace_matches(tmp_path / "out")


def test_a_failed_summary_rename_leaves_no_stale_summary(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "out"
    simulate(_script(tmp_path / "ok", FAKE_SIM_OK), out, quiet=True)
    real = os.replace

    def fail_on_summary(src: str, dst: str) -> None:
        if str(dst).endswith("summary.json"):
            raise OSError(28, "No space left on device")
        real(src, dst)

    monkeypatch.setattr(os, "replace", fail_on_summary)
    with pytest.raises(OSError):
        simulate(tmp_path / "ok", out, quiet=True)
    assert not (out / "summary.json").exists()  # never an old summary beside the new trace


# ---------------------------------------------------------------- make
TINY = {"Makefile": "task: task.cpp\n\t$(CXX) task.cpp -o task\n", "task.cpp": "int main() { return 0; }\n"}


def test_an_interrupted_build_leaves_no_temporary_folder_and_no_make(tmp_path: Path) -> None:
    (tmp_path / "bin").mkdir()
    _script(tmp_path / "bin" / "make",
            f"#!{PY}\nimport os, time\nopen(os.environ['PIDFILE'], 'w').write(str(os.getpid()))\ntime.sleep(60)\n")
    cache_dir = tmp_path / "cache"
    env = {**os.environ, "PATH": f"{tmp_path / 'bin'}:{os.environ['PATH']}", "ORC_CACHE_DIR": str(cache_dir),
           "PIDFILE": str(tmp_path / "make.pid")}
    code = ("import signal; from orc.cli import arguments as cli; from orc.sim.build import build; "
            f"signal.signal(signal.SIGTERM, cli._exit_on_signal); build({TINY!r})")
    orc = subprocess.Popen([PY, "-c", code], cwd=ROOT, env=env)
    _wait_for(tmp_path / "make.pid")
    make = int((tmp_path / "make.pid").read_text())
    orc.send_signal(signal.SIGTERM)
    assert orc.wait(timeout=20) == 128 + signal.SIGTERM
    time.sleep(0.2)
    assert not _alive(make)
    # nothing but the entry's advisory lock file (orc/sim/build_cache.py entry_lock) and the mark of a
    # cache folder orc made: no scratch folder
    assert [p.name for p in cache_dir.iterdir() if not p.name.endswith(".lock")] == [build_cache.ROOT_MARK]


def test_a_damaged_cache_entry_is_reported_and_rebuilt(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("ORC_CACHE_DIR", str(tmp_path / "cache"))
    tc = toolchain()
    binary, cached = build(TINY, tc)
    assert not cached and build(TINY, tc) == (binary, True)
    good = binary.read_bytes()
    other = {**TINY, "task.cpp": "int main() { return 1; }\n"}
    other_binary, _ = build(other, tc)
    damages = {"truncated": lambda: binary.write_bytes(good[: len(good) // 2]),
               "empty": lambda: binary.write_bytes(b""),
               "swapped": lambda: binary.write_bytes(other_binary.read_bytes()),
               "no manifest": lambda: (binary.parent / build_cache.MANIFEST).unlink(),
               "moved": lambda: (binary.parent / build_cache.MANIFEST).write_text(
                   (other_binary.parent / build_cache.MANIFEST).read_text()),
               "not executable": lambda: binary.chmod(0o644)}  # issue 30, finding 10
    for what, damage in damages.items():
        damage()
        capsys.readouterr()
        again, cached = build(TINY, tc)
        err = capsys.readouterr().err
        assert not cached and again == binary and binary.read_bytes() == good, what
        assert err.count("orc: warning: cache entry") == 1 and "refused" in err, what
        assert build(TINY, tc) == (binary, True) and capsys.readouterr().err == "", what
    assert subprocess.run([str(binary)]).returncode == 0


def test_a_cache_path_that_is_a_file_is_an_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "cache").write_text("")
    monkeypatch.setenv("ORC_CACHE_DIR", str(tmp_path / "cache"))
    with pytest.raises(CacheError, match="is not a directory"):
        build(TINY)
