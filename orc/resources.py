"""Where orc's own data lives: the grammar, the templates and the robot library.

The single place that knows the layout. In a checkout (or an editable install) the data are the
folders at the top of the repository (`grammar/`, `templates/`, `specs/robots/`), kept there
because the layout shows the pipeline. A wheel ships the same folders inside the package as
`orc/_data/...` (setup.py maps them), so an installed orc never looks outside its package.
"""
from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_SHIPPED = _PACKAGE / "_data"

if _SHIPPED.is_dir():  # an installed wheel
    GRAMMAR = _SHIPPED / "grammar"
    TEMPLATES = _SHIPPED / "templates"
    ROBOTS = _SHIPPED / "robots"
else:  # a checkout: the folders at the top of the repository
    GRAMMAR = _PACKAGE.parent / "grammar"
    TEMPLATES = _PACKAGE.parent / "templates"
    ROBOTS = _PACKAGE.parent / "specs" / "robots"

# `use "orc:NAME/FILE"` reads FILE from library NAME (orc/syntax/loader.py)
LIBRARIES: dict[str, Path] = {"robots": ROBOTS}
