"""Reading and writing a run's goldens without ever reaching outside them (a name, a
link or a layout that points elsewhere is refused; docs/testing.md, "What a golden holds").

Every path is checked before it is read or written: it lies lexically inside the project's
folder (the layouts' syntax ensures it, orc/project/layout.py) and no part of it below that
folder is a symbolic link, so nothing is read, written or removed through a link (a link is
refused, its target left alone). A code golden's folder is orc's only as far as its manifest
goes: `code.sha256` lists the files orc wrote (as `sha256sum` does), `--update` removes only
files that the previous manifest listed, and any other file in the folder is the user's, left
where it is and not compared. Files are written to an exclusively created temporary file then
renamed: a user's file is never clobbered by the temporary, and a reader never sees half a file.
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import stat
from pathlib import Path
from typing import Any

from ..files import ReadError, read_text_file
from .layout import relative_to

GOLDEN_LIMIT = 1024 * 1024 * 1024  # bytes of one golden file
SMALL_LIMIT = 1024 * 1024  # bytes of a manifest, a version file
SUMMARY_LIMIT = 16 * 1024 * 1024  # bytes of a summary (orc's are a few kB: per joint, per event)
MANIFEST_LIMIT = 100_000  # files listed in a code manifest
INT_DIGITS = 30  # digits of an integer in a golden JSON (a count; more is not orc's)
REMOVED = " (removed)"  # after a name record() returns: the file was removed, not written
_LINE = re.compile(r"([0-9a-f]{64})  (.+)\Z")
_TMP = ".orc-tmp"  # orc's own temporary names: `.<name>.orc-tmp-<pid>-<n>`, created exclusively


class GoldenError(ReadError):
    """A golden that cannot be read or written where it is (message: the file and why)."""


def shown(base: Path, p: Path) -> str:
    return relative_to(base, p) or str(p)


def check_path(base: Path, target: Path) -> None:
    """GoldenError unless `target` lies inside `base` and no existing part of it below `base`
    is a symbolic link (the folders on the way, the target itself)."""
    rel = relative_to(base, target)
    if rel is None or rel == ".":
        raise GoldenError(f"'{target}' is not inside the project folder '{base}'")
    here = base
    for part in rel.split("/"):
        here = here / part
        try:
            st = os.lstat(here)
        except FileNotFoundError:
            return
        except OSError as err:
            raise GoldenError(f"'{shown(base, here)}': {err.strerror or err}") from None
        if stat.S_ISLNK(st.st_mode):
            raise GoldenError(f"'{shown(base, here)}' is a symbolic link: orc reads and writes goldens "
                              "only in real folders (remove the link; its target is left alone)")
        if here != target and not stat.S_ISDIR(st.st_mode):
            raise GoldenError(f"'{shown(base, here)}' is not a folder")


def check_file(base: Path, p: Path) -> bool:
    """check_path, and `p` a regular file if it exists; whether it exists."""
    check_path(base, p)
    try:
        st = os.lstat(p)
    except FileNotFoundError:
        return False
    if not stat.S_ISREG(st.st_mode):
        raise GoldenError(f"'{shown(base, p)}' is not a regular file")
    return True


def read(base: Path, p: Path, limit: int = GOLDEN_LIMIT) -> str:
    """A golden's text; GoldenError for a link, a pipe, a device, a folder, a file too large or
    not UTF-8 (orc/files.py read_text_file refuses them before reading)."""
    check_path(base, p)
    try:
        return read_text_file(str(p), limit)
    except ReadError as err:
        raise GoldenError(f"'{shown(base, p)}': {err}") from None


def _bounded_int(digits: str) -> int:
    if len(digits.lstrip("-")) > INT_DIGITS:
        raise ValueError(f"an integer of {len(digits.lstrip('-'))} digits (at most {INT_DIGITS})")
    return int(digits)


def _no_constant(name: str) -> float:
    raise ValueError(f"'{name}' is not JSON (orc writes a number that is not finite as null)")


def read_json(base: Path, p: Path) -> dict[str, Any]:
    """A golden JSON object; GoldenError for anything else (a list, null, a string, a 400-digit
    integer, NaN or Infinity, a file past SUMMARY_LIMIT, text not UTF-8, nesting deeper than
    Python recurses) instead of a traceback further on."""
    text = read(base, p, SUMMARY_LIMIT)
    try:
        data = json.loads(text, parse_int=_bounded_int, parse_constant=_no_constant)
    except RecursionError:
        raise GoldenError(f"'{shown(base, p)}': nested too deeply") from None
    except ValueError as err:
        raise GoldenError(f"'{shown(base, p)}': not a summary: {err}") from None
    if not isinstance(data, dict):
        raise GoldenError(f"'{shown(base, p)}': not a summary: a JSON {_kind(data)}, not an object")
    return data


def _kind(value: Any) -> str:
    return {list: "array", str: "string", bool: "boolean", type(None): "null"}.get(type(value), "number")


def write(base: Path, p: Path, text: str) -> bool:
    """Write `text` to `p` (checked: check_path) unless it holds it already; True when written."""
    if check_file(base, p) and read(base, p) == text:
        return False
    _make_folders(base, p.parent)
    tmp = p.with_name(f".{p.name[:200]}{_TMP}-{os.getpid()}-{os.urandom(4).hex()}")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0), 0o644)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, p)  # rename: a link at `p` would be replaced, never followed (none: checked)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return True


def _make_folders(base: Path, folder: Path) -> None:
    """mkdir each missing part of `folder`, checking again that none became a link."""
    rel = relative_to(base, folder)
    here = base
    for part in ([] if rel in (None, ".") else rel.split("/")):
        here = here / part
        with contextlib.suppress(FileExistsError):
            os.mkdir(here)
        check_path(base, here)


def manifest(files: dict[str, str]) -> str:
    """`code.sha256`: one `<sha256>  <name>` line per file (`sha256sum -c` checks it in the folder)."""
    return "".join(f"{hashlib.sha256(text.encode()).hexdigest()}  {name}\n"
                   for name, text in sorted(files.items()))


def listed(base: Path, p: Path) -> list[str] | None:
    """The names a code manifest lists (None: none recorded, or one of orc before manifests:
    a bare content hash); only relative names inside the folder are taken."""
    try:
        os.lstat(p)
    except OSError:
        return None
    lines = read(base, p, SMALL_LIMIT * 16).splitlines()
    names = [m.group(2) for line in lines[:MANIFEST_LIMIT] if (m := _LINE.match(line))]
    if not names:
        return None
    return [n for n in names if _inside_name(n)]


def _inside_name(name: str) -> bool:
    parts = name.split("/")
    return "\0" not in name and not name.startswith("/") and all(p not in ("", ".", "..") for p in parts)


def legacy_names(base: Path, folder: Path, prefix: str) -> list[str]:
    """The regular files under `folder/prefix` (links not followed): what an orc before the
    manifest recorded there and now leaves out (its runtime headers), removed on --update."""
    top = folder / prefix
    check_path(base, top)
    out = []
    for here, _dirs, names in os.walk(top, followlinks=False):
        for n in names:
            p = Path(here) / n
            if stat.S_ISREG(os.lstat(p).st_mode):
                out.append(p.relative_to(folder).as_posix())
    return sorted(out)


def read_code(base: Path, folder: Path, names: list[str]) -> dict[str, str]:
    """The listed files of a code golden that exist (a listed file removed: 'only new')."""
    out = {}
    for name in names:
        p = folder / name
        check_path(base, p)
        if os.path.lexists(p):
            out[name] = read(base, p)
    return out


def write_code(base: Path, folder: Path, files: dict[str, str], previous: list[str]) -> list[str]:
    """Write the files under `folder`, remove those of `previous` no longer generated (regular
    files only, each checked), and the folders that leaves empty; the names written or removed."""
    for name in list(files) + previous:
        if not _inside_name(name):
            raise GoldenError(f"'{name}' is not a file name inside the code folder")
        (check_file if name in files else check_path)(base, folder / name)
    changed = [name for name, text in files.items() if write(base, folder / name, text)]
    for name in sorted(set(previous) - set(files)):
        p = folder / name
        check_path(base, p)
        with contextlib.suppress(FileNotFoundError):
            if stat.S_ISREG(os.lstat(p).st_mode):
                os.unlink(p)
                changed.append(name + REMOVED)
                _remove_empty(folder, p.parent)
    return changed


def _remove_empty(folder: Path, d: Path) -> None:
    """rmdir `d` and its parents up to `folder` (excluded) while empty (rmdir refuses otherwise)."""
    while d != folder and folder in d.parents:
        try:
            os.rmdir(d)
        except OSError:
            return
        d = d.parent
