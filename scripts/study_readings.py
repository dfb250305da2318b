#!/usr/bin/env python3
"""Study of the readings of RR-2654 with the independent reference loop (tests/reference).

Runs every experiment of section 5 under the readings listed in docs/readings.md and prints
markdown tables (numbers come from the runs, nothing is hard-coded).

    .venv/bin/python scripts/study_readings.py                 # all sections, print
    .venv/bin/python scripts/study_readings.py --section y     # one section
    .venv/bin/python scripts/study_readings.py --write-docs    # also refresh the
        # generated block of docs/readings.md and write runs/study/tables.md
    .venv/bin/python scripts/study_readings.py --plots         # PNGs under runs/study/

Sections: kin, poles, traj, law, y, wrist, elbow, search, final.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.reference import (
    DH_LITERAL,
    DH_READING,
    Options,
    Robot,
    Trajectory,
    experiments,
    fk_dh,
    frames,
    simulate,
    so3,
)
from tests.reference.closed_loop import untreated
from tests.reference.robot import det_j_closed_form

ROBOT = Robot()
DEFAULT = Options(y_filter="plant")  # orc's recommended readings (see docs/readings.md)
PAPER_SMOOTH = ("shoulder_1", "shoulder_2", "shoulder_3", "wrist_1", "elbow")
PAPER_EXCESSIVE = ("shoulder_2", "shoulder_3", "wrist_2", "wrist_3")
QDD_SMOOTH = 200.0  # rad/s^2: our smoothness criterion (max |qddot| over the run)


def fmt(x, nd=2, none="-"):
    if x is None:
        return none
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, str):
        return x
    return f"{x:.{nd}f}"


def table(head, rows):
    out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def run(exp, opt):
    return simulate(exp, opt, ROBOT).summary


def verdict(s):
    """'smooth' / 'rough' / end reason: our smoothness judgement of one run."""
    if s["end_reason"] != "done":
        return s["end_reason"].split(" at ")[0].replace("_", " ")
    ok = max(s["qd_max"]) < 10.0 and max(s["qdd_max"]) < QDD_SMOOTH
    return "smooth" if ok else "rough"


def meets(name, s):
    """Targets of issue 4 for a treated run (tracking targets only where the paper calls
    the tracking smooth/satisfactory)."""
    ok = s["end_reason"] == "done" and max(s["qd_max"]) < 10.0
    if name in PAPER_SMOOTH:
        ok = ok and s["pos_err_max"] < 0.02 and s["pos_err_final"] < 0.005
    return ok


def metric_row(name, tag, s, short=False):
    td = fmt(s["t_detect"])
    if s["t_detect_paper"] is not None:
        td += f" ({s['t_detect_paper']:.2f})"
    row = [name, tag, td]
    if short:
        row += [fmt(max(s["qd_max"])), fmt(max(s["tau_max"]), 0)]
    else:
        row += [" ".join(f"{v:.2f}" for v in s["qd_max"]),
                " ".join(f"{v:.0f}" for v in s["tau_max"])]
    row += [fmt(100 * s["pos_err_max"]), fmt(1000 * s["pos_err_final"], 1),
            fmt(s["ori_err_max"], 3), fmt(s["joint_limit"]), fmt(max(s["qdd_max"]), 0),
            verdict(s)]
    return row


HEAD_FULL = ["experiment", "run", "t_detect s (paper)", "max abs qdot per joint rad/s",
             "max abs tau per joint Nm", "max O6 err cm", "final err mm", "max ori err rad",
             "joint limit", "max abs qddot rad/s2", "verdict"]
HEAD_SHORT = ["experiment", "reading", "t_detect s (paper)", "max qdot rad/s",
              "max tau Nm", "max O6 err cm", "final err mm", "max ori err rad",
              "joint limit", "max qddot rad/s2", "verdict"]


# ---------------------------------------------------------------------------------------
def sec_kin():
    rows = []
    for name, e in experiments().items():
        q0 = np.array(e.q0)
        F = e.frames[0]
        Rp = so3.nearest_rotation(F[:, :3])
        out = [name]
        for tab in (DH_READING, DH_LITERAL):
            T = fk_dh(q0, tab)
            out += [fmt(1000 * np.linalg.norm(T[:3, 3] - F[:, 3]), 1),
                    fmt(so3.angle(T[:3, :3] @ Rp.T), 4)]
        _x, _R, J, _o4 = ROBOT.kinematics(q0)
        out += [fmt(np.linalg.det(J), 5), fmt(det_j_closed_form(q0), 5), fmt(e.det_s, 3)]
        rows.append(out)
    return ("### K. FK(q0) against the printed Rd_init\n\n" + table(
        ["experiment", "reading: pos mm", "reading: rot rad", "literal: pos mm",
         "literal: rot rad", "det J(q0) Pinocchio", "det J closed form", "det_s"], rows))


def sec_poles():
    """Discrete closed loop of e'' = u with u held over T = 10 ms (exact ZOH)."""
    rows = []
    k, mu = 15.0, 17.0
    for T in (0.001, 0.010):
        A = np.array([[1.0, T], [0.0, 1.0]])
        B = np.array([[T * T / 2], [T]])
        for name, K in (("mu on e: e''+k e'+k mu e=0", np.array([[k * mu, k]])),
                        ("mu on e': e''+k mu e'+k e=0", np.array([[k, k * mu]]))):
            ev = np.linalg.eigvals(A - B @ K)
            c = np.roots([1.0, K[0, 1], K[0, 0]])
            rows.append([name, f"{T * 1000:.0f}", " ".join(f"{z:.3f}" for z in c),
                         " ".join(f"{z:.4f}" for z in ev), fmt(max(abs(ev)), 4),
                         "stable" if max(abs(ev)) < 1 else "UNSTABLE"])
    return ("### P. Closed-loop poles of the eq. (4) readings (decoupled e-dynamics, "
            "ZOH)\n\n" + table(["reading", "hold ms", "continuous poles 1/s",
                                "discrete poles", "spectral radius", ""], rows))


def traj_geometry(name, tr):
    """Geometric checks of the desired trajectory (O4_d = O6_d - r6 z6_d)."""
    ts = np.arange(0.0, tr.T + 1e-9, 0.005)
    S = [tr(t) for t in ts]
    o4 = np.array([s.p - 0.13 * s.R[:, 2] for s in S])
    p = np.array([s.p for s in S])
    v = np.array([s.v for s in S])
    t1 = tr.times[1]
    seg1 = ts <= t1 + 1e-9
    dv = 0.0
    for tj in tr.times[1:-1]:
        a, b = tr(tj - 1e-7), tr(tj + 1e-7)
        dv = max(dv, float(np.linalg.norm(a.v - b.v)), float(np.linalg.norm(a.w - b.w)))
    info = {"dv_via": dv, "vmax": float(np.max(np.linalg.norm(v, axis=1)))}
    if name in ("shoulder_1", "shoulder_2"):
        info["geom"] = f"max abs y_d seg1 {1000 * np.max(np.abs(p[seg1, 1])):.1f} mm"
    elif name == "shoulder_3":
        s2 = (ts >= tr.times[1]) & (ts <= tr.times[2])
        info["geom"] = (f"max O4_d dist to z1 on seg2 "
                        f"{1000 * np.max(np.linalg.norm(o4[s2, :2], axis=1)):.1f} mm")
    elif name.startswith("wrist"):
        info["geom"] = (f"max O4_d drift {1000 * np.max(np.linalg.norm(o4 - o4[0], axis=1)):.1f}"
                        " mm")
    else:
        s2 = (ts >= tr.times[1]) & (ts <= tr.times[2])
        info["geom"] = (f"max abs(abs O4_d - 0.66) seg2 "
                        f"{1000 * np.max(np.abs(np.linalg.norm(o4[s2], axis=1) - 0.66)):.1f} mm")
    return info


def sec_traj():
    rows = []
    exps = experiments()
    for name, e in exps.items():
        for sch in ("scalar", "coordinates", "stop"):
            tr = Trajectory(frames(e), e.durations, sch)
            g = traj_geometry(name, tr)
            s = run(e, replace(DEFAULT, scheme=sch))
            rows.append([name, sch, fmt(s["t_detect"]) + (
                f" ({s['t_detect_paper']:.2f})" if s["t_detect_paper"] else ""),
                g["geom"], fmt(g["dv_via"]), fmt(g["vmax"]), fmt(max(s["qd_max"])),
                fmt(100 * s["pos_err_max"]), fmt(1000 * s["pos_err_final"], 1), verdict(s)])
    return ("### T. Trajectory schemes (treated, other readings = orc default)\n\n" + table(
        ["experiment", "scheme", "t_detect s (paper)", "geometry of the reference",
         "max jump of v_d/w_d at vias", "max abs v_d m/s", "max qdot rad/s", "max O6 err cm",
         "final err mm", "verdict"], rows))


def sec_law():
    rows = []
    exps = experiments()
    variants = [("orc default", {}), ("eq.(29) printed sign", {"ori_sign": "printed"}),
                ("mu on e-dot", {"mu_on": "rate"}),
                ("mu on e-dot, all at 1 ms", {"mu_on": "rate", "ctrl_us": 1000, "tg_us": 1000}),
                ("TD full (30)", {"td": "full"}), ("JD full (25)-(28)", {"jd": "full"}),
                ("JD+TD full", {"jd": "full", "td": "full"}),
                ("TG not held (evaluated at CO instant)", {"tg_hold": False})]
    for name in ("shoulder_1", "shoulder_2", "wrist_1", "wrist_2", "wrist_3"):
        for tag, kw in variants:
            s = run(exps[name], replace(DEFAULT, **kw))
            rows.append(metric_row(name, tag, s, short=True))
    return "### L. Control-law readings (treated)\n\n" + table(HEAD_SHORT, rows)


def sec_y():
    rows = []
    exps = experiments()
    for name, e in exps.items():
        for yf in ("tick", "plant", "continuous", "off"):
            s = run(e, replace(DEFAULT, y_filter=yf))
            rows.append(metric_row(name, yf, s, short=True) + [fmt(meets(name, s))])
    return ("### Y. y-filter readings (treated, paper parameters, scalar scheme)\n\n"
            + table(HEAD_SHORT + ["issue-4 targets"], rows))


def sec_wrist():
    rows = []
    for split in ("equal", "proportional"):
        exps = experiments(wrist2_split=split)
        for name in ("wrist_2", "wrist_3"):
            e = exps[name]
            for sch in ("scalar", "coordinates"):
                s = run(e, replace(DEFAULT, scheme=sch))
                rows.append([name, split if name == "wrist_2" else "(1.5, 0.75, 1.5)", sch,
                             " + ".join(f"{h:.3f}" for h in e.durations),
                             fmt(s["t_detect"]) + f" ({e.t_detect_paper:.2f})",
                             fmt(s["t_min_det"]), fmt(max(s["qd_max"])),
                             fmt(100 * s["pos_err_max"]), verdict(s)])
    return ("### W. Wrist 2 duration split, wrist 3\n\n" + table(
        ["experiment", "split", "scheme", "durations s", "t_detect s (paper)",
         "t of min abs det J", "max qdot", "max O6 err cm", "verdict"], rows))


ELBOW_GRID = [(0.015, 0.001, 0.6), (0.01, 0.001, 0.3), (0.005, 0.001, 0.3), (0.003, 0.001, 0.1),
              (0.015, 0.005, 0.6), (0.015, 0.01, 0.3), (0.01, 0.05, 0.6), (0.001, 0.001, 0.1)]


def sec_elbow():
    rows = []
    for fix in ("sign", "boundary"):
        for par in ELBOW_GRID:
            e = experiments(elbow_fix=fix, elbow_params=par)["elbow"]
            s = run(e, DEFAULT)
            rows.append(metric_row("elbow", f"{fix}; det_s={par[0]} lmax={par[1]} "
                                   f"Tl={par[2]}", s, short=True))
        e = experiments(elbow_fix=fix)["elbow"]
        rows.append(metric_row("elbow", f"{fix}; untreated", run(e, untreated(DEFAULT)),
                               short=True))
    return "### E. Elbow: Rd_int^2 fix and parameters\n\n" + table(HEAD_SHORT, rows)


SEARCH = {
    "shoulder_2": [{}, {"scheme": "coordinates"}, {"y_filter": "off"},
                   {"scheme": "coordinates", "y_filter": "off"}, {"lambda_max": 0.01},
                   {"lambda_max": 0.0003}, {"mu": 40.0}, {"T_lambda": 0.3},
                   {"det_s": 0.01}, {"tg_hold": False}, {"extra_time": 0.5}],
    "shoulder_3": [{}, {"lambda_max": 0.001}, {"lambda_max": 0.0003},
                   {"lambda_max": 0.001, "mu": 40.0}, {"scheme": "stop", "lambda_max": 0.0003},
                   {"scheme": "coordinates"}, {"y_filter": "off"},
                   {"y_filter": "off", "lambda_max": 0.001}, {"extra_time": 0.5}],
    "wrist_2": [{}, {"scheme": "coordinates"}, {"y_filter": "off"},
                {"lambda_max": 0.02}, {"lambda_max": 0.05}, {"mu": 40.0}],
    "wrist_3": [{}, {"y_filter": "off"}, {"lambda_max": 0.009}, {"lambda_max": 0.02},
                {"lambda_max": 0.02, "mu": 40.0}, {"scheme": "coordinates"}],
}


def sec_search():
    rows = []
    exps = experiments()
    for name, variants in SEARCH.items():
        for kw in variants:
            s = run(exps[name], replace(DEFAULT, **kw))
            tag = ", ".join(f"{k}={v}" for k, v in kw.items()) or "orc default"
            rows.append(metric_row(name, tag, s, short=True) + [fmt(meets(name, s))])
    return ("### S. Searching readings/parameters against the issue-4 targets\n\n"
            + table(HEAD_SHORT + ["issue-4 targets"], rows))


def sec_final():
    rows = []
    cmp_rows = []
    for name, e in experiments().items():
        st = run(e, DEFAULT)
        su = run(e, untreated(DEFAULT))
        rows.append(metric_row(name, "treated", st))
        rows.append(metric_row(name, "det_s = 0", su))
        rq = max(su["qd_max"]) / max(max(st["qd_max"]), 1e-9)
        rt = max(su["tau_max"]) / max(max(st["tau_max"]), 1e-9)
        ok_u = su["joint_limit"] or rq >= 2 or rt >= 2 or su["end_reason"].startswith("blow")
        cmp_rows.append([name, fmt(meets(name, st)), fmt(rq, 1), fmt(rt, 1),
                         su["end_reason"], fmt(ok_u) if name in PAPER_EXCESSIVE else "n/a"])
    return ("### F. orc default readings, paper parameters, all seven experiments\n\n"
            + table(HEAD_FULL, rows) + "\n\n" + table(
                ["experiment", "treated meets targets", "untreated/treated max qdot",
                 "untreated/treated max tau", "untreated end", ("untreated excessive (>=2x or "
                 "limit)")], cmp_rows))


SECTIONS = {"kin": sec_kin, "poles": sec_poles, "traj": sec_traj, "law": sec_law,
            "y": sec_y, "wrist": sec_wrist, "elbow": sec_elbow, "search": sec_search,
            "final": sec_final}


def plots(outdir: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    outdir.mkdir(parents=True, exist_ok=True)
    for name, e in experiments().items():
        fig, ax = plt.subplots(2, 2, figsize=(11, 7))
        for opt, tag in ((DEFAULT, "treated"), (untreated(DEFAULT), "det_s=0")):
            r = simulate(e, opt, ROBOT)
            ax[0, 0].plot(r.t, r.det, label=f"det J {tag}")
            ax[0, 1].plot(r.t, r.pos_err * 100, label=tag)
            for j in (0, 3, 5):
                ax[1, 0].plot(r.t, r.qd[:, j], label=f"qd{j + 1} {tag}")
            if tag == "treated":
                a2 = ax[0, 0].twinx()
                a2.plot(r.t, r.lam, "k--", label="lambda")
                a2.set_ylabel("lambda")
                for i, c in enumerate("xyz"):
                    ax[1, 1].plot(r.t, r.xd6_true[:, i], "--", label=f"{c}d6")
                    ax[1, 1].plot(r.t, r.x6[:, i], label=f"{c}6")
        ax[0, 0].set_title("det J")
        ax[0, 1].set_title("O6 error (cm)")
        ax[1, 0].set_title("joint velocities 1, 4, 6")
        ax[1, 0].set_ylim(-10, 10)
        ax[1, 1].set_title("O6 reference vs actual (treated)")
        for a in ax.flat:
            a.legend(fontsize=6)
            a.grid(alpha=0.3)
        fig.suptitle(name)
        fig.tight_layout()
        fig.savefig(outdir / f"{name}.png", dpi=90)
        plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--section", action="append", choices=sorted(SECTIONS))
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument("--plots", action="store_true")
    a = ap.parse_args(argv)
    names = a.section or list(SECTIONS)
    parts = []
    for n in names:
        t0 = time.time()
        txt = SECTIONS[n]()
        parts.append(txt)
        print(txt + f"\n\n<!-- section {n}: {time.time() - t0:.1f} s -->\n", flush=True)
    if a.plots:
        plots(ROOT / "runs" / "study")
    if a.write_docs:
        body = "\n\n".join(parts)
        out = ROOT / "runs" / "study"
        out.mkdir(parents=True, exist_ok=True)
        (out / "tables.md").write_text(body + "\n")
        doc = ROOT / "docs" / "readings.md"
        begin, end = "<!-- BEGIN GENERATED TABLES -->", "<!-- END GENERATED TABLES -->"
        text = doc.read_text() if doc.exists() else f"{begin}\n{end}\n"
        if begin in text and end in text and set(names) == set(SECTIONS):
            pre, rest = text.split(begin, 1)
            _, post = rest.split(end, 1)
            doc.write_text(pre + begin + "\n\n" + "_Generated by `scripts/study_readings.py "
                           "--write-docs`; do not edit by hand._\n\n" + body + "\n\n" + end
                           + post)
            print(f"updated {doc}")
        else:
            print("docs not updated (needs every section and the markers)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
