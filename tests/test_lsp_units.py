"""The language server's pure parts, without a client: the bounds of an editor's buffer, the
module whose braces hold the cursor, the symbol under it."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from orc.classes import CLASSES
from orc.loader import MAX_FILE_BYTES
from orc.lsp.analysis import analyse
from orc.lsp.complete import complete, enclosing_class

ROOT = Path(__file__).resolve().parent.parent
SPEC = ROOT / "specs" / "shoulder_2.rt"


@pytest.fixture(autouse=True)
def in_specs(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT / "specs")


def test_a_buffer_is_bounded_as_a_file() -> None:
    huge = "// " + "x" * MAX_FILE_BYTES + "\n"
    result = analyse("shoulder_2.rt", {os.path.realpath("shoulder_2.rt"): huge})
    [d] = result.diagnostics["shoulder_2.rt"]
    assert "larger than 4 MiB" in d.message


def test_a_buffer_is_read_instead_of_the_file() -> None:
    text = SPEC.read_text().replace("SING.det_s = 0.025;", "SING.det_s = -1;")
    result = analyse("shoulder_2.rt", {os.path.realpath("shoulder_2.rt"): text})
    [d] = result.diagnostics["shoulder_2.rt"]
    assert d.span.line == text.splitlines().index("  SING.det_s = -1;") + 1
    assert analyse("shoulder_2.rt", {}).diagnostics == {}  # the file itself is fine


def test_enclosing_module_skips_comments_and_closed_braces() -> None:
    before = ("robot_task T on R {\n  module A : KIN { in q: jointvec; }\n"
              "  observer B : OBS_SING {  // a } in a comment\n    ")
    assert enclosing_class(before) == "OBS_SING"
    assert enclosing_class(before + "measure = det;\n  }\n  ") is None


def test_completion_of_a_role_offers_only_its_classes() -> None:
    plants = {i.label for i in complete("  plant P : ", {})}
    assert plants == {n for n, u in CLASSES.items() if u.role == "plant"} and plants
    assert complete("  x = 1 ", {}) == []


def test_the_symbol_under_the_cursor() -> None:
    index = analyse("shoulder_2.rt", {}).index
    assert index is not None
    lines = SPEC.read_text().splitlines()
    line = next(i for i, t in enumerate(lines, 1) if "SING.det_s" in t)
    col = lines[line - 1].index("det_s") + 1
    on_param = index.at("shoulder_2.rt", line, col)
    assert on_param is not None and on_param.hover.startswith("**det_s**")
    assert "value in this task: 0.025" in on_param.hover
    on_module = index.at("shoulder_2.rt", line, col - 2)  # on `SING`
    assert on_module is not None and "OBS_SING" in on_module.hover
    assert index.at("shoulder_2.rt", line, 1) is None  # the indentation
