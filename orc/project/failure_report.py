"""What `orc test` writes besides its lines: `--report DIR` (per failing run, a plot of golden,
new and their difference for each differing column, a text summary, the unified diffs of the
generated files) and `--junit FILE` (JUnit XML through xml.etree: one testcase per run)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .compare import Difference


def write_run_report(out: Path, run: str, diffs: list[Difference]) -> list[Path]:
    """out/<run>/: summary.txt, <column>.png per differing column, <file>.diff per changed file."""
    folder = out / run
    folder.mkdir(parents=True, exist_ok=True)
    written = [folder / "summary.txt"]
    written[0].write_text(f"run {run}: {len(diffs)} difference(s)\n"
                          + "".join(f"{d.file}: {d.message}\n" for d in diffs))
    for d in diffs:
        if d.series is not None and d.column:
            written.append(_plot(folder / f"{_safe(d.column)}.png", run, d))
        if d.detail:
            p = folder / (_safe(d.file.replace("/", "__")) + ".diff")
            p.write_text(d.detail + "\n")
            written.append(p)
    return written


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in name)


def _plot(path: Path, run: str, d: Difference) -> Path:
    # no pyplot state (as orc/plot); matplotlib is imported only when a report is asked for
    from matplotlib.figure import Figure

    from ..plot import mpl  # noqa: F401  (no mathtext: orc/plot/mpl.py)

    assert d.series is not None
    t, golden, new, unit = d.series
    fig = Figure(figsize=(7, 5))
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.plot(t, golden, "k-", label="golden")
    top.plot(t, new, "r--", label="new")
    top.set_ylabel(f"{d.column} ({unit})" if unit not in ("", "1") else str(d.column))
    top.legend(fontsize=8)
    top.set_title(f"{run}: {d.column}")
    bottom.plot(t, new - golden, "b-")
    if d.t_first is not None:
        bottom.axvline(d.t_first, color="grey", linestyle=":", label="first beyond tolerance")
        bottom.legend(fontsize=8)
    bottom.set_ylabel("new - golden")
    bottom.set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    return path


def junit_xml(results: list[tuple[str, list[Difference], float]], suite: str) -> str:
    """results: (run name, differences, seconds)."""
    failures = sum(1 for _, diffs, _ in results if diffs)
    root = ET.Element("testsuites")
    s = ET.SubElement(root, "testsuite", name=suite, tests=str(len(results)), failures=str(failures),
                      errors="0", time=f"{sum(r[2] for r in results):.3f}")
    for name, diffs, seconds in results:
        case = ET.SubElement(s, "testcase", classname=suite, name=name, time=f"{seconds:.3f}")
        if diffs:
            f = ET.SubElement(case, "failure", message=diffs[0].message[:200])
            f.text = "\n".join(f"{d.file}: {d.message}" for d in diffs)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"
