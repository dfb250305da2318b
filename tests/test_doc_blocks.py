"""tests/doc_blocks.py, the one mechanism by which the test run produces blocks of docs/: a block
that differs fails, ORC_WRITE_DOCS=1 rewrites it, and machine-dependent values are compared only
by shape (written under ORC_WRITE_DOCS=1, returned for the caller's bound)."""
from __future__ import annotations

from pathlib import Path

import pytest
from doc_blocks import check_block

PAGE = "# Page\n\n<!-- t: tests/x.py -->\n{}\n<!-- end of t -->\n\nafter\n"


def _doc(tmp_path: Path, body: str) -> Path:
    doc = tmp_path / "page.md"
    doc.write_text(PAGE.format(body))
    return doc


def test_a_block_that_matches_passes_and_one_that_differs_fails(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ORC_WRITE_DOCS", raising=False)
    doc = _doc(tmp_path, "| a | 1 |")
    assert check_block("t", "tests/x.py", "| a | 1 |", doc=doc) == {}
    with pytest.raises(AssertionError, match="differs"):
        check_block("t", "tests/x.py", "| a | 2 |", doc=doc)
    with pytest.raises(AssertionError, match="lacks the markers"):
        check_block("u", "tests/x.py", "| a | 1 |", doc=doc)
    assert doc.read_text() == PAGE.format("| a | 1 |")  # a normal run never writes


def test_write_mode_rewrites_only_the_block(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    doc = _doc(tmp_path, "old\nlines")
    monkeypatch.setenv("ORC_WRITE_DOCS", "1")
    check_block("t", "tests/x.py", "new {n} of {m}", {"n": "3.5", "m": "7"}, doc=doc)
    assert doc.read_text() == PAGE.format("new 3.5 of 7")


def test_measured_values_match_by_shape_and_are_returned(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ORC_WRITE_DOCS", raising=False)
    doc = _doc(tmp_path, "RSS 4.1 MB against 4.0 MB, 60 segments")
    body = "RSS {rss} MB against {short} MB, 60 segments"
    assert check_block("t", "tests/x.py", body, {"rss": "9.9", "short": "1"}, doc=doc) == {"rss": "4.1", "short": "4.0"}
    with pytest.raises(AssertionError, match="differs"):  # the exact part still counts
        check_block("t", "tests/x.py", body.replace("60", "61"), {"rss": "9.9", "short": "1"}, doc=doc)
