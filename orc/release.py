"""orc's version: in every build key and cache key, in `orc --version`, in the goldens a user
records (orc/project/runner.py) and in the language server's greeting. pyproject.toml carries
the same number (tests/test_api.py keeps the two equal)."""

__version__ = "0.1.0"
