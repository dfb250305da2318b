"""Building a generated task: a cache keyed by a hash of the generated code and the toolchain.

Cache layout: orc/sim/cache.py cache_root() ($ORC_CACHE_DIR, else $XDG_CACHE_HOME/orc, else
~/.cache/orc) / <key> / with
the sources and the `task` binary. A build happens in <key>.tmp-<pid> and is renamed into place
only when it succeeded, so a failed build never leaves a half-written entry.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sysconfig
from dataclasses import dataclass
from pathlib import Path

from ..codegen.render import content_hash
from ..files import write_tree
from .cache import cache_root


class BuildError(Exception):
    """The generated code did not compile (message: the compiler's output, shortened)."""


@dataclass(frozen=True)
class Toolchain:
    cxx: str
    cxxflags: str
    ldflags: str
    eigen: str

    def describe(self) -> str:
        try:
            v = subprocess.run([self.cxx, "--version"], capture_output=True, text=True, timeout=30)
            version = v.stdout.splitlines()[0] if v.stdout else self.cxx
        except (OSError, subprocess.SubprocessError):
            version = self.cxx
        return f"{version}\n{self.cxxflags}\n{self.ldflags}\n{self.eigen}"


def eigen_include() -> str:
    if os.environ.get("EIGEN_INC"):
        return os.environ["EIGEN_INC"]
    cmeel = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "include" / "eigen3"
    return str(cmeel) if cmeel.is_dir() else "/usr/include/eigen3"


def toolchain(extra_cxxflags: str = "", ldflags: str | None = None) -> Toolchain:
    flags = os.environ.get("CXXFLAGS", "-O2 -Wall -Wextra -Werror")
    return Toolchain(os.environ.get("CXX", "g++"), (flags + " " + extra_cxxflags).strip(),
                     os.environ.get("LDFLAGS", "") if ldflags is None else ldflags, eigen_include())


def build(files: dict[str, str], tc: Toolchain | None = None) -> tuple[Path, bool]:
    """(path of the binary, True when it was reused from the cache)."""
    tc = tc or toolchain()
    key = content_hash(files, tc.describe())
    final = cache_root() / key
    binary = final / "task"
    if binary.is_file():
        return binary, True
    tmp = cache_root() / f"{key}.tmp-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    write_tree(files, tmp)
    cmd = ["make", "-s", f"CXX={tc.cxx}", f"CXXFLAGS={tc.cxxflags}", f"LDFLAGS={tc.ldflags}",
           f"EIGEN_INC={tc.eigen}"]
    proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True)
    if proc.returncode != 0:
        shutil.rmtree(tmp, ignore_errors=True)
        lines = (proc.stdout + proc.stderr).strip().splitlines()
        raise BuildError("\n".join(lines[:40]) + ("\n..." if len(lines) > 40 else ""))
    try:
        os.replace(tmp, final)
    except OSError:  # another process won the race: use its build
        shutil.rmtree(tmp, ignore_errors=True)
    return binary, False
