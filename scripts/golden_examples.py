"""Rewrites the goldens of the example project of docs/testing.md (examples/golden_suite/goldens/)
with `orc test --update`; review with `git diff`."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from orc.cli.arguments import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main(["test", "--update", str(ROOT / "examples" / "golden_suite")]))
