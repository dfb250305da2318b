"""`orc --version`: orc's version and the toolchain a build would use (orc/sim/build.py)."""
from __future__ import annotations

import re
from pathlib import Path


def eigen_version(include: str) -> str:
    """Eigen's version from its Macros.h, or "not found"."""
    macros = Path(include) / "Eigen" / "src" / "Core" / "util" / "Macros.h"
    try:
        text = macros.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return "not found"
    parts = [re.search(rf"#define EIGEN_{k}_VERSION\s+(\d+)", text) for k in ("WORLD", "MAJOR", "MINOR")]
    return ".".join(m.group(1) for m in parts if m) or "unknown version"


def version_text(version: str) -> str:
    from ..sim.toolchain import toolchain

    tc = toolchain()
    compiler = tc.describe().split("\n", 1)[0]
    return (f"orc {version}\nC++ compiler: {compiler} (CXX={tc.cxx})\n"
            f"Eigen: {eigen_version(tc.eigen)} ({tc.eigen})")
