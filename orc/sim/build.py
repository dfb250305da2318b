"""Building a generated task: a cache keyed by a hash of the generated code and the toolchain.

Cache layout: orc/sim/build_cache.py cache_root() ($ORC_CACHE_DIR, else $XDG_CACHE_HOME/orc, else
~/.cache/orc) / <key> / with the sources, the `task` binary and `manifest.json` (an entry is
verified before it is reused, and rebuilt when it fails). A build happens in a scratch folder
of orc's (`.orc-tmp-<token>`, marked: orc/files.py) renamed to <key> only when it succeeded, so
a failed or interrupted build never leaves a half-written entry, and what a SIGKILL leaves is
removed by a later build (its marker names a dead process); make runs in its own process group and dies with orc (orc/sim/proc.py).
The runtime and Eigen are compiled once per toolchain into an entry of their own
(orc/sim/precompiled.py); the task's build folder then holds only its own files.
"""
from __future__ import annotations

from pathlib import Path, PosixPath

from ..cache_root import CacheError
from ..digest import content_hash
from ..progress import elapsed
from . import build_cache, precompiled
from . import proc as proc_mod
from .build_cache import cache_root
from .toolchain import Toolchain, toolchain

PARAMS_FILE = "params.txt"  # orc.classes.runtime_params.PARAMS_FILE, which loads the IR to import
LAYOUT = "\ncache layout 2: manifest.json"  # in the key: entries of another layout never meet
# Generated files a build does not read: the run-time values (orc/classes/runtime_params.py) and
# the context printed for review. Left out of the key, so that a run-time value never rebuilds.
# trace.json describes a run (units, and the values of the parameters its figures name): it is
# written into each run's folder from the program's own files, not from the cache entry.
NOT_BUILT = (PARAMS_FILE, "context.json", "trace.json")


class Binary(PosixPath):
    """A built simulator (its path in the cache) with the parameter file text it runs with
    (`params`: the values of the program it was built from; orc.sim.simulate.simulate writes it) and
    that program's trace description (`described`: trace.json's text)."""

    params: str | None = None
    described: str | None = None

    def with_params(self, text: str | None, described: str | None = None) -> Binary:
        out = Binary(self)
        out.params, out.described = text, described
        return out


def build_inputs(files: dict[str, str]) -> dict[str, str]:
    """The generated files the C++ build reads (its cache key)."""
    return {k: v for k, v in files.items() if k not in NOT_BUILT}


class BuildError(Exception):
    """The generated code did not compile (message: the compiler's output, shortened)."""


def build(files: dict[str, str], tc: Toolchain | None = None,
          progress: bool = True) -> tuple[Binary, bool]:
    """(the binary with its parameter file text, True when it was reused from the cache);
    `progress`: show the build's time on a terminal (orc/progress.py; never when piped)."""
    params, described = files.get(PARAMS_FILE), files.get("trace.json")
    files = build_inputs(files)
    tc = tc or toolchain()
    pre = precompiled.enabled()
    key = content_hash(files, tc.describe() + LAYOUT + ("\nprecompiled part" if pre else ""))
    root = cache_root()
    if root.exists() and not root.is_dir():
        raise CacheError(f"the build cache '{root}' is not a directory (ORC_CACHE_DIR)")
    try:
        with build_cache.entry_lock(root, key):  # a concurrent build of the same code waits, then reuses
            path, reused = _reuse_or_make(files, tc, key, root, progress, pre)
            return Binary(path).with_params(params, described), reused
    except OSError as err:  # _make reports its own; this is the cache folder itself
        raise CacheError(f"cannot use the build cache '{root}': {err.strerror or err}") from None


def _reuse_or_make(files: dict[str, str], tc: Toolchain, key: str, root: Path,
                   progress: bool, pre: bool) -> tuple[Path, bool]:
    final = root / key
    if build_cache.usable(final, key):
        return final / "task", True
    proc_mod.clean_stale(root)  # the temporary folders of builds killed with SIGKILL
    shared = precompiled.prepare(files, tc, root, BuildError) if pre else []
    with elapsed("orc: building the simulator (C++)", progress):
        _make(files, tc, key, final, shared)
    return final / "task", False


def _make(files: dict[str, str], tc: Toolchain, key: str, final: Path, shared: list[str]) -> None:
    """Build the entry `final` (orc/sim/build_cache.py make_entry). With `shared` (make variables
    naming the precompiled parts' entries) the runtime headers are not written: they are read
    there."""
    parts = precompiled.split(files) if shared else None
    cmd = ["make", "-s", f"CXX={tc.cxx}", f"CXXFLAGS={tc.cxxflags}", f"LDFLAGS={tc.ldflags}",
           f"EIGEN_INC={tc.eigen}", *shared]
    build_cache.make_entry(final, key, parts[1] if parts else files, files, ("task",), [cmd], BuildError)
