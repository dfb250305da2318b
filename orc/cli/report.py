"""`orc report SPEC [--compare M.P=V]... [-o DIR]`: run the task (and once more with the
overrides of --compare), then write one self-contained HTML page per run (orc/plot/report_page.py).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from .. import terminal
from ..plot.report_page import RunPage, page_html


def _run_one(args: argparse.Namespace, name: str, sets: list[str], out: Path) -> RunPage | int:
    from ..sim.build import BuildError, build
    from ..sim.simulate import RunError, simulate
    from .compile import compile_args

    run_args = argparse.Namespace(**{**vars(args), "set": sets, "root": None, "horizon": None})
    compiled = compile_args(run_args)
    if isinstance(compiled, int):
        return compiled
    try:
        binary, _ = build(compiled.files)
        simulate(binary, out / name, quiet=True, t_max=args.t_max)
    except BuildError as err:
        return terminal.error(f"the generated code did not build: {str(err)[:2000]}")
    except RunError as err:
        return terminal.error(f"run '{name}': {err}")
    except OSError as err:  # the output folder: read-only, full
        return terminal.error(f"cannot write the run '{name}' in '{terminal.field(str(out))}': {err.strerror or err}")
    return RunPage(name, compiled, out / name, sets)


def run_report(args: argparse.Namespace) -> int:
    from ..plot.runs import RunDirError
    from ..plot.save import write_atomic
    from .compile import spec_stem

    out = Path(args.output or Path("runs") / spec_stem(args.file) / "report")
    if out.exists() and not out.is_dir():  # said before anything is built
        return terminal.error(f"-o {terminal.field(str(out))}: is not a folder (the report writes its pages into it)")
    wanted = [("run", list(args.set))] + ([("compare", list(args.set) + list(args.compare))] if args.compare else [])
    pages = []
    for name, sets in wanted:
        page = _run_one(args, name, sets, out)
        if isinstance(page, int):
            return page
        pages.append(page)
    try:
        for i, page in enumerate(pages):
            path = write_atomic(out / f"{page.name}.html", page_html(pages, i).encode())
            print(f"orc: wrote {terminal.field(str(path))}")
    except OSError as err:
        return terminal.error(f"cannot write the report in '{terminal.field(str(out))}': {err.strerror or err}")
    except RunDirError as err:  # a run's files read back do not describe one run
        return terminal.error(str(err))
    return 0
