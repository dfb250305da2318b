"""The build cache's entries, which verify themselves, and what `orc cache clean` may remove.

The cache is the user's, shared by every working folder: `$ORC_CACHE_DIR`, else
`$XDG_CACHE_HOME/orc`, else `~/.cache/orc` (docs/simulation.md, "Build cache").

An entry `<cache>/<key>/` holds the generated sources, the `task` binary and `manifest.json`:
the key, the sha256 and size of the binary and the sha256 of the sources as built. Before an
entry is reused, its manifest must name its own key (an entry copied or moved under another
key is refused) and the binary must have the recorded size and checksum (a truncated, empty or
swapped binary is refused). A refused entry is reported once (`orc: warning: ...`), moved
aside and rebuilt; so is a binary that is not executable (`chmod -x`). The entries of the
precompiled part (orc/sim/precompiled.py) are verified alike, their precompiled header and
object in place of the binary.

The cache folder may be a user's (`ORC_CACHE_DIR=~/stuff`): orc recognises its own entries by
its markers, never by their names (orc/files.py): a build entry is a folder orc made (its
marker `.orc`) or whose manifest names its own key; `front/`, `grammar/`, `jinja/` carry the
marker of a folder orc made; a lock holds LOCK_MARK. `orc cache clean` removes those and the
stale scratch folders of dead orc processes, and says what it left. A cache folder orc made
itself, or the default one (`~/.cache/orc`, the XDG convention: orc's own), is marked as a
whole (ROOT_MARK): there, the unmarked entries of earlier orc versions are taken as orc's too.
"""
from __future__ import annotations

import contextlib
import json
import os
import shutil
import stat
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

from .. import files as files_mod
from .. import terminal
from ..cache_root import FRONT, ROOT_MARK, CacheError, cache_root, is_marked_root, prepare_root
from ..digest import content_hash
from . import lock as lock_mod
from . import proc as proc_mod
from .commit import sha256_file

__all__ = ["cache_root", "discard", "problem", "write_manifest"]

MANIFEST = "manifest.json"
ENTRY_FORMAT = "orc cache entry 1"
LOCK_MARK = b"orc lock 1\n"


def write_manifest(entry: Path, key: str, files: dict[str, str], artifacts: tuple[str, ...] = ("task",)) -> None:
    """The key, the sources' hash and the sha256 and size of each built file (`task`, or the
    precompiled part's header and object, orc/sim/precompiled.py)."""
    data: dict[str, object] = {"format": ENTRY_FORMAT, "key": key, "sources_sha256": content_hash(files)}
    for name in artifacts:
        path = entry / name
        prefix = "binary" if name == "task" else name
        data[f"{prefix}_sha256"], data[f"{prefix}_bytes"] = sha256_file(path), path.stat().st_size
    (entry / MANIFEST).write_text(json.dumps(data, indent=1) + "\n")


def problem(entry: Path, key: str, artifacts: tuple[str, ...] = ("task",)) -> str | None:
    """Why the entry cannot be reused (None: it can; 'missing': there is none)."""
    if not entry.exists():
        return "missing"
    try:
        data = json.loads((entry / MANIFEST).read_text())
        if not isinstance(data, dict):
            return "its manifest is not an object"
        if data.get("key") != key:
            return f"its manifest names another key ({str(data.get('key'))[:20]})"
        for name in artifacts:
            why = _artifact_problem(entry / name, data, "binary" if name == "task" else name)
            if why:
                return why
    except FileNotFoundError:
        return "it has no manifest"
    except (OSError, ValueError) as err:
        return f"it cannot be read ({type(err).__name__})"
    return None


def _artifact_problem(path: Path, data: dict[str, object], prefix: str) -> str | None:
    what = "its binary" if prefix == "binary" else f"its {prefix}"
    if not path.is_file():
        return "it has no binary" if prefix == "binary" else f"it has no {prefix}"
    size = path.stat().st_size
    if size != data.get(f"{prefix}_bytes"):
        return f"{what} has {size} bytes, {data.get(f'{prefix}_bytes')} were built"
    if sha256_file(path) != data.get(f"{prefix}_sha256"):
        return f"{what}'s checksum differs from the one built"
    if prefix == "binary" and not (path.stat().st_mode & stat.S_IXUSR and os.access(path, os.X_OK)):
        return "its binary is not executable"
    return None


