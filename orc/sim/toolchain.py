"""The C++ toolchain a build uses: the compiler, its flags and Eigen's headers, from the
environment (CXX, CXXFLAGS, LDFLAGS, EIGEN_INC) with orc's defaults; its description is part of
every build key (orc/sim/build.py), so a changed compiler or flag never reuses an entry."""
from __future__ import annotations

import os
import subprocess
import sysconfig
from dataclasses import dataclass
from pathlib import Path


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
