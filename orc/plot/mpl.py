"""matplotlib as orc uses it, configured on import by every module that draws: the Agg renderer
(no display), SVG ids from a fixed salt (the same bytes each time), and no mathtext, so that text
from a spec, a path or a folder name (`a$\\frac$b.rt`, a run folder `r$x$`) is drawn as it is
written instead of being parsed as TeX (an unbalanced `\\frac` raised ValueError in every plot).
Control characters are replaced before they reach a figure (`figure_text`)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # before any canvas is made: no display, no GUI toolkit
matplotlib.rcParams["svg.hashsalt"] = "orc"
matplotlib.rcParams["text.parse_math"] = False  # every text drawn literally: `$` is a dollar


def figure_text(text: str) -> str:
    """One line of text for a figure: control characters as `\\xNN` (the font has no glyph
    for them; a backslash stays one, mathtext being off)."""
    return "".join(c if c.isprintable() else f"\\x{ord(c):02x}" if ord(c) < 0x100 else f"\\u{ord(c):04x}"
                   for c in text)
