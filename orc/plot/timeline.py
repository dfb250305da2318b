"""The automaton's states as coloured spans and the events as marks on the time axis of a run."""
from __future__ import annotations

import io

from matplotlib.figure import Figure

from . import mpl  # noqa: F401  (no mathtext: orc/plot/mpl.py)
from .figures import COLOURS, DPI
from .runs import Run


def timeline_figure(run: Run) -> Figure:
    t = [float(x) for x in run.trace["t"]]
    states = [str(s) for s in run.trace.get("state", [""] * len(t))]
    events = [str(e) for e in run.trace.get("events", [""] * len(t))]
    fig = Figure(figsize=(9, 2.6), dpi=DPI, layout="constrained")
    ax = fig.add_subplot()
    names = list(dict.fromkeys(states))
    start = 0
    for i in range(1, len(t) + 1):  # one span per run of equal states
        if i == len(t) or states[i] != states[start]:
            colour = COLOURS[names.index(states[start]) % len(COLOURS)]
            ax.axvspan(t[start], t[min(i, len(t) - 1)], ymin=0.0, ymax=0.3, color=colour, alpha=0.5,
                       label=f"state {states[start]}" if states[start] not in states[:start] else None)
            start = i
    marks = [(t[i], e) for i, e in enumerate(events) if e]
    for k, (when, text) in enumerate(marks):
        ax.axvline(when, ymin=0.3, ymax=1.0, color="k", linewidth=0.8)
        late = when > (t[0] + t[-1]) / 2  # right of the middle: the text ends at the mark
        ax.text(when, 0.4 + 0.18 * (k % 3), f" {text} ", fontsize=7, ha="right" if late else "left", va="bottom")
    ax.set_ylim(0, 1)
    ax.set_yticks([])
    ax.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1)
    ax.set_xlabel(run.label_of("t"))
    ax.set_title(f"{run.title()}: states and events", fontsize=10)
    ax.legend(fontsize=7, loc="upper right")
    return fig


def timeline_png(run: Run) -> bytes:
    buf = io.BytesIO()
    timeline_figure(run).savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()
