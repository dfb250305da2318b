"""Regenerate generated/robots/*.hpp from specs/robots/*.robot (run by `make golden`).

One header per robot, written only when its content changes; stale headers (robot removed or
renamed) are reported, not deleted. Review the result with `git diff generated/robots`.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from orc.files import write_if_changed
from orc.model.header import generate_header, header_name
from tests.support.robot_loading import load_robots

SPECS = "specs/robots"
OUT = Path("generated/robots")


def main() -> int:
    os.chdir(ROOT)  # robot paths stay relative: they appear in the banners
    expected = set()
    for spec in sorted(Path(SPECS).glob("*.robot")):
        for robot in load_robots(spec.as_posix()):
            target = OUT / header_name(robot)
            expected.add(target.name)
            changed = write_if_changed(target, generate_header(robot))
            print(f"{'wrote    ' if changed else 'unchanged'} {target}")
    for stale in sorted({p.name for p in OUT.glob("*.hpp")} - expected):
        print(f"stale     {OUT / stale} (no robot generates it; remove it by hand)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
