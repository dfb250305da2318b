"""Shared helpers of the parameter studies (scripts/study_*.py, docs/studies.md).

Each study runs `orc run SPEC [--task T] --set M.P=V ... -o runs/studies/<study>/<label>
--quiet` one run at a time (the build is cached by content hash, so a rerun only simulates),
reads `summary.json` and `trace.csv`, and prints markdown tables. `--write-docs` replaces the
study's generated block of docs/studies.md; numbers are never typed by hand.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import re
import subprocess
import sys
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "runs" / "studies"
DOCS = ROOT / "docs" / "studies.md"
PNG_DIR = ROOT / "docs" / "studies"
# --reuse: take the results of a previous run with the same command from runs/studies (no orc
# call; for replotting or reformatting while the tree or the cache is in flux)
REUSE = False
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from sim_runs import EXPERIMENTS  # noqa: E402, F401  (re-exported: the one list of the seven experiments)


# ---------------------------------------------------------------------------------------
# running orc
@dataclass
class Run:
    label: str
    out: Path
    cmd: list[str]
    summary: dict[str, Any]
    _trace: dict[str, list] | None = field(default=None, repr=False)

    @property
    def trace(self) -> dict[str, list]:
        if self._trace is None:
            self._trace = read_trace(self.out / "trace.csv")
        return self._trace

    # derived numbers used by every study
    @property
    def peak_qd(self) -> float:
        return max(self.summary["max_qd"])

    @property
    def peak_joint(self) -> int:
        qd = self.summary["max_qd"]
        return qd.index(max(qd)) + 1

    @property
    def peak_tau(self) -> float:
        return max(self.summary["max_tau"])


def orc_run(spec: str, label: str, study: str, sets: Sequence[str] = (), task: str | None = None,
            verbose: bool = True, retries: int = 2, options: Sequence[str] = ()) -> Run:
    """One `orc run` (blocking; a failure raises with orc's stderr). options: more of its
    options (`--timed`)."""
    out = RUNS / study / label
    cmd = [sys.executable, "-m", "orc", "run", spec, "-o", str(out.relative_to(ROOT)), "--quiet", *options]
    if task:
        cmd += ["--task", task]
    for s in sets:
        cmd += ["--set", s]
    shown = ["orc"] + [c if " " not in c else f'"{c}"' for c in cmd[3:]]
    stamp = out / "command.txt"
    if REUSE and stamp.is_file() and stamp.read_text() == " ".join(shown) + "\n" \
            and (out / "summary.json").is_file():
        return Run(label, out, shown, json.loads((out / "summary.json").read_text()))
    t0 = time.monotonic()
    for attempt in range(retries + 1):
        proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        if proc.returncode == 0:
            break
        if attempt == retries:
            raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
        # the working tree is shared: a module template may be half edited; try again later
        print(f"  {label}: orc run failed ({proc.stderr.strip().splitlines()[-1:]}), retrying",
              file=sys.stderr, flush=True)
        time.sleep(30)
    summary = json.loads((out / "summary.json").read_text())
    if verbose:
        print(f"  [{time.monotonic() - t0:5.1f} s] {label}: {summary['end_reason']}", file=sys.stderr,
              flush=True)
    stamp.write_text(" ".join(shown) + "\n")
    return Run(label, out, shown, summary)


def read_trace(path: Path) -> dict[str, list]:
    """trace.csv as columns: numbers as floats, `state`/`events` as strings."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols: dict[str, list] = {k: [] for k in (rows[0].keys() if rows else [])}
    for r in rows:
        for k, v in r.items():
            cols[k].append(v if k in ("state", "events") else float(v))
    return cols


def event_times(trace: dict[str, list], event: str) -> list[float]:
    """Instants (s) whose `events` cell contains `event` as a word."""
    return [t for t, ev in zip(trace["t"], trace["events"]) if event in ev.split()]


# ---------------------------------------------------------------------------------------
# analysis helpers (pure; tested on synthetic data by tests/test_study_common.py)
def pareto_front(points: Sequence[tuple[float, float]]) -> list[int]:
    """Indices of the non-dominated points when both coordinates are to be minimised, sorted by
    the first coordinate. A point is dominated if another is <= in both and < in one. Equal
    points are all kept. Non-finite points are never on the front."""
    idx = [i for i, (a, b) in enumerate(points) if math.isfinite(a) and math.isfinite(b)]
    front = []
    for i in idx:
        ai, bi = points[i]
        dominated = any((points[j][0] <= ai and points[j][1] <= bi)
                        and (points[j][0] < ai or points[j][1] < bi) for j in idx if j != i)
        if not dominated:
            front.append(i)
    return sorted(front, key=lambda i: (points[i][0], points[i][1]))


def crossing_threshold(values: Sequence[float], index: int) -> float:
    """A threshold thr with values[index] < thr < min(values[:index]): a `value < thr` observer
    fires first at `index`. Midpoint of the two (raises if no such threshold exists)."""
    if index <= 0 or index >= len(values):
        raise ValueError("the crossing must have a predecessor")
    before = min(values[:index])
    if not values[index] < before:
        raise ValueError(f"no threshold fires first at index {index}: {values[index]} >= {before}")
    return 0.5 * (values[index] + before)


def max_abs_error(t_run: Sequence[float], xyz_run: Sequence[Sequence[float]],
                  ref: dict[int, tuple[float, float, float]]) -> tuple[float, float, int]:
    """(max, final, n) of |x(t) - x_ref(t)| over the instants of the run found in ref (keyed
    by integer microseconds)."""
    errs = []
    for t, p in zip(t_run, xyz_run):
        key = round(t * 1e6)
        if key in ref:
            errs.append(math.dist(p, ref[key]))
    if not errs:
        return math.nan, math.nan, 0
    return max(errs), errs[-1], len(errs)


# ---------------------------------------------------------------------------------------
# formatting
def fmt(x: Any, nd: int = 2) -> str:
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    if isinstance(x, float) and not math.isfinite(x):
        return "-"
    return f"{x:.{nd}f}"


def fmt_g(x: float) -> str:
    """Compact parameter value: 0, 0.0001, 0.009, 0.05."""
    return "0" if x == 0 else f"{x:g}"


def md_table(head: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for r in rows:
        if len(r) != len(head):
            raise ValueError(f"row of {len(r)} cells for {len(head)} columns")
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out)


def replace_block(text: str, name: str, body: str) -> str:
    """Replace what lies between `<!-- BEGIN name -->` and `<!-- END name -->` (markers kept)."""
    pat = re.compile(rf"(<!-- BEGIN {re.escape(name)} -->\n).*?(<!-- END {re.escape(name)} -->)", re.S)
    if not pat.search(text):
        raise ValueError(f"no block '{name}' in the document")
    return pat.sub(lambda m: m.group(1) + body.rstrip("\n") + "\n" + m.group(2), text, count=1)


def write_docs_block(name: str, body: str) -> None:
    DOCS.write_text(replace_block(DOCS.read_text(), name, body))
    print(f"wrote block '{name}' of {DOCS.relative_to(ROOT)}", file=sys.stderr)


def save_png(fig: Any, name: str, dpi: int = 80) -> Path:
    PNG_DIR.mkdir(parents=True, exist_ok=True)
    path = PNG_DIR / name
    fig.savefig(path, dpi=dpi)
    size = path.stat().st_size
    print(f"wrote {path.relative_to(ROOT)} ({size // 1024} KB)", file=sys.stderr)
    return path


def mm(x: float) -> str:
    return fmt(1e3 * x, 1)


def study_args(doc: str | None, extra: Any = None) -> argparse.Namespace:
    """The options every study script takes; `extra(parser)` adds its own. Sets REUSE."""
    global REUSE
    ap = argparse.ArgumentParser(description=(doc or "").split("\n")[0])
    if extra is not None:
        extra(ap)
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse the results in runs/studies of the same commands (no orc run)")
    args = ap.parse_args()
    REUSE = args.reuse
    return args


def publish(args: argparse.Namespace, block: str, text: str, plot: Any) -> None:
    """Print a study's text, plot it unless --no-plots, refresh its docs block on --write-docs."""
    print(text)
    if not args.no_plots:
        plot()
    if args.write_docs:
        write_docs_block(block, text)
