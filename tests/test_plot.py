"""`orc plot`: the figure set of shoulder 2 with and without the treatment (one build each,
shared with the trace tests through the build cache), checked on the PNG pixels and on the
data the figure objects hold against trace.csv read here with the csv module."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from PIL import Image

from orc.cli.arguments import main
from orc.files import MANIFEST
from orc.plot.figures import DPI, figure_set
from orc.plot.runs import default_axes, label_runs, load_run, singular_axes
from orc.plot.save import write_atomic
from tests import sim_runs

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(scope="module")
def run_dirs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    out = tmp_path_factory.mktemp("plot_runs")
    dirs = []
    for suffix in ("", "_untreated"):
        binary, _ = build(sim_runs.files("shoulder_2", suffix))
        simulate(binary, out / f"s2{suffix}", quiet=True)
        dirs.append(out / f"s2{suffix}")
    return dirs[0], dirs[1]


def _csv(folder: Path) -> dict[str, list[str]]:
    with open(folder / "trace.csv", newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[i] for r in rows[1:]] for i, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def compared(run_dirs: tuple[Path, Path], tmp_path_factory: pytest.TempPathFactory):
    runs = [load_run(d) for d in run_dirs]
    label_runs(runs)
    out = tmp_path_factory.mktemp("plot_png")
    figs = figure_set(runs, singular_axes(runs[0]))
    paths = {}
    for stem, fig in figs:
        paths[stem] = out / f"{stem}.png"
        fig.savefig(paths[stem], dpi=DPI)
    return runs, dict(figs), paths


# figsize (inches) x DPI of each figure of shoulder 2: 1 band column, 3 axes, 3 reference
# pairs (x6, y6, z6), 1 point (O4), 2 errors (pos_err, ori_err)
EXPECTED_PX = {"singularity": (800, 400), "joints": (960, 560), "pose": (1080, 380),
               "points": (480, 440), "errors": (760, 360)}


def test_every_figure_of_the_paper_set_at_its_size(compared) -> None:
    _, _, paths = compared
    assert set(paths) == set(EXPECTED_PX)
    for stem, path in paths.items():
        assert Image.open(path).size == EXPECTED_PX[stem], stem


def test_each_axes_area_shows_its_lines(compared) -> None:
    """Inside every axes, away from the spines, pixels of each line's colour exist (a blank
    or white picture fails; so does a figure whose data fell outside its axes)."""
    _, figs, paths = compared
    for stem, fig in figs.items():
        pixels = np.asarray(Image.open(paths[stem]).convert("RGB"), dtype=float)
        height = pixels.shape[0]
        for ax in fig.axes:
            box = ax.get_window_extent()
            area = pixels[int(height - box.y1) + 3:int(height - box.y0) - 3, int(box.x0) + 3:int(box.x1) - 3]
            assert (np.abs(area - 255).sum(axis=2) > 60).any(), f"{stem}: an empty axes"
            for line in ax.get_lines():
                if not line.get_gid():
                    continue
                colour = np.array(to_rgb(line.get_color())) * 255
                near = np.sqrt(((area - colour) ** 2).sum(axis=2)) < 60
                assert near.any(), f"{stem}: {line.get_gid()} not drawn"


def test_the_lines_hold_the_trace_columns(compared, run_dirs) -> None:
    runs, figs, _ = compared
    raw = [_csv(d) for d in run_dirs]
    seen = set()
    for fig in figs.values():
        for ax in fig.axes:
            for line in ax.get_lines():
                gid = line.get_gid() or ""
                if not gid:
                    continue
                i, *cols = gid.split(":")
                x_col, y_col = (cols[0], cols[1]) if len(cols) == 2 else ("t", cols[0])
                np.testing.assert_array_equal(line.get_xdata(), np.array(raw[int(i)][x_col], dtype=float))
                np.testing.assert_array_equal(line.get_ydata(), np.array(raw[int(i)][y_col], dtype=float))
                seen.add((int(i), y_col))
    for i in (0, 1):  # what the paper draws: det J, lambda, axes 1, 4, 6, O6, O4, the errors
        assert {(i, c) for c in ("detJ", "lambda", "qd1", "tau4", "qd6", "x6", "y4", "pos_err")} <= seen
    assert (0, "xd6") in seen  # the reference, once


def test_labels_units_band_and_title(compared, run_dirs) -> None:
    runs, figs, _ = compared
    units = {c["name"]: c["unit"] for c in json.loads((run_dirs[0] / "trace.json").read_text())["columns"]}
    joints = figs["joints"]
    ylabels = [ax.get_ylabel() for ax in joints.axes]
    assert f"qd1 ({units['qd1']})" in ylabels and f"tau6 ({units['tau6']})" in ylabels
    assert units["qd1"] == "rad/s"
    sing = figs["singularity"].axes[0]
    band = [p for p in sing.patches if p.get_label().startswith("SING.det_s")]
    assert len(band) == 1
    lo, hi = band[0].get_extents().y0, band[0].get_extents().y1  # pixels: compare in data units
    inv = sing.transData.inverted()
    assert inv.transform((0, lo))[1] == pytest.approx(-0.025, abs=1e-9)  # specs/shoulder_2.rt
    assert inv.transform((0, hi))[1] == pytest.approx(0.025, abs=1e-9)
    title = figs["singularity"].get_suptitle()
    assert "Shoulder2" in title and "specs/shoulder_2.rt" in title
    assert "SING.det_s = 0.025" in title and "SING.det_s = 0" in title


def test_default_axes_are_those_of_the_paper(run_dirs) -> None:
    """RR-2654 figures 5-7 show axes 1, 4 and 6 for the shoulder singularity."""
    assert singular_axes(load_run(run_dirs[0])) == ["1", "4", "6"]
    untreated_first = [load_run(run_dirs[1]), load_run(run_dirs[0])]  # det_s = 0: an empty region
    assert singular_axes(untreated_first[0]) == ["1", "2", "3", "4", "5", "6"]
    assert default_axes(untreated_first) == ["1", "4", "6"]


def test_cli_formats_and_errors(run_dirs, tmp_path: Path, capsys) -> None:
    out = tmp_path / "fig"
    assert main(["plot", str(run_dirs[0]), str(run_dirs[1]), "-o", str(out), "--format", "png,svg",
                 "--axes", "2,3"]) == 0
    written = {f"{s}.{f}" for s in EXPECTED_PX for f in ("png", "svg")}
    assert {p.name for p in out.iterdir()} == written | {MANIFEST}  # orc's list of what it wrote there
    assert set(json.loads((out / MANIFEST).read_text())["files"]) >= written
    assert "<svg" in (out / "joints.svg").read_text()
    assert Image.open(out / "joints.png").size == (640, 560)  # two axes: the 6.4 in minimum
    capsys.readouterr()
    for argv, words in ((["plot", str(tmp_path / "none")], "holds no run"),
                        (["plot", str(run_dirs[0]), "--axes", "9"], "--axes 9"),
                        (["plot", str(run_dirs[0]), "--format", "jpg"], "--format jpg")):
        assert main(argv) == 1
        err = capsys.readouterr().err
        assert err.startswith("orc: error: ") and words in err and "Traceback" not in err


def test_timeline_without_the_timing_module(run_dirs, tmp_path: Path, capsys, monkeypatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "orc.plot.gantt", None)  # absent: import fails
    assert main(["plot", str(run_dirs[0]), "-o", str(tmp_path / "t"), "--timeline"]) == 1
    assert "has no timeline" in capsys.readouterr().err
    assert not (tmp_path / "t").exists()  # refused before any figure was written


def test_timeline_hook_is_called(run_dirs, tmp_path: Path, monkeypatch) -> None:
    """The Gantt module (orc/plot/gantt.py): its draw_timeline(run_dir, out_dir) adds its files."""
    import sys
    import types

    calls = []

    def draw_timeline(run_dir: Path, out_dir: Path) -> list[Path]:
        calls.append((run_dir, out_dir))
        (out_dir / "timeline.png").write_bytes(b"x")
        return [out_dir / "timeline.png"]

    monkeypatch.setitem(sys.modules, "orc.plot.gantt", types.SimpleNamespace(draw_timeline=draw_timeline))
    assert main(["plot", str(run_dirs[0]), "-o", str(tmp_path), "--timeline", "--axes", "1"]) == 0
    assert calls == [(run_dirs[0], tmp_path)] and (tmp_path / "timeline.png").is_file()


def test_run_plots_uses_the_same_figures(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(sim_runs.ROOT)  # the spec path as the other tests give it: the same build
    out = tmp_path / "run"
    assert main(["run", "specs/shoulder_2.rt", "-o", str(out), "--quiet", "--plots"]) == 0
    assert {p.name for p in out.glob("*.png")} == {f"{s}.png" for s in EXPECTED_PX}
    assert Image.open(out / "singularity.png").size == EXPECTED_PX["singularity"]


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path: Path) -> None:
    target = tmp_path / "a.png"
    target.write_bytes(b"old")
    with pytest.raises(TypeError):
        write_atomic(target, "not bytes")  # type: ignore[arg-type]
    assert target.read_bytes() == b"old" and list(tmp_path.iterdir()) == [target]


def test_a_joint_space_run_gets_its_own_figures(tmp_path: Path, monkeypatch) -> None:
    """No singularity measure, no band: every joint; the pose figure pairs q_i with TG_JOINT's
    qr_i (declared `reference_of`), with each joint's unit (q3 of the SCARA is prismatic: m)."""
    from orc.pipeline import compile_file
    from orc.sim.build import build
    from orc.sim.simulate import simulate

    monkeypatch.chdir(sim_runs.ROOT)  # as tests/joint_runs.py compiles it: the same build
    binary, _ = build(compile_file("specs/examples/scara_joint_move.rt").files)
    simulate(binary, tmp_path / "scara", quiet=True)
    run = load_run(tmp_path / "scara")
    assert singular_axes(run) == ["1", "2", "3", "4"]
    figs = dict(figure_set([run], singular_axes(run)))
    assert set(figs) == {"joints", "pose", "errors"}
    raw = _csv(tmp_path / "scara")
    pose_axes = figs["pose"].axes
    assert [ax.get_ylabel() for ax in pose_axes] == ["q1 (rad)", "q2 (rad)", "q3 (m)", "q4 (rad)"]
    for j, ax in enumerate(pose_axes, start=1):
        by_gid = {line.get_gid(): line for line in ax.get_lines()}
        assert set(by_gid) == {f"0:q{j}", f"0:qr{j}"}
        for col in (f"q{j}", f"qr{j}"):
            np.testing.assert_array_equal(by_gid[f"0:{col}"].get_ydata(), np.array(raw[col], dtype=float))


