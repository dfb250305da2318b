"""Nothing of the user's is deleted, overwritten or written through (issue 30, findings 3, 4, 5,
8, 10 and 15, and their class): orc recognises what it made by its own markers (orc/files.py),
never by a name a user's file may have. The stand-in simulators are Python scripts, so each case
runs in about a second; tests/test_user_files_property.py runs the real commands on random trees."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from sim_runs import ROOT

from orc import files
from orc.cli.arguments import main
from orc.sim.simulate import RunError, simulate

PY = sys.executable
SPEC = ROOT / "examples" / "golden_suite" / "specs" / "move.rt"  # standalone, 0.3 s of motion
FAKE_SIM = f"""#!{PY}
import json, sys
a = sys.argv[1:]
open(a[a.index("--trace") + 1], "w").write("t\\n0\\n")
json.dump({{"spec": "x", "task": "T", "end_reason": "good_end", "t_end": 0.0}}, open(a[a.index("--summary") + 1], "w"))
"""
# `--batch TABLE --out DIR`: a summary per `run I KEEP` line; SLEEP in the environment: wait first
FAKE_BATCH = f"""#!{PY}
import json, os, sys, time
a = sys.argv[1:]
out = a[a.index("--out") + 1]
open(os.environ["PIDFILE"], "w").write(out) if os.environ.get("PIDFILE") else None
time.sleep(float(os.environ.get("SLEEP", "0")))
for line in open(a[a.index("--batch") + 1]):
    if line.startswith("run "):
        json.dump({{"end_reason": "good_end"}}, open(os.path.join(out, line.split()[1] + ".summary.json"), "w"))
"""


def _script(path: Path, text: str) -> Path:
    path.write_text(text)
    path.chmod(0o755)
    return path


def _dead_pid() -> int:
    """A pid that no process has now (a child reaped)."""
    child = subprocess.Popen(["true"])
    child.wait()
    return child.pid


def _snapshot(folder: Path) -> dict[str, tuple[str, bytes | str]]:
    """Every entry under `folder`, links as their targets (never followed), files by content."""
    out: dict[str, tuple[str, bytes | str]] = {}
    for dirpath, dirnames, filenames in os.walk(folder):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            rel = p.relative_to(folder).as_posix()
            if p.is_symlink():
                out[rel] = ("link", os.readlink(p))
            elif p.is_dir():
                out[rel] = ("dir", "")
            else:
                out[rel] = ("file", p.read_bytes())
    return out


def _user_tree(folder: Path) -> dict[str, tuple[str, bytes | str]]:
    """Look-alikes of what orc writes: names that matched orc's old patterns."""
    folder.mkdir(parents=True, exist_ok=True)
    dead = _dead_pid()
    for d in ("front", "grammar", "jinja", "abcdef12", "0123456789abcdef0123", f"old.tmp-{dead}"):
        (folder / d).mkdir()
        (folder / d / "mine.json").write_text(f"the user's {d}\n")
    for f in ("x.tmp-1", f"trace.json.tmp-{dead}", f"summary.json.tmp-{dead}", "abcdef12.lock", ".orc-tmp-x"):
        (folder / f).write_text(f"the user's {f}\n")
    return _snapshot(folder)


