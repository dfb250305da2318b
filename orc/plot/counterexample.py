"""A counterexample of `orc verify` drawn as a timeline (PNG): instants left to right, one row
per signal (the inputs present at an instant above the line, what the automaton emitted below),
a filled cell where the signal is present. The same instants as the text `orc verify` prints."""
from __future__ import annotations

import textwrap
from pathlib import Path

from ..esterel.verify import Check

CELL = 0.8  # width of a present cell, in instants


def signal_rows(check: Check) -> list[tuple[str, str]]:
    """(kind, name) of each row, top to bottom: inputs then outputs, each in order of first use."""
    inputs = list(dict.fromkeys(n for p, _ in check.steps for n in p))
    outputs = list(dict.fromkeys(n for _, o in check.steps for n in o))
    return [("input", n) for n in inputs] + [("output", n) for n in outputs]


def draw_counterexample(check: Check, title: str, path: Path):  # -> matplotlib Figure
    """Writes `path` (PNG) and returns the figure (tests read its cells back)."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    from . import mpl  # noqa: F401  (no mathtext: orc/plot/mpl.py)

    rows = signal_rows(check)
    n = len(check.steps)
    fig = Figure(figsize=(5.5 + 0.9 * n, 1.6 + 0.32 * len(rows)), dpi=100)  # inches
    ax = fig.add_subplot()
    for y, (kind, name) in enumerate(rows):
        for x, (present, emitted) in enumerate(check.steps):
            if name in (present if kind == "input" else emitted):
                ax.add_patch(Rectangle((x - CELL / 2, y - 0.35), CELL, 0.7, gid=f"{kind}:{name}@{x}",
                                       color="tab:blue" if kind == "input" else "tab:red"))
    inputs = sum(kind == "input" for kind, _ in rows)
    if 0 < inputs < len(rows):
        ax.axhline(inputs - 0.5, color="black", linewidth=0.8)
    ax.set_xlim(-0.6, max(n, 1) - 0.4)
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_xticks(range(n))
    ax.set_yticks(range(len(rows)), [f"{'in' if k == 'input' else 'out'}  {name}" for k, name in rows])
    ax.set_xlabel("instant")
    ax.set_title(textwrap.fill(f"{title}: {check.name}: {check.message}", 60), fontsize=9, loc="left")
    ax.grid(axis="x", linewidth=0.3)
    fig.tight_layout()
    tmp = path.with_name(path.name + ".tmp")
    fig.savefig(tmp, format="png")
    tmp.replace(path)  # whole: an existing picture is replaced only by a complete one
    return fig
