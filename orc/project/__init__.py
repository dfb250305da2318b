"""Golden-output suites of users' projects (docs/testing.md): `orc.toml` (config), running and
recording (runner), comparing (compare), `orc test` / `orc init` (cli, init), reports (report)
and the pytest plugin (pytest_plugin)."""
