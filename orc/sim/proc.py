"""Child processes that die with orc, and temporary files that do not outlive their owner.

`run` starts a child (the compiler's make, the simulator) in a process group of its own with
the parent-death signal set (Linux prctl PR_SET_PDEATHSIG: SIGKILL when orc dies, even by
SIGKILL); when orc leaves `run` by an exception (Ctrl-C, SIGTERM turned into SystemExit by
orc.cli.main, any error) the whole group is killed and reaped before the exception goes on.
`clean_stale` removes the `NAME.tmp-PID` files and folders of processes that no longer exist
(a run or build killed with SIGKILL), so that they do not pile up.
"""
from __future__ import annotations

import contextlib
import ctypes
import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any

_PR_SET_PDEATHSIG = 1
_TMP = re.compile(r"\.tmp-(\d+)$")


def _die_with_parent(parent: int) -> None:  # runs in the child, between fork and exec
    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:  # orc died before prctl took effect
        os._exit(137)


def run(cmd: list[str], **kwargs: Any) -> subprocess.CompletedProcess:
    """subprocess.run(cmd, **kwargs), the child in its own group, killed with orc."""
    parent = os.getpid()
    hook = (lambda: _die_with_parent(parent)) if sys.platform.startswith("linux") else None
    proc = subprocess.Popen(cmd, start_new_session=True, preexec_fn=hook, **kwargs)  # noqa: PLW1509
    try:
        out, err = proc.communicate()
    except BaseException:
        kill_group(proc)
        raise
    return subprocess.CompletedProcess(cmd, proc.returncode, out, err)


def kill_group(proc: subprocess.Popen) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale(folder: Path) -> None:
    """Remove the `*.tmp-PID` entries of `folder` whose process is gone."""
    if not folder.is_dir():
        return
    for p in folder.iterdir():
        m = _TMP.search(p.name)
        if m and int(m.group(1)) != os.getpid() and not _alive(int(m.group(1))):
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)
            else:
                with contextlib.suppress(OSError):
                    p.unlink()
