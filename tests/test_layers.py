"""The package's imports follow the pipeline: no module imports a later stage, no two modules
import each other (directly or in a longer circle), and no private name crosses a module.

The order is written once, in docs/architecture.md (the `layers` block); this test reads it, so
the document and the code cannot disagree. Every import counts: at module level, inside a
function (a lazy import is still a dependency) and under TYPE_CHECKING.
"""
from __future__ import annotations

import ast
import functools
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
PACKAGE = REPO / "orc"


def layers() -> list[list[str]]:
    """The `layers` block of docs/architecture.md, lowest first: each line one layer, its paths
    (a module `orc/x.py` or a folder `orc/x/`; `orc/` is every root module not named elsewhere)."""
    text = (REPO / "docs" / "architecture.md").read_text(encoding="utf-8")
    block = re.search(r"```layers\n(.*?)```", text, re.S)
    assert block, "docs/architecture.md has no ```layers block"
    rows = [line.split("#")[0].split() for line in block.group(1).splitlines()]
    return [row for row in rows if row][::-1]  # written top (the CLI) down to the root services


def module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@functools.cache
def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def layer_of(name: str, order: list[list[str]]) -> int:
    """The index of the most specific path of `order` holding module `name` (`orc.x.y`)."""
    file = modules().get(name)
    path = file.relative_to(REPO).as_posix() if file else name.replace(".", "/") + ".py"
    best, depth = -1, -1
    for i, row in enumerate(order):
        for entry in row:
            if entry == "orc/":  # the root services: modules directly under orc/
                hit = path.count("/") == 1
            elif entry.endswith("/"):
                hit = path.startswith(entry)
            else:
                hit = path == entry
            if hit and len(entry) > depth:
                best, depth = i, len(entry)
    return best


def imports(name: str, path: Path, known: dict[str, Path]) -> list[tuple[str, int, list[str]]]:
    """(imported module, line, names taken) for every import of orc in a module."""
    is_package = path.name == "__init__.py"
    package = name.split(".") if is_package else name.split(".")[:-1]
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno, []) for a in node.names if a.name.split(".")[0] == "orc"]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package[: len(package) - node.level + 1] + ([base] if base else []))
            if base.split(".")[0] != "orc":
                continue
            for alias in node.names:  # `from pkg import module` imports the module
                sub = f"{base}.{alias.name}"
                if sub in known:
                    out.append((sub, node.lineno, []))
                else:
                    out.append((base, node.lineno, [alias.name]))
    return out


def graph() -> dict[str, list[tuple[str, int, list[str]]]]:
    known = modules()
    return {name: imports(name, path, known) for name, path in known.items()}


def test_the_layers_block_names_every_module_once():
    order = layers()
    unplaced = [m for m in modules() if layer_of(m, order) < 0]
    assert not unplaced, f"modules in no layer of docs/architecture.md: {unplaced}"
    entries = [e for row in order for e in row]
    assert len(entries) == len(set(entries)), "a path stands twice in the layers block"
    missing = [e for e in entries if e != "orc/" and not (REPO / e).exists()]
    assert not missing, f"the layers block names paths that do not exist: {missing}"


def upward_imports(order: list[list[str]]) -> list[str]:
    """Every import of the package from a layer of `order` to a higher one."""
    upward = []
    for name, deps in graph().items():
        here = layer_of(name, order)
        for dep, line, _ in deps:
            there = layer_of(dep, order)
            if there > here:
                upward.append(f"{name.replace('.', '/')}:{line} imports {dep} "
                              f"({' '.join(order[there])} is above {' '.join(order[here])})")
    return upward


def test_no_module_imports_a_later_stage():
    upward = upward_imports(layers())
    assert not upward, "imports against the pipeline's order:\n" + "\n".join(upward)


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                found.append(sorted(part))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def module_edges() -> dict[str, set[str]]:
    """Module -> modules it imports; a package's own __init__ is left out of its modules' edges
    (importing `orc.x.y` runs `orc/x/__init__.py` first, which is no dependency of design)."""
    return {name: {dep for dep, _, _ in deps if dep != name and not name.startswith(dep + ".")}
            for name, deps in graph().items()}


def test_no_import_circles():
    found = circles(module_edges())
    assert not found, "modules that import each other: " + "; ".join(" <-> ".join(c) for c in found)


def test_no_private_name_crosses_a_module():
    crossing = [f"{name.replace('.', '/')}:{line} takes {', '.join(n for n in names if n.startswith('_'))} from {dep}"
                for name, deps in graph().items() for dep, line, names in deps
                if any(n.startswith("_") and not n.startswith("__") for n in names)]
    assert not crossing, "private names imported across modules:\n" + "\n".join(crossing)


@pytest.mark.parametrize("edges, expected", [
    ({"a": {"b"}, "b": {"a"}}, [["a", "b"]]),
    ({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}, [["a", "b", "c"]]),
    ({"a": {"b"}, "b": set()}, []),
])
def test_the_circle_finder_finds_circles(edges, expected):
    assert circles(edges) == expected


def test_an_upward_import_is_reported():
    """The layer check itself can fail: with the commands placed below the root services, every
    command's import of a root module (orc/cli/check.py takes the pipeline, say) runs upward."""
    order = [["orc/cli/"], ["orc/"]]  # lowest first: orc/cli/ below the root modules
    assert layer_of("orc.terminal", order) == 1 and layer_of("orc.cli.check", order) == 0
    reported = upward_imports(order)
    assert any(line.startswith("orc/cli/check:") and "imports orc.pipeline" in line for line in reported)


def test_every_command_is_handled_in_the_cli_package():
    """The command table names, for each command, a handler of orc/cli/ that exists."""
    import importlib

    from orc.cli.handlers import _WHERE

    for command, (module, func) in _WHERE.items():
        assert module.startswith("orc.cli."), f"'orc {command}' is handled outside orc/cli/: {module}"
        assert callable(getattr(importlib.import_module(module), func, None)), f"{module}.{func} is missing"


def test_one_module_per_name():
    """No two modules of the package share a name (`__init__.py` aside): a name found in a
    traceback, a doc or a review says which file it is."""
    by_name: dict[str, list[str]] = {}
    for path in modules().values():
        if path.name != "__init__.py":
            by_name.setdefault(path.name, []).append(path.relative_to(REPO).as_posix())
    shared = {name: paths for name, paths in by_name.items() if len(paths) > 1}
    assert not shared, f"modules sharing a name: {shared}"
