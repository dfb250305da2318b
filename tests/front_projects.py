"""A project folder for the front-end cache tests (tests/test_front_cache.py,
tests/test_front_rerun.py): shoulder 2 and what it uses, the current directory, with a front
cache of its own (the build cache stays the shared one: the binary is built once)."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from orc import memo_store

ROOT = Path(__file__).resolve().parents[1]
COPIED = ("specs/shoulder_2.rt", "specs/common/se3_tracking.rt", "specs/robots/aid_v5.robot")


def shoulder_project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    proj = tmp_path / "proj"
    for rel in COPIED:
        (proj / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / rel, proj / rel)
    (proj / ".orc-project").write_text("")
    monkeypatch.chdir(proj)
    monkeypatch.delenv("ORC_FRONT_CACHE", raising=False)
    monkeypatch.setattr(memo_store, "folder", lambda: tmp_path / "cache" / "front")
    return proj