def discard(entry: Path) -> None:
    """Move a refused entry aside into a scratch folder (atomic for a concurrent reader; what a
    SIGKILL leaves is a marked temporary, orc/files.py), then delete it. Only an entry of orc's
    goes (its marker, or its manifest): another folder of that name is an error."""
    if not is_entry(entry) and not (is_marked_root(entry.parent) and not entry.is_symlink()):
        raise CacheError(f"the build cache holds {str(entry)!r}, which orc did not make: move it away "
                         "or give another ORC_CACHE_DIR")
    with files_mod.scratch(entry.parent) as aside:
        with contextlib.suppress(OSError):
            os.replace(entry, aside / "refused")


@contextlib.contextmanager
def entry_lock(root: Path, key: str) -> Iterator[None]:
    """Held while one process checks and builds the entry `key`: a second process building the
    same code (parallel test workers, two terminals) waits, then reuses the first one's build
    instead of compiling it again. The lock is advisory (flock) and dies with its process; its
    file holds LOCK_MARK (orc's, for `orc cache clean`), then its holder while held, and is
    never opened through a link. The wait is bounded and names the holder (orc/sim/lock.py)."""
    prepare_root(root)
    with lock_mod.held(root / f"{key}.lock", LOCK_MARK, "the build lock"):
        yield


def is_entry(p: Path) -> bool:
    """A folder orc made (its marker) or a build entry whose manifest names its own key."""
    st = files_mod.lstat(p)
    if st is None or not stat.S_ISDIR(st.st_mode):
        return False
    if files_mod.read_marker(p) is not None:
        return True
    try:
        data = json.loads(files_mod.read_nofollow(p / MANIFEST, 1 << 20) or b"")
    except ValueError:
        return False
    return isinstance(data, dict) and data.get("key") == p.name


def _is_lock(p: Path, legacy: bool) -> bool:
    if not p.name.endswith(".lock"):
        return False
    data = files_mod.read_nofollow(p, 4096)  # LOCK_MARK, then its holder's record while held
    if data is not None and data.startswith(LOCK_MARK):
        return True
    return legacy and data == b"" and all(c in "0123456789abcdef" for c in p.stem)


def sorted_root(root: Path) -> tuple[list[Path], list[Path], list[Path]]:
    """(entries, locks, everything else) of the cache folder; scratch folders of live orc
    processes are in none of them (in use)."""
    legacy = is_marked_root(root)
    entries, locks, other = [], [], []
    for p in sorted(root.iterdir()):
        if p.name == ROOT_MARK and legacy:
            continue
        if p.name.startswith(files_mod.TEMP_PREFIX) and files_mod.read_marker(p) is not None:
            if files_mod.stale(p):
                entries.append(p)
            continue  # else a running orc's: in use
        if is_entry(p):
            entries.append(p)
        elif legacy and p.is_dir() and not p.is_symlink() and (p.name in FRONT or _hex(p.name)):
            entries.append(p)
        elif _is_lock(p, legacy):
            locks.append(p)
        else:
            other.append(p)
    return entries, locks, other


def _hex(name: str) -> bool:
    return 8 <= len(name) <= 64 and all(c in "0123456789abcdef" for c in name)


def usable(final: Path, key: str, artifacts: tuple[str, ...] = ("task",)) -> bool:
    """True when the entry `final` is there and verifies; an entry that does not is reported once
    and moved aside, to be rebuilt."""
    why = problem(final, key, artifacts)
    if why is None:
        return True
    if why != "missing":
        print(terminal.field(f"orc: warning: cache entry {final} refused: {why}; rebuilding"), file=sys.stderr)
        discard(final)
    return False


def make_entry(final: Path, key: str, written: dict[str, str], manifest: dict[str, str],
               artifacts: tuple[str, ...], commands: list[list[str]], error: type[Exception]) -> None:
    """Write `written` into a scratch folder of orc's, run `commands` there, record the manifest
    of `manifest` and `artifacts`, then rename the folder to `final`: a failed or interrupted
    build never leaves a half-written entry (what a SIGKILL leaves is marked, and goes with a
    later build). A command that fails raises `error` with the first 40 lines it printed."""
    tmp = files_mod.make_scratch(final.parent)
    try:
        files_mod.write_tree(written, tmp)
        for cmd in commands:
            proc = proc_mod.run(cmd, cwd=tmp, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if proc.returncode != 0:
                lines = proc.stdout.strip().splitlines()
                raise error("\n".join(lines[:40]) + ("\n..." if len(lines) > 40 else ""))
        write_manifest(tmp, key, manifest, artifacts)
        try:
            os.replace(tmp, final)
        except OSError:  # another process built it first: use its entry
            pass
    except OSError as err:
        raise error(f"cannot build in '{tmp}': {err.strerror or err}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
