"""The grammar's LALR tables cached as JSON (orc/syntax/grammar_cache.py): a parser loaded from the
cache parses exactly as one built from the grammar, a damaged or foreign file is rebuilt, and
the file holds no pickle."""
from __future__ import annotations

import json
from pathlib import Path

import lark
import pytest

from orc import resources
from orc.syntax import grammar_cache, parser

ROOT = Path(__file__).resolve().parent.parent
OPTIONS = dict(parser="lalr", lexer="contextual", propagate_positions=True, maybe_placeholders=False,
               start=list(parser.START_RULES))


@pytest.fixture()
def text(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> str:
    monkeypatch.setenv("ORC_CACHE_DIR", str(tmp_path))
    return "\n".join((resources.GRAMMAR / n).read_text() for n in parser.GRAMMAR_FILES)


def _files(tmp_path: Path) -> list[Path]:
    return sorted((tmp_path / "grammar").glob("*.json"))


def test_loaded_tables_parse_like_built_ones(text: str, tmp_path: Path) -> None:
    first = grammar_cache.cached_lark(text, **OPTIONS)
    (stored,) = _files(tmp_path)
    json.loads(stored.read_text())  # plain JSON: nothing is unpickled
    second = grammar_cache.cached_lark(text, **OPTIONS)
    reference = lark.Lark(text, **OPTIONS)
    assert type(second.parser) is type(reference.parser)
    for spec in ("specs/shoulder_2.rt", "specs/common/se3_tracking.rt", "specs/examples/user_pd.rt"):
        src = (ROOT / spec).read_text()
        want = reference.parse(src, start="start")
        assert first.parse(src, start="start") == want
        assert second.parse(src, start="start") == want
    with pytest.raises(lark.exceptions.UnexpectedInput):
        second.parse("robot_task {", start="start")


def test_damaged_or_foreign_file_is_rebuilt(text: str, tmp_path: Path) -> None:
    grammar_cache.cached_lark(text, **OPTIONS)
    (stored,) = _files(tmp_path)
    good = stored.read_text()
    for bad in ("{", json.dumps({"key": "another", "data": {}, "memo": {}}), good[: len(good) // 2]):
        stored.write_text(bad)
        p = grammar_cache.cached_lark(text, **OPTIONS)
        assert p.parse("use \"x.robot\";\n", start="start").data == "start"
        assert json.loads(stored.read_text())["key"] == stored.stem  # rewritten whole


def test_another_grammar_another_file(text: str, tmp_path: Path) -> None:
    grammar_cache.cached_lark(text, **OPTIONS)
    grammar_cache.cached_lark(text + "\n// changed\n", **OPTIONS)
    assert len(_files(tmp_path)) == 2


def test_cache_off(text: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ORC_FRONT_CACHE", "0")
    grammar_cache.cached_lark(text, **OPTIONS)
    assert not _files(tmp_path)
