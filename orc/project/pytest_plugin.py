"""The pytest plugin (entry point `orc` of pyproject.toml's `[project.entry-points.pytest11]`):
every file named `orc.toml` that pytest visits becomes a collector whose items are its runs,
compared with their goldens exactly as `orc test` does (orc/project/runner.py), failing with
the same messages. `pytest --orc-update` records the goldens instead.

When it is active: pytest visits the files under its arguments (default: the rootdir, or the
ini file's `testpaths`), so `pytest` in a project with an orc.toml at its top collects its
runs, while a repository whose `testpaths` does not hold an orc.toml (orc's own: `tests/`) sees
no change. `pytest -p no:orc` turns it off. Everything orc is imported when an orc.toml is
found, so the plugin costs nothing elsewhere.
"""
from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import pytest

PROJECT_FILE = "orc.toml"  # orc.project.config.PROJECT_FILE, not imported: keep startup light


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.getgroup("orc").addoption(
        "--orc-update", action="store_true", default=False,
        help="orc: record the goldens of the orc.toml runs instead of comparing (orc test --update)")


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> pytest.Collector | None:
    if file_path.name == PROJECT_FILE:
        return OrcProject.from_parent(parent, path=file_path)
    return None


class OrcDifference(Exception):
    """A run differs from its goldens (args[0]: the lines to show)."""


class OrcProject(pytest.File):
    def collect(self) -> Any:
        from ..diagnostics import render_all
        from .config import ProjectError, load_project

        try:
            project = load_project(self.path)
        except ProjectError as err:
            raise self.CollectError(render_all(err.diagnostics, err.sources)) from None
        for run in project.runs:
            yield OrcRun.from_parent(self, name=run.name, project=project, run=run)


class OrcRun(pytest.Item):
    def __init__(self, *, project: Any, run: Any, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.project, self.run = project, run
        # pytest-lsp 1.0's runtest wrapper returns without yielding for items lacking funcargs
        self.funcargs: dict[str, Any] = {}

    def runtest(self) -> None:
        from .golden_store import GoldenError
        from .runner import check, compile_run, record, simulate_run

        update = self.config.getoption("orc_update")
        with tempfile.TemporaryDirectory(prefix="orc-test-") as work:
            outcome = simulate_run(compile_run(self.project, self.run), Path(work))
            diffs = check(self.project, outcome, update)
            if update and not outcome.error:
                try:
                    record(self.project, outcome)
                except GoldenError as err:  # a path not the project's to write: nothing written
                    raise OrcDifference(f"cannot record the goldens: {err}") from None
                return
        if diffs:
            raise OrcDifference("\n".join(f"{d.file}: {d.message}" for d in diffs))

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> Any:
        if isinstance(excinfo.value, OrcDifference):
            return f"run {self.name} differs from its goldens:\n{excinfo.value.args[0]}\n" \
                   "(`orc test --update` or `pytest --orc-update` records them; review the diff)"
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[Path, int | None, str]:
        return self.path, None, f"orc run {self.name} ({self.run.spec})"
