"""orc/files.py: generated files are written only when they change, and never half-written."""
from __future__ import annotations

from pathlib import Path

from orc.files import write_if_changed, write_tree


def test_write_if_changed_keeps_unchanged_files(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "x.hpp"
    assert write_if_changed(path, "a\n")
    mtime = path.stat().st_mtime_ns
    assert not write_if_changed(path, "a\n")
    assert path.stat().st_mtime_ns == mtime
    assert write_if_changed(path, "b\n") and path.read_text() == "b\n"
    assert [p.name for p in path.parent.iterdir()] == ["x.hpp"]  # no temporary file left


def test_write_tree_reports_what_changed_and_prunes_on_request(tmp_path: Path) -> None:
    assert write_tree({"a.txt": "1", "d/b.txt": "2"}, tmp_path) == ["a.txt", "d/b.txt"]
    assert write_tree({"a.txt": "1", "d/b.txt": "3"}, tmp_path) == ["d/b.txt"]
    (tmp_path / "old.txt").write_text("x")
    write_tree({"a.txt": "1"}, tmp_path)
    assert (tmp_path / "old.txt").exists()
    write_tree({"a.txt": "1"}, tmp_path, prune=True)
    assert sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*") if p.is_file()) == ["a.txt"]
