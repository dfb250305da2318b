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


def test_a_folder_made_meanwhile_by_another_process_is_used(tmp_path: Path, monkeypatch) -> None:
    """Two processes installing into one folder (the Dask workers of one host, orc/sweep/cluster.py):
    the second's mkdir meets the first's folder and goes on; a link made there is still refused."""
    import os

    import pytest

    from orc import files

    real_mkdir = os.mkdir

    def raced(path, *args, **kwargs):
        real_mkdir(path, *args, **kwargs)  # the other process was first
        raise FileExistsError(path)

    monkeypatch.setattr(files.os, "mkdir", raced)
    assert files.inside(tmp_path, "a/b/task") == tmp_path / "a" / "b" / "task"
    assert (tmp_path / "a" / "b").is_dir()

    def linked(path, *args, **kwargs):
        os.symlink(tmp_path / "a", path)
        raise FileExistsError(path)

    monkeypatch.setattr(files.os, "mkdir", linked)
    with pytest.raises(files.UnsafePath):
        files.inside(tmp_path, "c/task")
