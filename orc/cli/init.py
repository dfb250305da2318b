"""`orc init [DIR]`: a commented orc.toml listing one run per robot task of the specs found
under DIR (never overwriting an existing file, never writing through a link: `orc.toml` is
created with O_CREAT|O_EXCL|O_NOFOLLOW, so a dangling link there is refused, not followed)."""
from __future__ import annotations

import argparse
import contextlib
import errno
import os
import sys
from collections.abc import Sequence
from pathlib import Path

import tomli_w

from .. import terminal
from ..diagnostics import Severity
from ..files import NOFOLLOW
from ..pipeline import check_file, choose_task
from ..project.config import DEFAULT_DECIMATION, PROJECT_FILE, RUN_NAME

SKIP = {"goldens", "build", "runs", "generated", "node_modules", "__pycache__"}

HEAD = """\
# orc.toml: this project's golden-output suite (docs/testing.md). `orc test` runs every run
# below and compares it with goldens/<run>/; `orc test --update` records them.

[project]
root = "."                  # the project root: no `use` reads outside it
robots = {robots}      # robot library folders (inside the root), searched in order by a `use`
decimation = {decimation}             # keep every {decimation}th trace row in the goldens

# Tolerances per unit (from trace.json): a number passes when
# |new - golden| <= abs + rel * |golden|. `state`, `events` and the generated code are exact.
[tolerance]
rad = {{ abs = 1e-6, rel = 1e-6 }}
m = {{ abs = 1e-6, rel = 1e-6 }}
"N*m" = {{ abs = 1e-4, rel = 1e-6 }}
s = {{ abs = 1e-9, rel = 0 }}
default = {{ abs = 1e-6, rel = 1e-6 }}

# Where the goldens live ({{run}}: the run's name); `false` leaves a part out.
# [goldens]
# trace = "goldens/{{run}}/trace.csv"     # and events.csv beside it
# summary = "goldens/{{run}}/summary.json"
# code = "goldens/{{run}}/code"           # and code.sha256 beside it
"""

RUN = """
[run.{name}]
spec = {spec}
task = {task}
# set = ["MODULE.PARAM=VALUE"]      # --set overrides
# horizon = "10 s"                  # the longest run allowed
# until = "1 s"                     # compare the trace and events up to here only
# tolerance = {{ q1 = {{ abs = 1e-5 }} }}  # per column
"""


def toml_value(value: str) -> str:
    """`value` as a TOML value, escaped by tomli-w (json.dumps is not TOML: its surrogate-pair
    escapes of a character beyond U+FFFF are refused by TOML readers)."""
    return tomli_w.dumps({"v": value}).split("=", 1)[1].strip()


def _undecodable(path: str) -> bool:
    """A file name holding bytes that are not UTF-8 (Python's surrogate escapes)."""
    try:
        path.encode("utf-8")
    except UnicodeEncodeError:
        return True
    return False


def _unique(name: str, taken: set[str]) -> str:
    """A run name not yet used (two specs `a/move.rt`, `b/move.rt`: `move`, `move_2`)."""
    k, out = 2, name
    while out in taken:
        out, k = f"{name}_{k}", k + 1
    taken.add(out)
    return out


def find_runs(folder: Path, robots: Sequence[str] = ()) -> list[tuple[str, str, str]]:
    """(run name, spec relative to folder, task) for each robot task a spec declares itself;
    robots: the robot library folders the file will declare (relative to folder)."""
    out = []
    taken: set[str] = set()
    for spec in sorted(folder.rglob("*.rt")):
        rel = spec.relative_to(folder)
        if any(part in SKIP or part.startswith(".") for part in rel.parts[:-1]):
            continue
        if _undecodable(rel.as_posix()):
            continue  # no orc.toml (UTF-8) can name it
        with contextlib.chdir(folder):
            program, _, diagnostics = check_file(rel.as_posix(), (), ".", robots=robots)
        if any(d.severity is Severity.ERROR for d in diagnostics):
            continue
        own = [t for t in program.tasks if (folder / t.span.path).resolve() == spec.resolve()]
        for task in own:
            name = spec.stem if len(own) == 1 else f"{spec.stem}.{task.name}"
            if RUN_NAME.match(name) and choose_task(program, str(spec), task.name):
                out.append((_unique(name, taken), rel.as_posix(), task.name))
    return out


def project_text(folder: Path) -> tuple[str, int]:
    robots = sorted({p.parent.relative_to(folder).as_posix() for p in folder.rglob("*.robot")
                     if not any(s.startswith(".") for s in p.relative_to(folder).parts)})
    runs = find_runs(folder, robots)
    text = HEAD.format(robots=f"[{', '.join(toml_value(r) for r in robots)}]", decimation=DEFAULT_DECIMATION)
    for name, spec, task in runs:
        text += RUN.format(name=name, spec=toml_value(spec), task=toml_value(task))
    return text, len(runs)


def cmd_init(args: argparse.Namespace) -> int:
    if "\0" in str(args.folder):  # a usage error (exit 2), not a ValueError from the system
        print(terminal.field(f"orc: error: {str(args.folder)!r}: a path cannot hold a NUL character"),
              file=sys.stderr)
        return 2
    folder = Path(args.folder)
    if not folder.is_dir():
        return terminal.error(f"'{folder}' is not a folder")
    target = folder / PROJECT_FILE
    if os.path.lexists(target):  # a link too, dangling or not: never followed
        return terminal.error(f"'{target}' exists; it was left as it was")
    text, n = project_text(folder)
    if n == 0:
        return terminal.error(f"no spec under '{folder}' declares a robot task")
    why = _create(target, text)
    if why:
        return terminal.error(f"cannot write '{target}': {why}")
    print(terminal.field(f"orc: wrote {target} with {n} run(s); record the goldens with "
                         f"`orc test --update` and review them"))
    return 0


def _create(target: Path, text: str) -> str | None:
    """Create `target` holding `text`; the reason it could not be (None: written). Nothing is
    left behind on failure."""
    try:
        fd = os.open(target, os.O_WRONLY | os.O_CREAT | os.O_EXCL | NOFOLLOW, 0o666)
    except OSError as err:
        if err.errno in (errno.EEXIST, errno.ELOOP):
            return "it exists (or is a link); it was left as it was"
        return (err.strerror or type(err).__name__).lower()
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as err:
        target.unlink(missing_ok=True)
        return (err.strerror or type(err).__name__).lower()
    return None
