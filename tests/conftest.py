"""The test run's own report: tables that tests record (record_property("orc_table", text)) are
printed after the summary, so that CI's log shows what was compared (tests/test_portable_output.py)."""
from __future__ import annotations


def pytest_terminal_summary(terminalreporter, exitstatus, config) -> None:  # noqa: ARG001
    tables = [value for report in terminalreporter.stats.get("passed", []) + terminalreporter.stats.get("failed", [])
              for name, value in getattr(report, "user_properties", []) if name == "orc_table"]
    for text in tables:
        terminalreporter.write_sep("-", text.splitlines()[0])
        terminalreporter.write_line("\n".join(text.splitlines()[1:]))