# ---------------------------------------------------------------- finding 3: orc cache clean
def test_cache_clean_removes_only_orcs_own_entries(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    user = tmp_path / "stuff"
    before = _user_tree(user)
    monkeypatch.setenv("ORC_CACHE_DIR", str(user))
    from orc.sim.build import build

    binary, _ = build({"Makefile": "task: task.cpp\n\t$(CXX) task.cpp -o task\n",
                       "task.cpp": "int main() { return 0; }\n"})
    assert binary.parent.parent == user
    capsys.readouterr()
    assert main(["cache", "clean"]) == 0
    err = capsys.readouterr().err
    assert not binary.parent.exists()  # orc's own entry (its marker) went
    assert _snapshot(user) == before  # every folder and file of the user's is there, byte for byte
    assert "orc: removed 1 entries" in err and "orc: left 11 that orc did not mark as its own" in err
    assert len(err.strip().splitlines()) == 2


def test_a_cache_folder_orc_made_is_cleaned_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The caches orc makes for itself (grammar/, jinja/, front/) carry its marker and go."""
    monkeypatch.setenv("ORC_CACHE_DIR", str(tmp_path / "c"))
    from orc.cache_root import front_folder

    made = [front_folder(n) for n in ("front", "grammar", "jinja")]
    assert all(p is not None and (p / files.MARK).is_file() for p in made)
    assert main(["cache", "clean"]) == 0
    assert sorted(p.name for p in (tmp_path / "c").iterdir()) == [".orc-cache"]


def test_the_front_end_never_writes_into_a_users_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    user = tmp_path / "stuff"
    before = _user_tree(user)
    monkeypatch.setenv("ORC_CACHE_DIR", str(user))
    from orc import memo_store
    from orc.syntax.grammar_cache import cached_lark

    memo_store._usable.cache_clear()
    memo_store.write("k" * 20, {"x": 1})
    memo_store.write_code({"a.txt": "1"})
    cached_lark('start: "a"\n', parser="lalr")
    assert _snapshot(user) == before


# ---------------------------------------------------------------- finding 4: orc run -o
def test_a_run_leaves_the_users_look_alike_temporaries(tmp_path: Path) -> None:
    out = tmp_path / "out"
    before = _user_tree(out)
    simulate(_script(tmp_path / "sim", FAKE_SIM), out, quiet=True)
    after = _snapshot(out)
    assert {k: v for k, v in after.items() if k in before} == before
    assert sorted(set(after) - set(before)) == [files.MANIFEST, "summary.json", "trace.csv"]


def test_a_run_never_overwrites_a_file_orc_did_not_write(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "trace.csv").write_text("the user's own measurements\n")
    with pytest.raises(RunError, match="was not written by orc"):
        simulate(_script(tmp_path / "sim", FAKE_SIM), out, quiet=True)
    assert sorted(p.name for p in out.iterdir()) == ["trace.csv"]
    assert (out / "trace.csv").read_text() == "the user's own measurements\n"
    (out / "trace.csv").unlink()
    simulate(tmp_path / "sim", out, quiet=True)  # then orc's own: written again without a word
    simulate(tmp_path / "sim", out, quiet=True)
    assert (out / "trace.csv").read_text() == "t\n0\n"


def test_a_run_replaces_a_link_it_wrote_never_writes_through_it(tmp_path: Path) -> None:
    out, elsewhere = tmp_path / "out", tmp_path / "elsewhere.csv"
    simulate(_script(tmp_path / "sim", FAKE_SIM), out, quiet=True)
    elsewhere.write_text("kept")
    (out / "trace.csv").unlink()
    (out / "trace.csv").symlink_to(elsewhere)
    simulate(tmp_path / "sim", out, quiet=True)
    assert elsewhere.read_text() == "kept" and not (out / "trace.csv").is_symlink()


def test_compile_refuses_a_users_file_and_a_link_out_of_its_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                                   capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(SPEC.parent)
    gen, other = tmp_path / "gen", tmp_path / "other"
    gen.mkdir()
    other.mkdir()
    (gen / "Makefile").write_text("# the user's\n")
    (other / "se3.hpp").write_text("// the user's\n")
    assert main(["compile", SPEC.name, "-o", str(gen)]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("orc: error: cannot write the generated files") and "was not written by orc" in err
    assert len(err.splitlines()) == 1 and sorted(p.name for p in gen.iterdir()) == ["Makefile"]
    (gen / "Makefile").unlink()
    (gen / "orc").symlink_to(other)
    assert main(["compile", SPEC.name, "-o", str(gen)]) == 1
    assert "is a symbolic link: orc does not write through it" in capsys.readouterr().err
    assert sorted(p.name for p in other.iterdir()) == ["se3.hpp"]
    (gen / "orc").unlink()
    assert main(["compile", SPEC.name, "-o", str(gen)]) == 0
    assert main(["compile", SPEC.name, "-o", str(gen)]) == 0
    assert "(0 changed)" in capsys.readouterr().out


def test_figures_and_study_files_go_only_over_orcs_own(tmp_path: Path) -> None:
    from orc.plot.save import write_atomic
    from orc.sweep.results import Stream, write_results

    (tmp_path / "joints.png").write_bytes(b"the user's")
    (tmp_path / "sweep.partial.jsonl").symlink_to(tmp_path / "joints.png")
    with pytest.raises(files.UnsafePath):
        write_atomic(tmp_path / "joints.png", b"png")
    with pytest.raises(files.UnsafePath):
        Stream(tmp_path / "sweep.partial.jsonl")
    (tmp_path / "sweep.csv").write_text("the user's")
    with pytest.raises(files.UnsafePath):
        write_results(tmp_path, [], ["index"], {})
    assert (tmp_path / "joints.png").read_bytes() == b"the user's"
    assert (tmp_path / "sweep.csv").read_text() == "the user's"
    write_atomic(tmp_path / "axes.png", b"png")
    write_atomic(tmp_path / "axes.png", b"png2")  # orc's own now
    assert (tmp_path / "axes.png").read_bytes() == b"png2"


# ---------------------------------------------------------------- findings 5 and 8: orc init
def _project(tmp_path: Path) -> Path:
    folder = tmp_path / "project"
    (folder / "specs").mkdir(parents=True)
    (folder / "specs" / SPEC.name).write_text(SPEC.read_text())
    return folder


def test_init_never_writes_through_a_link(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = _project(tmp_path)
    (tmp_path / "elsewhere").mkdir()
    (folder / "orc.toml").symlink_to(tmp_path / "elsewhere" / "orc.toml")  # dangling
    assert main(["init", str(folder)]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("orc: error:") and "exists; it was left as it was" in err and len(err.splitlines()) == 1
    assert list((tmp_path / "elsewhere").iterdir()) == []


def test_init_reports_a_nul_and_a_read_only_folder_in_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["init", f"{tmp_path}/a\0b"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("orc: error:") and "NUL" in err and len(err.splitlines()) == 1
    folder = _project(tmp_path)
    if os.geteuid() == 0:  # root writes anywhere: the folder's refusal as the system gives it
        real = os.open

        def read_only(path, flags, *a):  # type: ignore[no-untyped-def]
            if str(path).endswith("orc.toml") and flags & os.O_CREAT:
                raise PermissionError(13, "Permission denied", str(path))
            return real(path, flags, *a)

        monkeypatch.setattr(os, "open", read_only)
    else:
        folder.chmod(0o555)
    try:
        assert main(["init", str(folder)]) == 1
    finally:
        folder.chmod(0o755)
    err = capsys.readouterr().err.strip()
    assert err == f"orc: error: cannot write '{folder}/orc.toml': permission denied"
    assert not (folder / "orc.toml").exists()


# ---------------------------------------------------------------- finding 10
def test_a_binary_that_cannot_be_executed_is_said_so(tmp_path: Path) -> None:
    sim = _script(tmp_path / "sim", FAKE_SIM)
    sim.chmod(0o644)
    with pytest.raises(RunError, match="cannot execute the simulator"):
        simulate(sim, tmp_path / "out", quiet=True)
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == []


# ---------------------------------------------------------------- finding 15: a study killed
def test_a_killed_studys_temporaries_go_with_the_next_study_and_nothing_else(tmp_path: Path) -> None:
    temp = tmp_path / "tmp"
    _user_tree(temp)
    (temp / "orc-sweep-abc").mkdir()  # the old prefix: a user's now
    before = _snapshot(temp)
    batch = _script(tmp_path / "batch", FAKE_BATCH)
    env = {**os.environ, "TMPDIR": str(temp), "PIDFILE": str(tmp_path / "work"), "SLEEP": "60"}
    code = (f"from orc.sweep.local import run_chunk; run_chunk({str(batch)!r}, [(0, 'a\\n', False)])")
    study = subprocess.Popen([PY, "-c", code], cwd=ROOT, env=env)
    end = time.monotonic() + 30
    while not (tmp_path / "work").exists():
        assert time.monotonic() < end and study.poll() is None
        time.sleep(0.05)
    study.send_signal(signal.SIGKILL)
    study.wait()
    left = Path((tmp_path / "work").read_text())
    assert left.is_dir() and left.parent == temp  # nothing could clean up
    env = {**env, "SLEEP": "0", "PIDFILE": ""}
    later = f"from orc.sweep.local import run_chunk; print(run_chunk({str(batch)!r}, [(1, 'b\\n', False)]))"
    again = subprocess.run([PY, "-c", later], cwd=ROOT, env=env, capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    assert not left.exists()
    assert _snapshot(temp) == before


# ---------------------------------------------------------------- the property: random user trees
from doc_blocks import check_block, writing  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

LOOK_ALIKES = ["x.tmp-1", "front", "grammar", "jinja", "abcdef12", "abcdef12.lock", "trace.json.tmp-99",
               "summary.json.tmp-1", "0123456789abcdef0123", ".orc-tmp-0011", ".orc", "orc", "orc.toml.tmp-7",
               "manifest.json", "notes é\tx", "-rf", "a\nb", "trace.csv", "summary.json", "sweep.csv",
               "index.html", "joints.png", "code.sha256", "task.cpp", "Makefile", ".orc-cache", ".orc-manifest.json"]
NAMES = st.one_of(st.sampled_from(LOOK_ALIKES), st.text("abcdefxyz.-_0123456789", min_size=1, max_size=12))
NODE = st.tuples(st.sampled_from(["file", "dir", "link", "dangling"]), NAMES, st.binary(max_size=40))
DEFAULT_TREES = 3  # about 15 s a tree on the development machine (2 shared cores); ORC_USER_TREES for more
TREES = int(os.environ.get("ORC_USER_TREES", str(DEFAULT_TREES)))
# every folder orc writes into (the project's own, the goldens', each -o and the cache), relative to the project
WRITTEN = ("gen", "run", "sweep", "report", "plots", "cache", "goldens", "goldens/move/code")
COUNTS = {"trees": 0, "commands": 0, "succeeded": 0, "entries": 0}


def _commands(project: Path) -> list[list[str]]:
    """Each command that writes, run from the project's specs/ folder (`orc init` names the run
    `move` after specs/move.rt; the sweep's metrics the joint-space task's defaults)."""
    p = str(project)
    return [["init", p], ["compile", SPEC.name, "-o", f"{p}/gen"], ["run", SPEC.name, "-o", f"{p}/run", "--quiet"],
            ["test", "--update", p], ["sweep", SPEC.name, "--grid", "TRACK.max_pos_err=0.005,0.006", "-o", f"{p}/sweep"],
            ["report", SPEC.name, "-o", f"{p}/report"], ["plot", f"{p}/run", "-o", f"{p}/plots"], ["cache", "clean"]]


def _plant(folder: Path, nodes: list[tuple[str, str, bytes]], outside: Path, tag: str) -> None:
    """The user's tree: files, folders, links into `outside` (a folder of the user's too)."""
    folder.mkdir(parents=True, exist_ok=True)
    for i, (kind, name, data) in enumerate(nodes):
        p = folder / name
        if p.name in (".", "..") or os.path.lexists(p):
            continue
        if kind == "file":
            p.write_bytes(data)
        elif kind == "dir":
            p.mkdir()
            (p / f"in{i}").write_bytes(data)
        elif kind == "link":
            (outside / f"{tag}{i}").write_bytes(data)
            p.symlink_to(outside / f"{tag}{i}")
        else:
            p.symlink_to(outside / f"missing{tag}{i}")


def _run_commands(project: Path, commands: list[list[str]]) -> int:
    """Run each command in project/specs, the cache command on project/cache; how many exit 0."""
    cwd, env = os.getcwd(), os.environ.get("ORC_CACHE_DIR")
    succeeded = 0
    try:
        os.chdir(project / "specs")
        for argv in commands:
            if argv[0] == "cache":
                os.environ["ORC_CACHE_DIR"] = str(project / "cache")
            code = main(argv)
            assert code in (0, 1, 2), argv  # a refusal is allowed, a crash is not
            succeeded += code == 0
    finally:
        os.chdir(cwd)
        os.environ.pop("ORC_CACHE_DIR", None) if env is None else os.environ.update(ORC_CACHE_DIR=env)
    return succeeded


@settings(max_examples=TREES, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(st.lists(NODE, max_size=8), st.lists(NODE, max_size=6))
def test_every_user_file_survives_orc_s_commands(tmp_path_factory: pytest.TempPathFactory,
                                                 top: list[tuple[str, str, bytes]],
                                                 inner: list[tuple[str, str, bytes]]) -> None:
    """Around and in every folder orc writes (the project, its goldens, each -o folder, the
    cache): after orc init, compile -o, run -o, test --update, sweep -o, report -o, plot -o and
    cache clean, each of the user's entries is there, byte for byte (links as links, to the
    same target); orc may refuse (exit 1 or 2), never take."""
    base = tmp_path_factory.mktemp("tree")
    project, outside = base / "project", base / "outside"
    outside.mkdir()
    (project / "specs").mkdir(parents=True)
    (project / "specs" / SPEC.name).write_text(SPEC.read_text())
    _plant(project, top, outside, "top")
    for i, rel in enumerate(WRITTEN):
        _plant(project / rel, inner, outside, f"in{i}-")
    before = {f: _snapshot(f) for f in (project, outside)}
    commands = _commands(project)
    succeeded = _run_commands(project, commands)
    for folder, was in before.items():
        now = _snapshot(folder)
        lost = {k: v for k, v in was.items() if now.get(k) != v}
        assert not lost, f"user entries changed or gone: {sorted(lost)[:5]}"
        COUNTS["entries"] += len(was) - (1 if folder == project else 0)  # specs/move.rt is the project's
    COUNTS["trees"] += 1
    COUNTS["commands"] += len(commands)
    COUNTS["succeeded"] += succeeded


def test_zz_user_tree_counts() -> None:
    """The counts of the property test above (run before this, in file order) in
    docs/reliability.md's block, at the default budget (ORC_USER_TREES changes it: not the page's)."""
    if COUNTS["trees"] != DEFAULT_TREES or TREES != DEFAULT_TREES:
        pytest.skip("the property test did not run at its default budget")
    names = ", ".join(" ".join(c[:2]) if c[0] in ("test", "cache") else c[0] + (" -o" if "-o" in c else "")
                      for c in _commands(Path("p")))
    body = (f"{DEFAULT_TREES} random trees of user files (derandomized: the same on every run; "
            f"`ORC_USER_TREES=N` for more), each planted in the project and in the {len(WRITTEN)} folders "
            f"orc writes ({', '.join(f'`{w}/`' for w in WRITTEN)}), with look-alikes of orc's own names, "
            f"symbolic links out of the tree and dangling ones; {COUNTS['commands']} commands run ({names}), "
            f"{COUNTS['succeeded']} of them exit 0 (the rest refused in one line); {{entries}} user entries "
            "checked byte for byte after them, none changed or gone.")
    recorded = check_block("user files", "tests/test_user_files.py", body, {"entries": str(COUNTS["entries"])})
    assert int(recorded["entries"]) > 0 and (writing() or COUNTS["entries"] > 0)
