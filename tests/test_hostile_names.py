"""Hostile names (issue 10, item 1): text from a spec reaches a generated file or the terminal
only through the escaping function of its sink (orc/cpp_names.py, orc/terminal.py), and a
name from a spec never becomes one of orc's own file names or a C macro.

One spec, a robot and their folders carry newlines, `$(...)`, quotes, backslashes, `*/`, escape
codes and reserved names; it is compiled, built with -Wall -Wextra -Werror and run."""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from doc_blocks import check_block
from sim_runs import ROOT

from orc import cpp_names
from orc.diagnostics import Diagnostic, DiagnosticSink, Severity, render
from orc.identifiers import check_identifier
from orc.source import SourceFile, Span
from orc.terminal import field

PY = sys.executable
HOSTILE = 'w\n$(error PWNED)\n"q\\\x1b[31m\x07\u202e*'
ESC = "\x1b"
GENERATED = ("Makefile", "task.cpp", "robot_errno.hpp", "atr.hpp")


def orc(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    cache = os.environ.get("ORC_CACHE_DIR", str(ROOT / "build" / "cache"))
    return subprocess.run([PY, "-m", "orc", *args], cwd=cwd, capture_output=True, text=True,
                          env={**os.environ, "ORC_CACHE_DIR": cache})


def _project(tmp: Path, robot: str) -> Path:
    """tmp/<hostile dir>/<hostile spec>, extending the shared template, on a robot renamed
    `robot` read from a folder named with `$(...)`, a backslash and `*/`."""
    rdir = tmp / "r$(error R)\\*" / "x"
    rdir.mkdir(parents=True)
    text = (ROOT / "specs/robots/aid_v5.robot").read_text().replace("robot AID_V5", f"robot {robot}")
    (rdir / "aid.robot").write_text(text)
    (tmp / "common").mkdir()
    tpl = (ROOT / "specs/common/se3_tracking.rt").read_text()
    tpl = tpl.replace('"../robots/aid_v5.robot"', '"../r$(error R)\\*/x/aid.robot"')
    (tmp / "common" / "se3_tracking.rt").write_text(tpl.replace("on AID_V5", f"on {robot}"))
    sdir = tmp / "d\n*"
    sdir.mkdir()
    spec = sdir / (HOSTILE + ".rt")
    spec.write_text((ROOT / "specs/wrist_2.rt").read_text().replace('use "common/', 'use "../common/'))
    return spec


def test_sinks_escape_everything() -> None:
    for text in (HOSTILE, "a*/b", "x\\", "\0", "??/"):
        for sink in (cpp_names.cpp_comment, cpp_names.make_comment):
            out = sink(text)
            assert out.isprintable() and "\n" not in out and not out.endswith("\\")
            assert _comment_readback(text, out)  # every backslash starts an escape that reads back
        lit = cpp_names.c_string(text)
        assert lit.isprintable() and lit.startswith('"') and '"' not in lit[1:-1].replace('\\"', "")
        assert json.loads(cpp_names.json_string(text)) == text
        assert field(text).isprintable()
    assert json.loads('"' + bytes(cpp_names.json_in_c_string(HOSTILE)[1:-1], "ascii").decode("unicode_escape") + '"') == HOSTILE


def test_reserved_robot_names_get_prefixed_files_and_structs() -> None:
    for robot in ("ATR", "errno", "task", "EOF"):
        assert cpp_names.robot_header(robot).startswith("robot_")
        assert cpp_names.robot_struct(robot) == "robot_" + robot


def _diagnostic_about(path: str) -> str:
    """A diagnostic about `path`, with escape codes in its source and message, rendered."""
    bad = f"robot X {{ {ESC}[31m oops }}"
    src = SourceFile(path, f"// {ESC}[2J\0 here\n{bad}\n")
    col = bad.index("oops") + 1
    d = Diagnostic(Severity.ERROR, Span(src.path, 2, col, 2, col + 4), f"bad '{ESC}[31m'")
    text = render(d, {src.path: src})
    first, line, caret = text.split("\n")
    assert caret.index("^") - caret.index("|") == line.index("oops") - line.index("|")
    return text


def test_a_diagnostic_prints_no_control_character() -> None:
    text = _diagnostic_about(HOSTILE)
    assert ESC not in text and "\0" not in text and "\u202e" not in text
    first, line, caret = text.split("\n")
    assert first.startswith("w\\x0a$(error PWNED)") and ": error: bad '\\x1b[31m'" in first
    assert caret.count("^") == 4


@pytest.fixture(scope="module")
def errno_run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """The hostile spec on a robot named `errno`, compiled, built with -Wall -Wextra -Werror and
    run once for the tests below and the table of docs/reliability.md."""
    tmp = tmp_path_factory.mktemp("errno")
    rel = os.path.relpath(_project(tmp, "errno"), tmp)
    gen, out = tmp / "gen", tmp / "out"
    compiled = orc("compile", rel, "-o", str(gen), cwd=tmp)
    ran = orc("run", rel, "-o", str(out), "--quiet", cwd=tmp)
    summary = (out / "summary.json").read_text() if (out / "summary.json").is_file() else ""
    return {"rel": rel, "gen": gen, "compiled": compiled, "ran": ran, "summary": summary}


def test_hostile_names_compile_build_and_run(errno_run: dict[str, Any]) -> None:
    gen, r = errno_run["gen"], errno_run["compiled"]
    assert r.returncode == 0, r.stderr
    assert "robot_errno.hpp" in os.listdir(gen) and "errno.hpp" not in os.listdir(gen)
    for f in GENERATED:
        text = (gen / f).read_text()
        assert ESC not in text and "\u202e" not in text
        assert text.splitlines()[0].endswith(". Do not edit.")
    r = errno_run["ran"]
    assert r.returncode == 0, r.stderr  # `$(error PWNED)` in the Makefile would stop the build
    s = json.loads(errno_run["summary"])
    assert s["spec"] == errno_run["rel"] and s["end_reason"] == "good_end"


@pytest.fixture(scope="module")
def atr_compiled(tmp_path_factory: pytest.TempPathFactory) -> tuple[subprocess.CompletedProcess, Path]:
    tmp = tmp_path_factory.mktemp("atr")
    spec = _project(tmp, "ATR")
    return orc("compile", os.path.relpath(spec, tmp), "-o", "gen", cwd=tmp), tmp / "gen"


def test_a_robot_named_atr_keeps_the_automaton_header(atr_compiled: tuple[subprocess.CompletedProcess, Path]) -> None:
    r, gen = atr_compiled
    assert r.returncode == 0, r.stderr
    assert (gen / "atr.hpp").read_text().count("ATR_Wrist2") >= 1
    assert (gen / "robot_atr.hpp").read_text().count("struct robot_ATR") == 1


@pytest.mark.parametrize("args", [["check"], ["compile"], ["dump", "--stage", "ir"]])
def test_errors_about_a_hostile_path_print_no_control_character(tmp_path: Path, args: list[str]) -> None:
    bad = tmp_path / (HOSTILE + ".rt")
    bad.write_text(f"robot_task {ESC}[31m X\n")
    r = orc(*args, bad.name, cwd=tmp_path)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert ESC not in r.stderr and "\x07" not in r.stderr and "PWNED)\n" not in r.stderr
    assert "w\\x0a$(error PWNED)" in r.stderr


# ------------------------------------------------------- docs/reliability.md's table of sinks
PIECES = {"newline": "\n", "`$(...)`": "$(error PWNED)", "`\"`": '"', "`\\`": "\\", "`*/`": "*/", "NUL": "\0",
          "`??/`": "??/", "ESC `[31m`": "\x1b[31m", "BEL": "\x07", "U+202E": "\u202e", "`<img onerror>`": "<img onerror>",
          "`&`": "&", "`$\\frac$`": "$\\frac$"}


COMMENT_ESCAPE = re.compile(r"\\x([0-9a-f]{2})|\\u([0-9a-f]{4})|\\U([0-9a-f]{8})")


def _one_line(out: str) -> bool:
    """Printable, one line, every backslash the start of a fixed-width `\\xNN`, `\\uNNNN` or
    `\\UNNNNNNNN` (no splice, no continuation)."""
    return out.isprintable() and not out.endswith("\\") and "\\" not in COMMENT_ESCAPE.sub("", out)


def _comment_readback(text: str, out: str) -> bool:
    """A comment sink's output: one line, and its escapes decode back to exactly the input (a
    variable-width escape such as `\\x202e` would read back as a space and `2e`)."""
    return _one_line(out) and COMMENT_ESCAPE.sub(lambda m: chr(int(next(g for g in m.groups() if g), 16)), out) == text


def _c_literal(out: str) -> bool:
    inner = out[1:-1].replace("\\\\", "").replace('\\"', "").replace("\\?", "")
    return out.isascii() and out.isprintable() and out[0] == out[-1] == '"' and '"' not in inner and "??" not in inner


def _c_bytes(literal: str) -> bytes:
    r"""What a C compiler makes of the literal's escapes (`\\`, `\"`, `\?`, `\NNN`)."""
    import re
    return re.sub(rb'\\([0-7]{1,3}|.)', lambda m: bytes([int(m[1], 8)]) if m[1][:1].isdigit() else m[1],
                  literal[1:-1].encode("ascii"))


def _c_json(text: str, out: str) -> bool:
    return _c_literal(out) and json.loads('"' + _c_bytes(out).decode("utf-8") + '"') == text


def _html_text(text: str, out: str) -> bool:
    import html
    return "<" not in out and '"' not in out and html.unescape(out) == "".join(c if c.isprintable() else " " for c in text)


def _report(text: str) -> str:
    from orc.plot.report_page import _environment
    return _environment().from_string("<p>{{ x }}</p>").render(x=text)[3:-4]


def _sinks() -> list[tuple[str, str, Any, Any, str]]:
    """(sink, function, f(text), check(text, f(text)), what the check asserts)."""
    from orc.plot.graph import _html
    from orc.plot.mpl import figure_text
    return [
        ("C++ `//` comment", "`cpp_names.cpp_comment`", cpp_names.cpp_comment, _comment_readback,
         "printable, one line, no `\\` but a fixed-width `\\xNN`/`\\uNNNN`/`\\UNNNNNNNN`; decodes back to the input"),
        ("Makefile `#` comment", "`cpp_names.make_comment`", cpp_names.make_comment, _comment_readback,
         "the same (no continuation; `$` is inert in a comment)"),
        ("C++ string literal", "`cpp_names.c_string`", cpp_names.c_string,
         lambda t, o: _c_literal(o) and _c_bytes(o) == t.encode("utf-8"),
         "printable ASCII, quoted, no unescaped `\"`, no `??` (trigraph); reads back as the input"),
        ("JSON string", "`cpp_names.json_string`", cpp_names.json_string, lambda t, o: o.isascii() and json.loads(o) == t,
         "ASCII, parses back to the input"),
        ("JSON in a C literal (summary.json, written by C++)", "`cpp_names.json_in_c_string`", cpp_names.json_in_c_string,
         _c_json, "a C literal whose text parses as JSON back to the input"),
        ("terminal (messages, diagnostics)", "`terminal.field`", field, lambda t, o: o.isprintable() and ESC not in o,
         "printable, one line"),
        ("figures (titles, legends)", "`plot.mpl.figure_text`", figure_text,
         lambda t, o: o.isprintable() and ("$" in o) == ("$" in t), "printable; `$` kept (no mathtext)"),
        ("DOT labels (`orc graph`)", "`plot.graph._html`", _html, _html_text,
         "no `<` or `\"`; unescapes to the input, control characters as spaces"),
        ("HTML report (`orc report`)", "jinja2 autoescape, `plot.report_page._visible` (its `finalize`)", _report,
         lambda t, o: "<" not in o and '"' not in o and all(c.isprintable() or c in "\n\t" for c in o),
         "no `<` or `\"` (no element, no attribute); no control character but line breaks and tabs"),
    ]


def _shown(text: str) -> str:
    """A sink's output in the table: characters that reach the output raw shown as Unicode's
    control pictures (U+2400 + code) or `<U+XXXX>`, `|` and backticks made harmless."""
    def one(c: str) -> str:
        if c.isprintable():
            return {"|": "\\|", "`": "'"}.get(c, c)
        return chr(0x2400 + ord(c)) if ord(c) < 0x20 else f"<U+{ord(c):04X}>"
    return "".join(one(c) for c in text)


def test_reliability_doc_sinks_table(errno_run: dict[str, Any], atr_compiled: tuple[subprocess.CompletedProcess, Path]) -> None:
    """docs/reliability.md's table of hostile-name sinks is what these checks give: each sink
    function on every hostile piece and on the whole hostile name, then the generated files of
    the spec that carries it (ORC_WRITE_DOCS=1 rewrites it: review with git diff)."""
    rows = [f"The pieces: {', '.join(PIECES)}.", "",
            "| sink | through | hostile inputs fed | checked, for each | the hostile name becomes |", "|---|---|---|---|---|"]
    for sink, function, fn, ok, what in _sinks():
        for text in (*PIECES.values(), HOSTILE):
            assert ok(text, fn(text)), (sink, text, fn(text))
        rows.append(f"| {sink} | {function} | each piece, the whole name | {what} | `{_shown(fn(HOSTILE))}` |")
    text = _diagnostic_about(HOSTILE)
    assert ESC not in text and "\0" not in text and "\u202e" not in text
    rows.append(f"| diagnostics | `diagnostics.render` (`terminal.field` on the path, the message and the source line) "
                f"| the whole name as the path; ESC `[2J`, NUL in the source; ESC `[31m` in the message | no ESC, NUL or "
                f"U+202E; the caret under the escaped text | `{_shown(text.splitlines()[0])}` |")
    reserved = ("ATR", "errno", "task", "EOF")
    for name in reserved:
        assert cpp_names.robot_header(name) == "robot_" + name.lower() + ".hpp" and cpp_names.robot_struct(name) == "robot_" + name
    for name in (HOSTILE, "a b", "1a", "class"):
        with pytest.raises(cpp_names.CodegenError):
            cpp_names.module_var(name)
    for name in (HOSTILE, "orc_x", "a__b", "await"):
        assert not check_identifier(name, Span("s.rt", 1, 1, 1, 2), "module", DiagnosticSink())
    with pytest.raises(cpp_names.CodegenError) as refusal:
        cpp_names.module_var(HOSTILE)
    rows.append(f"| C++ identifiers, file names | `orc.identifiers.check_identifier` (front end), then `cpp_names.ident`, "
                f"`robot_header`, `robot_struct`, `module_file` | {', '.join(f'`{n}`' for n in reserved)} (reserved), "
                f"the hostile name, `a b`, `1a`, `class`, `orc_x`, `a__b`, `await` | prefixed (`robot_errno.hpp`, "
                f"`robot_errno`, `mt_TG.hpp`); anything else refused by both | `{_shown(field(str(refusal.value)))}` |")
    r, gen = errno_run["compiled"], errno_run["gen"]
    files = sorted(p.name for p in gen.iterdir() if p.suffix in (".hpp", ".cpp", "") and p.is_file())
    clean = all(ESC not in (gen / f).read_text() and "\u202e" not in (gen / f).read_text() for f in GENERATED)
    header = (gen / "Makefile").read_text().splitlines()[0]
    s = json.loads(errno_run["summary"])
    assert r.returncode == 0 and clean and "errno.hpp" not in files and errno_run["ran"].returncode == 0
    rows.append(f"| the generated task (`orc compile`, `orc run`) | all of the above | the name as a spec's file "
                f"name in a folder `d\\n*`, a robot `errno` read from `r$(error R)\\*/x/` | built with -Werror and run: "
                f"exit {errno_run['ran'].returncode}, `{s['end_reason']}`, summary.json parses and names the path; "
                f"no ESC or U+202E in {', '.join(GENERATED)}; {'robot_errno.hpp' if 'robot_errno.hpp' in files else '?'}, "
                f"no errno.hpp | Makefile: `{_shown(header)}` |")
    atr, atr_gen = atr_compiled
    assert atr.returncode == 0 and "struct robot_ATR" in (atr_gen / "robot_atr.hpp").read_text()
    rows.append(f"| orc's own files | `cpp_names.robot_header` | a robot named `ATR` | `atr.hpp` is the automaton's, "
                f"the robot's `robot_atr.hpp` | `{', '.join(sorted(p.name for p in atr_gen.glob('*.hpp') if 'atr' in p.name))}` |")
    check_block("hostile-name sinks", "tests/test_hostile_names.py", "\n".join(rows))
