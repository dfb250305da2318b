"""Child processes that die with orc, and temporary files that do not outlive their owner.

`run` starts a child (the compiler's make, the simulator) in a process group of its own with
the parent-death signal set (Linux prctl PR_SET_PDEATHSIG: SIGKILL when orc dies, even by
SIGKILL); when orc leaves `run` by an exception (Ctrl-C, SIGTERM turned into SystemExit by
orc.cli.main, any error) the whole group is killed and reaped before the exception goes on.
`clean_stale` (orc/files.py) removes the scratch folders that orc made and marked for its
temporaries (`.orc-tmp-<token>` holding the marker `.orc` with the pid and start time) whose
process no longer exists (a run or build killed with SIGKILL), so that they do not pile up; a
user's file never matches it, whatever its name (`x.tmp-1` is left alone).
"""
from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import subprocess
import sys
from typing import Any

from ..files import clean_stale

__all__ = ["clean_stale", "kill_group", "run"]

_PR_SET_PDEATHSIG = 1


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
