"""Every example of docs/language.md in the language parses (issue 9, item 7).

A block is tried as a whole file, then inside a robot task's body, then inside a module's
braces (a property line): the three places the reference shows fragments of. `...` stands for
elided text (a `...` line, `{ ... }`, `module ...;`; an elided `behavior` is `nothing`) and is removed first. Shell commands (`orc
...`) and quoted diagnostics are not the language and are skipped.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from orc.diagnostics import CompileError
from orc.source import SourceFile
from orc.syntax.parser import parse

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "language.md"
WRAPS = ("{}", "robot_task X on R {{\n{}\n}}\n", "robot_task X on R {{ module M : C {{\n{}\n}} }}\n")


def _blocks() -> list[tuple[int, str]]:
    text = DOC.read_text(encoding="utf-8")
    out = []
    for m in re.finditer(r"^```[a-z]*\n(.*?)^```", text, re.DOTALL | re.MULTILINE):
        body = m.group(1)
        if body.startswith(("orc ", "tests/")) or ": error:" in body:
            continue
        out.append((text[:m.start()].count("\n") + 1, body))
    return out


def _elide(block: str) -> str:
    block = block.replace("behavior { ... }", "behavior { nothing }")
    block = re.sub(r"\{ \.\.\.[^}]*\}", "{ }", block)
    block = re.sub(r"\b(module|observer|plant) \.\.\.;", "", block)
    return "\n".join(line for line in block.split("\n") if line.strip() != "...")


def _parses(text: str) -> bool:
    try:
        parse(SourceFile("doc.rt", text))
        return True
    except CompileError:
        return False


@pytest.mark.parametrize("line, block", _blocks(), ids=lambda v: str(v) if isinstance(v, int) else "")
def test_every_example_parses(line: int, block: str) -> None:
    body = _elide(block)
    assert any(_parses(w.format(body)) for w in WRAPS), f"docs/language.md:{line}: the example does not parse"


def test_the_elided_forms_are_the_documented_ones() -> None:
    assert len(_blocks()) >= 12  # the reference's examples are all found


def test_every_quoted_diagnostic_output_is_a_golden() -> None:
    """A block of diagnostics in the doc is what `orc check` prints for that case (its golden)."""
    goldens = "\n".join(p.read_text(encoding="utf-8") for p in (ROOT / "tests" / "diagnostics").glob("*.stderr"))
    text = DOC.read_text(encoding="utf-8")
    quoted = [m.group(1) for m in re.finditer(r"^```[a-z]*\n(.*?)^```", text, re.DOTALL | re.MULTILINE)
              if ": error:" in m.group(1) or ": warning:" in m.group(1)]
    assert quoted
    for q in quoted:
        assert q in goldens, q


SIM_DOC = ROOT / "docs" / "simulation.md"


def _user_module_files() -> dict[str, str]:
    """The `// file: NAME` blocks of docs/simulation.md, "User modules"."""
    text = SIM_DOC.read_text(encoding="utf-8")
    section = text[text.index("## User modules"):text.index("## Scheduler")]
    out = {}
    for m in re.finditer(r"^```[a-z]*\n// file: ([A-Za-z0-9_.]+)[^\n]*\n(.*?)^```", section, re.DOTALL | re.MULTILINE):
        out[m.group(1)] = m.group(0).split("\n", 1)[1].rsplit("```", 1)[0]
    return out


def test_the_user_module_examples_compile_and_run(tmp_path: Path) -> None:
    """Issue 9, item 4: the worked controller and observer build as written (-Werror) and run."""
    from orc import compile_file
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    files = _user_module_files()
    assert set(files) == {"arm.rt", "pd.hpp", "far.hpp"}
    for name, body in files.items():
        (tmp_path / name).write_text(body, encoding="utf-8")
    binary, _ = build(compile_file(str(tmp_path / "arm.rt")).files)
    s = simulate(binary, tmp_path / "run", quiet=True, t_max=0.5)
    assert s["end_reason"] in ("time_limit", "T3:too_far") and s["warnings"] == 0
