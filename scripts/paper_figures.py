"""The figures of section 5 of RR-2654 (figures 4-17) redrawn from orc's runs: for each
experiment the quantities of the paper's panels, same quantities and units, one PNG per paper
figure under docs/figures/, and the page docs/figures.md that shows them all. Runs through
tests/sim_runs.py (the suite's runs: treated = the specs, untreated = SING.det_s = 0).

Usage: scripts/paper_figures.py     (ORC_CACHE_DIR makes reruns ~1 s per run)
"""
from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import sim_runs  # noqa: E402
from reference.claims import Run  # noqa: E402

OUT = ROOT / "docs" / "figures"
PAGE = ROOT / "docs" / "figures.md"
# A panel: (paper's caption, columns, y label). 'detJ+lambda' and 'xy4' are composite panels.
DETJ = ("determinant of the robot Jacobian and lambda(t)", ("detJ+lambda",), "")
XY4 = ("x and y coordinates of O4", ("x4", "y4"), "m")


def torque(i: int) -> tuple:
    return (f"torques applied on axis {i}", (f"tau{i}",), "N m")


def qdot(i: int) -> tuple:
    return (f"joint velocities of axis {i}", (f"qd{i}",), "rad/s")


O6 = ("reference and current position of O6", ("x6", "xd6", "y6", "yd6", "z6", "zd6"), "m")
REFERENCE = {"xd6", "yd6", "zd6"}  # the reference trajectory's columns, drawn dashed
# paper figure -> (experiment, run suffix, title, panels)
FIGURES = {
    "4": ("shoulder_1", "", "'transversally' crossing shoulder singularities, trajectory 1",
          [DETJ, XY4, ("x coordinate of O6", ("x6", "xd6"), "m")]),
    "5": ("shoulder_2", "_untreated", "trajectory 2 without singularity processing",
          [("determinant of the robot Jacobian", ("detJ",), ""), torque(1), qdot(1), torque(4), qdot(4)]),
    "6-7": ("shoulder_2", "", "trajectory 2 with singularity processing",
            [DETJ, XY4, torque(1), qdot(1), torque(4), qdot(4), O6]),
    "8": ("shoulder_3", "_untreated", "'staying on' without singularity processing", [torque(1), qdot(1)]),
    "9-10": ("shoulder_3", "", "'staying on' with singularity processing (trajectory 3)",
             [DETJ, ("x, y, z coordinates of O4", ("x4", "y4", "z4"), "m"), torque(1), qdot(1),
              torque(4), qdot(4), O6]),
    "12": ("wrist_1", "", "'transversally' crossing wrist singularities, trajectory 1",
           [DETJ, ("q5 evolution", ("q5",), "rad"), ("x, z of O6, z of R6's z axis", ("x6", "z6", "r33"), "m, 1")]),
    "13": ("wrist_2", "_untreated", "wrist trajectory 2 without processing",
           [("torques on axes 4 and 6", ("tau4", "tau6"), "N m"), ("joint velocities of axes 4 and 6", ("qd4", "qd6"), "rad/s")]),
    "14": ("wrist_2", "", "wrist trajectory 2 with processing",
           [DETJ, ("torques on axes 4 and 6", ("tau4", "tau6"), "N m"),
            ("joint velocities of axes 4 and 6", ("qd4", "qd6"), "rad/s"), O6,
            ("coordinates of the x axis of R6", ("r11", "r21", "r31"), "1")]),
    "15": ("wrist_3", "_untreated", "wrist trajectory 3 without treatment",
           [("torques on axes 4 and 6", ("tau4", "tau6"), "N m"), ("joint velocities of axes 4 and 6", ("qd4", "qd6"), "rad/s")]),
    "16": ("wrist_3", "", "'staying on' wrist singularities with processing (trajectory 3)",
           [DETJ, ("torques on axes 4 and 6", ("tau4", "tau6"), "N m"),
            ("joint velocities of axes 4 and 6", ("qd4", "qd6"), "rad/s"), O6,
            ("coordinates of the x axis of R6", ("r11", "r21", "r31"), "1")]),
    "17": ("elbow", "", "elbow singularities with processing",
           [("x, y, z coordinates of O4", ("x4", "y4", "z4"), "m"), DETJ, ("q3 evolution", ("q3",), "rad"),
            ("joint velocities", tuple(f"qd{i}" for i in range(1, 7)), "rad/s"), O6]),
}


def panel(ax, run: Run, caption: str, cols: tuple, unit: str) -> None:
    t = run.trace["t"]
    if cols == ("detJ+lambda",):
        ax.plot(t, run.trace["detJ"], label="det J")
        ax2 = ax.twinx()
        ax2.plot(t, run.trace["lambda"], color="tab:red", label="lambda")
        ax2.set_ylabel("lambda", color="tab:red")
        ax.set_ylabel("det J")
    else:
        for c in cols:
            style = "--" if c in REFERENCE else "-"
            ax.plot(t, run.trace[c], style, label=c + (" (reference)" if style == "--" else ""))
        ax.set_ylabel(unit)
        if len(cols) > 1:
            ax.legend(fontsize=7)
    ax.axhline(0.0, color="0.7", lw=0.5)
    ax.set_title(caption, fontsize=8)
    ax.set_xlabel("t (s)")


def figure(key: str) -> Path:
    exp, suffix, title, panels = FIGURES[key]
    run = Run.load(sim_runs.run(exp, suffix))
    n = len(panels)
    cols = 2 if n > 1 else 1
    fig, axes = plt.subplots((n + 1) // 2, cols, figsize=(10, 2.6 * ((n + 1) // 2)), squeeze=False)
    for ax, (caption, c, unit) in zip(axes.flat, panels):
        panel(ax, run, caption, c, unit)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle(f"fig. {key} (orc): {exp}{' untreated' if suffix else ''} -- {title}", fontsize=10)
    fig.tight_layout()
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"fig_{key}_{exp}{suffix}.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def page(paths: dict[str, Path]) -> str:
    lines = ["# The figures of section 5, redrawn by orc", "",
             "Printed by `scripts/paper_figures.py` from the suite's runs (default readings,",
             "docs/readings.md; untreated: `SING.det_s = 0`). Each image is one figure of RR-2654",
             "with the quantities of its panels, in SI units, against time; the numbers behind the",
             "statements the paper makes about them are in docs/experiments.md (claims table).",
             "Torques depend on orc's dynamic parameters (the paper gives none).", ""]
    for key, p in paths.items():
        exp, suffix, title, _ = FIGURES[key]
        lines += [f"## Figure {key}: {exp}{' (untreated)' if suffix else ''}, {title}", "",
                  f"![fig. {key}](figures/{p.name})", ""]
    return "\n".join(lines)


def main() -> int:
    paths = {key: figure(key) for key in FIGURES}
    PAGE.write_text(page(paths))
    print(f"wrote {len(paths)} figures and {PAGE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