def test_the_same_run_gives_the_same_bytes(run_dirs, tmp_path: Path) -> None:
    from orc.plot.write import _save

    for fmt in ("png", "svg"):
        first, second = ([f for s, f in figure_set([load_run(run_dirs[0])], ["1"]) if s == "singularity"][0]
                         for _ in range(2))
        a, b = _save(first, tmp_path / f"a.{fmt}"), _save(second, tmp_path / f"b.{fmt}")
        assert a.read_bytes() == b.read_bytes() and len(a.read_bytes()) > 10_000


def test_text_from_paths_is_drawn_literally(run_dirs: tuple[Path, Path], tmp_path: Path) -> None:
    """A spec path or a run folder holding `$...$` (TeX for matplotlib's mathtext: an unbalanced
    `\\frac` raised ValueError in every figure) or an escape code: drawn as written, escaped."""
    import shutil
    import warnings

    folder = tmp_path / "r$\\frac$x"
    shutil.copytree(run_dirs[0], folder)
    summary = json.loads((folder / "summary.json").read_text())
    summary["spec"] = "specs/a$\\frac$b\x1b[31m.rt"
    (folder / "summary.json").write_text(json.dumps(summary))
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)  # a glyph the font lacks (ESC) warned before
        assert main(["plot", str(folder), "-o", str(tmp_path / "figs")]) == 0
        run = load_run(folder)
        name, fig = next(iter(figure_set([run], default_axes([run]))))
        title = fig.texts[0].get_text()
        fig.canvas.draw()  # mathtext would be parsed here
    assert "a$\\frac$b\\x1b[31m.rt" in title and "\x1b" not in title
    assert run.label == "r$\\frac$x"
