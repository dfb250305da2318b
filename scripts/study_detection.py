#!/usr/bin/env python3
"""Study 3: the detection measure of OBS_SING, |det J| < det_s against sigma_min(J) < s.

1. Runs the seven experiments as written (`measure = det`, each its own det_s).
2. Calibrates one sigma_min threshold on CALIBRATE: the midpoint between sigma_min at the
   instant `det` detects and the smallest sigma_min before it, so that `sigma_min` detects at
   the same instant there (checked by the run).
3. Runs the seven experiments with `SING.measure = sigma_min` and that common threshold.
4. Also with a threshold calibrated on each experiment in the same way (same detection time by
   construction: what differs is the exit time, hence the lambda release, and the errors).
Prints the table, the sigma_min value at each det detection, and writes
docs/studies/detection.png (|det J| and sigma_min of two runs with their thresholds).

    .venv/bin/python scripts/study_detection.py [--write-docs] [--no-plots]

Runs: 7 (cached: the specs as written) + 7 + 7 = 21.
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_common  # noqa: E402
from study_common import (  # noqa: E402
    EXPERIMENTS,
    Run,
    crossing_threshold,
    event_times,
    fmt,
    md_table,
    mm,
    orc_run,
    save_png,
)

STUDY = "detection"
CALIBRATE = "shoulder_2"


def threshold_at_detection(r: Run) -> float | None:
    """sigma_min threshold that fires first at the instant `det` detected in run r; None when
    there is none (sigma_min at that instant is not below every earlier value)."""
    tr = r.trace
    t_det = r.summary["t_detect"]
    i = min(range(len(tr["t"])), key=lambda k: abs(tr["t"][k] - t_det))
    try:
        return crossing_threshold(tr["sigma_min"], i)
    except ValueError:
        return None


def exit_time(r: Run) -> float | None:
    t_in = r.summary["t_detect"]
    if t_in is None:
        return None
    outs = [t for t in event_times(r.trace, "sing_out") if t > t_in]
    return outs[0] if outs else None


def n_entries(r: Run) -> int:
    return len(event_times(r.trace, "sing_in"))


def run_all():
    det = {e: orc_run(f"specs/{e}.rt", f"{e}/det", STUDY) for e in EXPERIMENTS}
    thr = threshold_at_detection(det[CALIBRATE])
    assert thr is not None, f"{CALIBRATE}: sigma_min cannot reproduce the det detection"
    common = {e: orc_run(f"specs/{e}.rt", f"{e}/sigma_common", STUDY,
                         ["SING.measure=sigma_min", f"SING.det_s={thr!r}"]) for e in EXPERIMENTS}
    own_thr = {e: threshold_at_detection(det[e]) for e in EXPERIMENTS if det[e].summary["t_detect"]}
    own_thr = {e: v for e, v in own_thr.items() if v is not None}
    own = {e: orc_run(f"specs/{e}.rt", f"{e}/sigma_own", STUDY,
                      ["SING.measure=sigma_min", f"SING.det_s={own_thr[e]!r}"]) for e in own_thr}
    return det, thr, common, own_thr, own


def cells(r: Run | None) -> list[str]:
    if r is None:
        return ["-"] * 6
    s = r.summary
    return [fmt(s["t_detect"]), fmt(exit_time(r)), str(n_entries(r)), f"{r.peak_qd:.2f}",
            f"{mm(s['max_pos_err'])} / {mm(s['final_pos_err'])}", s["end_reason"]]


def det_spec(e: str) -> float:
    import re

    text = (Path(__file__).resolve().parents[1] / "specs" / f"{e}.rt").read_text()
    return float(re.search(r"SING\.det_s\s*=\s*([0-9.eE+-]+)", text).group(1))


def table(det, thr, common, own_thr, own) -> str:
    rows = []
    for e in EXPERIMENTS:
        d = det[e]
        t_det = d.summary["t_detect"]
        i = d.trace["t"].index(min(d.trace["t"], key=lambda t: abs(t - t_det))) if t_det else None
        sig = d.trace["sigma_min"][i] if i is not None else None
        rows.append([e, f"{det_spec(e):g}", fmt(sig, 4)] + cells(d) + cells(common[e])
                    + [f"{own_thr[e]:.4g}" if e in own_thr else "none exists"] + cells(own.get(e)))
    sub = ["t_detect s", "t_exit s", "entries", "peak qdot rad/s", "O6 err max / final mm", "end"]
    head = (["experiment", "det_s", "sigma_min at det detection"] + [f"det: {h}" for h in sub]
            + [f"sigma common: {h}" for h in sub] + ["own sigma threshold"]
            + [f"sigma own: {h}" for h in sub])
    return (f"Common sigma_min threshold {thr:.4g} (calibrated on {CALIBRATE}).\n\n"
            + md_table(head, rows) + "\n")


def findings(det, thr, common, own_thr, own) -> list[str]:
    out = []
    same = [e for e in EXPERIMENTS if common[e].summary["t_detect"] == det[e].summary["t_detect"]]
    out.append(f"with the common threshold, detection at the same instant as `det` in "
               f"{len(same)} of {len(EXPERIMENTS)} experiments ({', '.join(same) or 'none'}).")
    for e in EXPERIMENTS:
        a, b = det[e].summary, common[e].summary
        if a["t_detect"] != b["t_detect"]:
            out.append(f"{e}: det {fmt(a['t_detect'])} s vs common sigma {fmt(b['t_detect'])} s; "
                       f"max O6 error {mm(a['max_pos_err'])} vs {mm(b['max_pos_err'])} mm, peak "
                       f"{det[e].peak_qd:.2f} vs {common[e].peak_qd:.2f} rad/s.")
    none = [e for e in EXPERIMENTS if e not in own_thr]
    if none:
        out.append(f"no sigma_min threshold reproduces the det detection instant of {', '.join(none)}: "
                   f"sigma_min there is not below its earlier values (|det J| falls while sigma_min "
                   f"does not).")
    ratios = [own_thr[e] / det_spec(e) for e in own_thr]
    out.append(f"own sigma threshold / det_s ranges from {min(ratios):.2f} to {max(ratios):.2f}: "
               f"the two measures are not proportional across experiments.")
    for e in own:
        a, b = det[e], own[e]
        ea, eb = exit_time(a), exit_time(b)
        out.append(f"{e} own threshold: exit {'never' if ea is None else f'{ea:.2f} s'} (det) vs "
                   f"{'never' if eb is None else f'{eb:.2f} s'} (sigma); max O6 error {mm(a.summary['max_pos_err'])} vs "
                   f"{mm(b.summary['max_pos_err'])} mm; final {mm(a.summary['final_pos_err'])} vs "
                   f"{mm(b.summary['final_pos_err'])} mm.")
    return out


def plot(det, thr, own_thr) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shown = [e for e in ("shoulder_2", "wrist_2", "shoulder_1", "elbow") if e in det]
    fig, axes = plt.subplots(1, len(shown), figsize=(3.0 * len(shown), 3.1), sharey=False)
    for ax, e in zip(axes, shown):
        tr = det[e].trace
        ax.semilogy(tr["t"], [abs(v) for v in tr["detJ"]], label="|det J|")
        ax.semilogy(tr["t"], tr["sigma_min"], label="sigma_min")
        ax.axhline(det_spec(e), color="C0", ls="--", lw=0.8, label="det_s")
        ax.axhline(thr, color="C1", ls="--", lw=0.8, label="common sigma thr")
        if e in own_thr:
            ax.axhline(own_thr[e], color="C1", ls=":", lw=0.8, label="own sigma thr")
        ax.set_title(e, fontsize=9)
        ax.set_xlabel("t (s)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("detection measures along the treated runs (measure = det)", fontsize=10)
    fig.tight_layout()
    save_png(fig, "detection.png")
    plt.close(fig)


def main() -> int:
    args = study_common.study_args(__doc__)
    res = run_all()
    text = ("_Printed by `scripts/study_detection.py`._\n\n" + table(*res) + "\n"
            + "\n".join(f"- {line}" for line in findings(*res)) + "\n")
    study_common.publish(args, "detection", text, lambda: plot(res[0], res[1], res[3]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
