"""A study on Dask distributed: `--cluster tcp://HOST:8786` (a running scheduler) or
`--cluster local:N` (a LocalCluster of N worker processes on this machine).

The built simulator goes to every worker once (scattered bytes, written to the worker's
temporary folder under its checksum); each chunk of points is one task that runs the chunk
through the simulator's `--batch` on the worker and returns its summaries. Results come back
as chunks finish (`as_completed`) and are handed to `on_chunk`, which writes each point by its
index: Dask reruns the tasks of a worker lost mid-study (up to its `allowed-failures`), and a
point that arrives twice is written once (results.Stream). Workers need orc importable (the
same version as the client: `pip install orc[cluster]`).
"""
from __future__ import annotations

import hashlib
import os
import re
import stat
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .. import files
from .local import Chunk, run_chunk

_LOCAL = re.compile(r"^local:([0-9]{1,3})$")


class ClusterError(Exception):
    """A bad address, no scheduler there, or a chunk that failed on every try."""


def parse_address(text: str) -> tuple[str, int]:
    """('local', N) or ('tcp', 0)."""
    m = _LOCAL.match(text)
    if m:
        n = int(m.group(1))
        if not 1 <= n <= 64:
            raise ClusterError(f"--cluster '{text}': local:N takes 1 to 64 workers")
        return "local", n
    if re.match(r"^(tcp|tls|inproc|ucx)://[^\s]+$", text):
        return "remote", 0
    raise ClusterError(f"--cluster '{text}': expected tcp://HOST:PORT or local:N")


def _installed(data: bytes, sha: str) -> str:
    """The simulator on this worker: written once per checksum, atomically, in a folder of this
    user's that orc made (its marker, orc/files.py; another user's `/tmp/orc-sweep-bin` is never
    used: its `task` would run as ours); a `task` whose checksum is not `sha` is replaced."""
    base = Path(tempfile.gettempdir()) / f"orc-sweep-bin-{os.getuid()}"
    if not files.own_folder(base) or base.lstat().st_uid != os.getuid():
        raise ClusterError(f"{str(base)!r} is not a folder orc made for this user: remove it")
    folder = files.inside(base, f"{sha}/task").parent
    path = folder / "task"
    have = files.read_nofollow(path)
    if have is None or hashlib.sha256(have).hexdigest()[:len(sha)] != sha:
        files.clean_stale(folder)
        with files.scratch(folder) as tmp:
            (tmp / "task").write_bytes(data)
            (tmp / "task").chmod(stat.S_IRWXU)
            os.replace(tmp / "task", path)
    return str(path)


def worker_chunk(data: bytes, sha: str, chunk: Chunk, t_max: float | None,
                 extra: tuple[str, ...] = ()) -> dict[int, dict[str, Any]]:
    """Runs on a worker: one chunk through the simulator (one thread: Dask runs the tasks)."""
    return run_chunk(_installed(data, sha), chunk, jobs=1, t_max=t_max, extra=extra)


@contextmanager
def client_for(address: str) -> Iterator[Any]:
    from distributed import Client, LocalCluster

    kind, n = parse_address(address)
    try:
        if kind == "local":
            with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
                    Client(cl) as client:
                yield client
        else:
            with Client(address, timeout="20s") as client:
                yield client
    except OSError as err:
        raise ClusterError(f"--cluster '{address}': cannot reach the scheduler: {err}") from None


def run_on_cluster(client: Any, binary: Path, chunks: list[Chunk], t_max: float | None,
                   on_chunk: Callable[[dict[int, dict[str, Any]]], None], extra: tuple[str, ...] = ()) -> None:
    from distributed import as_completed

    data = binary.read_bytes()
    sha = hashlib.sha256(data).hexdigest()[:20]
    [shared] = client.scatter([data], broadcast=True)
    futures = [client.submit(worker_chunk, shared, sha, c, t_max, extra, pure=False) for c in chunks]
    try:
        for fut in as_completed(futures):
            try:
                on_chunk(fut.result())
            except Exception as err:  # KilledWorker after every retry, a simulator failure
                raise ClusterError(f"a chunk failed on the cluster: {type(err).__name__}: {err}") from None
    finally:
        client.cancel(futures)
