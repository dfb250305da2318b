"""Prints, as JSON, the sha256 of every file `orc compile` generates for every task and procedure
of every spec of the repository (specs/, tests/specs/, examples/), compiled from the folder this
script lies in (a copy of the repository, a fresh clone: the orc package beside it is the one
imported). tests/test_portable_output.py runs it under several numeric environments (BLAS kernels
and threads, numpy's CPU dispatch, another folder and user) and compares the outputs byte for byte.

    python tests/portable_digest.py [--forbid TEXT]...

{"orc": the orc package's folder, "files": {"SPEC:TASK:FILE": sha256 | "error: ..."},
 "forbidden": ["SPEC:TASK:FILE contains TEXT", ...]}
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

SPEC_FOLDERS = ("specs", "tests/specs", "examples")


def spec_paths() -> list[str]:
    """Every .rt of the repository, relative to its root (the banners name them so)."""
    found = [p.relative_to(ROOT).as_posix() for folder in SPEC_FOLDERS for p in (ROOT / folder).rglob("*.rt")]
    return sorted(found)


def own_units(program, path: str) -> list[str]:
    """The tasks and procedures the file itself declares (not those of its `use`s)."""
    mine = Path(path).resolve()
    names = [t.name for t in program.tasks if Path(t.span.path).resolve() == mine]
    return names + [p.name for p in program.procedures if Path(p.span.path).resolve() == mine]


def digest_spec(path: str, forbid: list[str]) -> tuple[dict[str, str], list[str]]:
    from orc.diagnostics import CompileError
    from orc.pipeline import checked_file, compile_checked

    out: dict[str, str] = {}
    found: list[str] = []
    try:
        program, sources, diags = checked_file(path, (), None, None, ())
    except CompileError as err:  # a spec of the diagnostics' kind: its messages are the output
        text = "\n".join(d.message for d in err.diagnostics)
        return {f"{path}:-:diagnostics": hashlib.sha256(text.encode()).hexdigest()}, found
    for name in own_units(program, path):
        try:
            files = compile_checked(program, sources, diags, path, name, False).files
        except Exception as err:  # noqa: BLE001 - a task that cannot be generated alone: its message
            out[f"{path}:{name}:-"] = f"error: {type(err).__name__}: {err}"
            continue
        for file, text in sorted(files.items()):
            key = f"{path}:{name}:{file}"
            out[key] = hashlib.sha256(text.encode()).hexdigest()
            found += [f"{key} contains {t!r}" for t in forbid if t and t in text]
    return out, found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--forbid", action="append", default=[], help="text no generated file may hold")
    args = parser.parse_args()
    os.chdir(ROOT)  # spec paths relative to the repository, as the goldens have them
    files: dict[str, str] = {}
    forbidden: list[str] = []
    for path in spec_paths():
        digests, found = digest_spec(path, args.forbid)
        files.update(digests)
        forbidden += found
    import orc

    json.dump({"orc": str(Path(orc.__file__).resolve().parent), "files": files, "forbidden": forbidden},
              sys.stdout, sort_keys=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
