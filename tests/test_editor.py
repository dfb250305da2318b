"""The VS Code folder (editors/vscode): the TextMate grammar colours every keyword of the
language's lark grammar (read from orc.syntax.parser, not listed here) and its regexes compile, with
Oniguruma itself (onigurumacffi, the engine of TextMate grammars) and with Python's re; and
package.json points at files that exist. `orc lsp`'s pygls stays out of the other commands."""
from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from orc.syntax.parser import lexer

ROOT = Path(__file__).resolve().parent.parent
VSCODE = ROOT / "editors" / "vscode"
GRAMMAR = VSCODE / "syntaxes" / "orc.tmLanguage.json"
KEYWORD_SCOPES = ("keyword.", "constant.language.")


def _oniguruma() -> Callable[[str], Any]:
    onig = pytest.importorskip("onigurumacffi", reason="onigurumacffi (the test extra) is missing")
    return onig.compile  # type: ignore[no-any-return]


ENGINES = {"oniguruma": _oniguruma, "python-re": lambda: re.compile}


def _keywords() -> set[str]:
    """Every literal word of the Robot-task grammar (its Esterel blocks included)."""
    return {t.pattern.value for t in lexer().terminals
            if t.pattern.type == "str" and re.fullmatch(r"[A-Za-z_]\w*", t.pattern.value)}


def _rules(node: object) -> Iterator[dict]:
    if isinstance(node, dict):
        if "match" in node or "begin" in node:
            yield node
        for value in node.values():
            yield from _rules(value)
    elif isinstance(node, list):
        for item in node:
            yield from _rules(item)


def _grammar() -> dict:
    return json.loads(GRAMMAR.read_text())


def _scopes(rule: dict) -> list[tuple[str | None, str]]:
    """(scope, group) pairs: the rule's own name (group 0) and its captures."""
    out = [(rule.get("name"), "0")]
    out += [(c.get("name"), g) for g, c in rule.get("captures", {}).items()]
    return out


def _matches(pattern: Any, line: str) -> Iterator[Any]:
    pos = 0
    while pos <= len(line) and (m := pattern.search(line, pos)) is not None:
        yield m
        pos = max(m.end(), pos + 1)


def _colours_as_keyword(word: str, rules: list[dict], compile_: Callable[[str], Any]) -> bool:
    line = f"  {word} "
    for rule in rules:
        if "match" not in rule:
            continue
        for m in _matches(compile_(rule["match"]), line):
            for scope, group in _scopes(rule):
                if scope and scope.startswith(KEYWORD_SCOPES) and m.group(int(group)) == word:
                    return True
    return False


@pytest.fixture(params=sorted(ENGINES))
def compile_(request: pytest.FixtureRequest) -> Callable[[str], Any]:
    return ENGINES[request.param]()


def test_grammar_regexes_compile(compile_: Callable[[str], Any]) -> None:
    rules = list(_rules(_grammar()))
    assert len(rules) > 10
    for rule in rules:
        for key in ("match", "begin", "end"):
            if key in rule:
                compile_(rule[key])


def test_every_keyword_of_the_lark_grammar_is_coloured(compile_: Callable[[str], Any]) -> None:
    keywords = _keywords()
    assert {"robot_task", "module", "precondition", "emit", "abort"} <= keywords  # the list is read
    rules = list(_rules(_grammar()))
    missing = sorted(w for w in keywords if not _colours_as_keyword(w, rules, compile_))
    assert missing == []


def test_keywords_only_as_whole_words(compile_: Callable[[str], Any]) -> None:
    rules = list(_rules(_grammar()))
    assert not any(_colours_as_keyword(w, rules, compile_) for w in ("robot_tasks", "modules", "xin"))


def test_includes_resolve_and_scope_matches_package() -> None:
    grammar = _grammar()
    includes = re.findall(r'"include":\s*"#([^"]+)"', GRAMMAR.read_text())
    assert includes and all(name in grammar["repository"] for name in includes)
    package = json.loads((VSCODE / "package.json").read_text())
    [declared] = package["contributes"]["grammars"]
    assert declared["scopeName"] == grammar["scopeName"]
    assert (VSCODE / declared["path"]).resolve() == GRAMMAR
    [language] = package["contributes"]["languages"]
    assert json.loads((VSCODE / language["configuration"]).read_text())["comments"]["lineComment"] == "//"
    assert (VSCODE / package["main"]).is_file()
    assert package["contributes"]["configuration"]["properties"]["orc.server.command"]["default"] == ["orc", "lsp"]


@pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed: extension.js not parsed")
def test_extension_js_parses() -> None:
    subprocess.run(["node", "--check", str(VSCODE / "extension.js")], check=True, timeout=60)


def test_other_commands_do_not_import_pygls() -> None:
    code = "import sys, orc.cli.handlers; print('pygls' in sys.modules, 'lsprotocol' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                         cwd=ROOT, check=True)
    assert out.stdout.split() == ["False", "False"]
