"""The libFuzzer entry point every target of this folder shares (run as a script by
tests/fuzz_budget.py): `imports` loads the code to cover, instrumented when its module names
start with one of `include`; `before` and `after` run around it (what must be loaded without
instrumentation, what needs the loaded modules)."""
from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence


def fuzz_main(run_one: Callable[[bytes], None], imports: Callable[[], None], include: Sequence[str] = ("orc",),
              environ: dict[str, str] | None = None, before: Callable[[], None] | None = None,
              after: Callable[[], None] | None = None) -> None:
    import atheris

    os.environ.update(environ or {})
    if before is not None:
        before()
    with atheris.instrument_imports(include=list(include)):
        imports()
    if after is not None:
        after()
    atheris.Setup(sys.argv, run_one)
    atheris.Fuzz()
