"""Progress of long steps (a C++ build, a batch of runs): a tqdm line on the terminal, nothing when piped.

Shown only when the process's real standard error is a terminal (not `TERM=dumb`): a log, a
pipe or a CI job gets no progress text. tqdm writes carriage returns, which orc's guarded
streams (orc/terminal.py guard) would print as `\\x0d`, so it writes to the unguarded
`sys.__stderr__`; the label goes through terminal.field like every text orc prints.
"""
from __future__ import annotations

import os
import shutil
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, TextIO

from . import terminal

REFRESH_S = 0.5  # s between two redraws of a step of unknown length


def _stream() -> TextIO | None:
    return sys.__stderr__


def wanted(stream: TextIO | None = None) -> bool:
    """True when progress would reach a person: a terminal that is not `TERM=dumb`."""
    stream = stream or _stream()
    try:
        tty = stream is not None and stream.isatty()
    except (ValueError, OSError):  # a closed stream
        return False
    return tty and os.environ.get("TERM") != "dumb"


@contextmanager
def elapsed(label: str, enabled: bool = True) -> Iterator[None]:
    """While the body runs, `label  0:12` counts the seconds on the terminal; the line is cleared
    at the end. Nothing at all when `enabled` is false or progress is not wanted."""
    stream = _stream()
    if not (enabled and wanted(stream)):
        yield
        return
    from tqdm import tqdm  # loaded only when a terminal will show it

    width = shutil.get_terminal_size().columns  # 80 when the terminal tells no size
    bar = tqdm(total=None, desc=terminal.field(label), bar_format="{desc} {elapsed}", file=stream,
               leave=False, ncols=width)
    stop = threading.Event()

    def redraw() -> None:  # a build reports no steps: the clock is the progress
        while not stop.wait(REFRESH_S):
            bar.refresh()

    ticker = threading.Thread(target=redraw, name="orc-progress", daemon=True)
    ticker.start()
    try:
        yield
    finally:
        stop.set()
        ticker.join()
        bar.close()


def counter(total: int, unit: str) -> Any:
    """A tqdm bar counting `total` items of `unit` (a batch of runs) on the terminal; a disabled
    one (update/close do nothing) when progress is not wanted."""
    from tqdm import tqdm

    stream = _stream()
    return tqdm(total=total, unit=unit, file=stream, disable=not wanted(stream), leave=False)
