"""The statements of section 5 of RR-2654 (the experiments), one :class:`Claim` each.

A claim names where it comes from (figure or sentence), the quantity orc measures, the paper's
value, a declared tolerance and how orc measures it on a run. :func:`evaluate` turns a claim
and orc's runs into (orc's value as text, holds?). The measures read the trace written by
`orc run` (control instants, 10 ms) and its summary.json (peaks over the active run); nothing
here runs orc (scripts/claims_table.py and tests/test_claims.py do).

Declared tolerances, decided from what the paper's plots can show, not from orc's numbers:
* times read off a plot (detection instants): +-0.1 s; coincidences ("the determinant vanishes
  when O4 is on z1"): +-0.05 s;
* "approximately 2 rad/s", "-0.4 rad/s" (peaks read off a plot): same sign, +-30 %;
* "equal to zero" for a position on a plot of metres: 20 mm; for det J (plots of 0 to about
  0.03): |det J| <= 0.005, a fifth of the paper's det_s = 0.025; for q3 and q5 (plots of
  radians): 0.1 rad; q3 = 0.1 rad puts O4 0.8 mm inside the boundary |O4| = d3 + r4;
* "feasible", "acceptable" joint velocities: below 10 rad/s; "smooth", "satisfactory",
  "as expected" tracking: max O6 error below 20 mm (the targets of issue 4);
* "excessive" without treatment: at least twice the treated peak on that axis;
* lambda "evolution described by (33)": within 1 % of lambda_max of eq. (33) with the quintic xi,
  from the detection to the end of the ramp or the exit from the region, the ramp starting at the
  detection instant or one control period (10 ms) later.
"""
from __future__ import annotations

import csv
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

T_TOL, T_COINCIDE = 0.1, 0.05  # s
PEAK_REL = 0.30
ZERO_POS, ZERO_DET, ZERO_ANGLE = 0.020, 0.005, 0.1  # m, -, rad
FEASIBLE_QD, SMOOTH_ERR, EXCESSIVE = 10.0, 0.020, 2.0  # rad/s, m, ratio
LAMBDA_REL = 0.01
LAMBDA_DELAYS = (0.0, 0.010)  # s: the ramp starts at the detection or one control period later


@dataclass
class Run:
    """One orc run: its trace (numeric columns) and its summary."""
    trace: dict
    summary: dict

    @classmethod
    def load(cls, directory: Path) -> Run:
        import json

        with open(directory / "trace.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        keys = [k for k in rows[0] if k not in ("state", "events")]
        trace = {k: np.array([float(r[k]) for r in rows]) for k in keys}
        return cls(trace, json.loads((directory / "summary.json").read_text()))

    def window(self, col: str, t0: float = -1.0, t1: float = 1e9) -> np.ndarray:
        t = self.trace["t"]
        return self.trace[col][(t >= t0 - 1e-9) & (t <= t1 + 1e-9)]

    def t_at(self, col: str, fn=np.argmin, t1: float = 1e9) -> float:
        t = self.trace["t"]
        m = t <= t1 + 1e-9
        return float(t[m][fn(self.trace[col][m])])


@dataclass
class Runs:
    """The treated run of a reading and, where the claim needs it, the untreated one."""
    treated: Run
    untreated: Run | None = None


Measure = Callable[[Runs], "tuple[str, bool]"]


@dataclass(frozen=True)
class Claim:
    key: str
    exp: str
    source: str       # figure / sentence of section 5
    quantity: str     # what orc measures
    paper: str        # the paper's value, as printed
    tolerance: str    # the declared tolerance
    measure: Measure
    untreated: bool = False  # needs the untreated run (det_s = 0) as well


# ---- measures (each returns orc's value as text and whether the claim holds)

def detect(paper: float) -> Measure:
    def m(r: Runs) -> tuple[str, bool]:
        t = r.treated.summary["t_detect"]
        return ("-" if t is None else f"{t:.2f} s"), t is not None and abs(t - paper) <= T_TOL
    return m


def coincide(a: str, b: str) -> Measure:
    """argmin |a| and argmin |b| at the same instant (columns or 'rho4' = hypot(x4, y4))."""
    def m(r: Runs) -> tuple[str, bool]:
        ta, tb = (_argmin_abs(r.treated, c) for c in (a, b))
        return f"{ta:.2f} s / {tb:.2f} s", abs(ta - tb) <= T_COINCIDE
    return m


def _col(run: Run, c: str) -> np.ndarray:
    tr = run.trace
    return np.hypot(tr["x4"], tr["y4"]) if c == "rho4" else tr[c]


def _argmin_abs(run: Run, c: str) -> float:
    return float(run.trace["t"][np.argmin(np.abs(_col(run, c)))])


def signed_peak(joint: int, paper: float) -> Measure:
    """The joint velocity of largest magnitude, with its sign; the range in brackets."""
    def m(r: Runs) -> tuple[str, bool]:
        qd = r.treated.trace[f"qd{joint}"]
        peak = float(qd[np.argmax(np.abs(qd))])
        ok = math.copysign(1, peak) == math.copysign(1, paper) and abs(peak - paper) <= PEAK_REL * abs(paper)
        return f"{peak:+.2f} rad/s ({qd.min():+.2f} to {qd.max():+.2f})", ok
    return m


def excessive(axes: tuple[int, ...], key: str) -> Measure:
    """Untreated over treated peak per axis (key 'max_qd' or 'max_tau'); the named axes must be
    at least EXCESSIVE times the treated peak. orc's value lists every axis that is."""
    def m(r: Runs) -> tuple[str, bool]:
        u, t = r.untreated.summary[key], r.treated.summary[key]
        ratio = [a / max(b, 1e-9) for a, b in zip(u, t)]
        over = [i + 1 for i, x in enumerate(ratio) if x >= EXCESSIVE]
        named = " ".join(f"{ratio[i - 1]:.1f}x" for i in axes)
        return f"axes {', '.join(map(str, over)) or 'none'} ({named} on {', '.join(map(str, axes))})", \
            all(i in over for i in axes)
    return m


def untreated_sing_instant(paper: float) -> Measure:
    """Untreated: the first instant |det J| reaches its minimum over the active run up to the
    first local minimum below ZERO_DET (the run is chaotic afterwards)."""
    def m(r: Runs) -> tuple[str, bool]:
        run = r.untreated
        d = np.abs(run.trace["detJ"])
        below = np.nonzero(d <= ZERO_DET)[0]
        if len(below) == 0:
            return f"min |det J| {d.min():.4f}", False
        i = below[0]
        while i + 1 < len(d) and d[i + 1] < d[i]:
            i += 1
        t = float(run.trace["t"][i])
        return f"{t:.2f} s (|det J| {d[i]:.1e})", abs(t - paper) <= T_TOL
    return m


def max_abs_in(col: str, t0: float, t1: float, bound: float, fmt: str) -> Measure:
    """max |col| over [t0, t1] below bound; fmt formats the value (e.g. '{:.4f}')."""
    def m(r: Runs) -> tuple[str, bool]:
        v = float(np.max(np.abs(_col_window(r.treated, col, t0, t1))))
        return fmt.format(v), v <= bound
    return m


def _col_window(run: Run, col: str, t0: float, t1: float) -> np.ndarray:
    t = run.trace["t"]
    return _col(run, col)[(t >= t0 - 1e-9) & (t <= t1 + 1e-9)]


def increases(col: str, t0: float, t1: float) -> Measure:
    """col(t1) > col(t0) and no decrease larger than 1 mm in between."""
    def m(r: Runs) -> tuple[str, bool]:
        v = r.treated.window(col, t0, t1)
        drop = float(np.max(np.maximum.accumulate(v) - v))
        return f"{v[0]:.3f} -> {v[-1]:.3f} m (largest drop {1e3 * drop:.1f} mm)", v[-1] > v[0] and drop <= 1e-3
    return m


def endpoints(col: str, a: float, b: float, tol: float) -> Measure:
    def m(r: Runs) -> tuple[str, bool]:
        v = r.treated.trace[col]
        return f"{v[0]:.3f} -> {v[-1]:.3f} m", abs(v[0] - a) <= tol and abs(v[-1] - b) <= tol
    return m


def summary_below(key: str, bound: float, unit: str, scale: float = 1.0) -> Measure:
    def m(r: Runs) -> tuple[str, bool]:
        v = r.treated.summary[key]
        v = max(v) if isinstance(v, list) else v
        return f"{scale * v:.{1 if scale != 1 else 2}f} {unit}", v < bound
    return m


def no_added_error(tol: float) -> Measure:
    def m(r: Runs) -> tuple[str, bool]:
        a, b = r.treated.summary["max_pos_err"], r.untreated.summary["max_pos_err"]
        return f"{1e3 * a:.1f} vs {1e3 * b:.1f} mm", a - b <= tol
    return m


def xi(s: np.ndarray) -> np.ndarray:
    """The quintic of eq. (33) (paper-notes: a quadratic cannot be C2): 0 -> 1 on [0, 1]."""
    s = np.clip(s, 0.0, 1.0)
    return s ** 3 * (10 - 15 * s + 6 * s ** 2)


def lambda_ramp(lambda_max: float, T_lambda: float) -> Measure:
    """lambda = 0 before the detection, then lambda_max xi((t - t0) / T_lambda) until the ramp
    ends or the region is left (the first sing_out), within LAMBDA_REL of lambda_max, with the
    ramp starting at t0 = t_detect or one control period later (LAMBDA_DELAYS: the paper does not
    say when the T1 exception reaches TF; orc applies it at the next activation)."""
    def m(r: Runs) -> tuple[str, bool]:
        run = r.treated
        td, tout = run.summary["t_detect"], run.summary["events"].get("sing_out")
        if td is None:
            return "no detection", False
        fits = [(_ramp_dev(run, lambda_max, T_lambda, td + d, tout), d) for d in LAMBDA_DELAYS]
        (dev, t1, end), delay = min(fits)
        before = float(np.max(np.abs(run.trace["lambda"][run.trace["t"] < td - 1e-9]), initial=0.0))
        return (f"{100 * dev:.2f} % of lambda_max, start t_detect + {1e3 * delay:.0f} ms, up to "
                f"{t1:.2f} s ({end})"), before == 0.0 and dev <= LAMBDA_REL
    return m


def _ramp_dev(run: Run, lambda_max: float, T_lambda: float, t0: float, tout: float | None):
    t, lam = run.trace["t"], run.trace["lambda"]
    t1 = t0 + T_lambda if tout is None else min(t0 + T_lambda, tout)
    w = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    dev = float(np.max(np.abs(lam[w] - lambda_max * xi((t[w] - t0) / T_lambda)))) / lambda_max
    return dev, t1, ("ramp end" if t1 == t0 + T_lambda else "exit")


def reference_flat(col: str, t0: float, t1: float, tol: float) -> Measure:
    """The reference trajectory's coordinate stays at its value at t0 over [t0, t1]."""
    def m(r: Runs) -> tuple[str, bool]:
        v = r.treated.window(col, t0, t1)
        dev = float(np.max(np.abs(v - v[0])))
        return f"{1e3 * dev:.1f} mm", dev <= tol
    return m


# ---- the claims of section 5, in the paper's order

def _c(key, exp, source, quantity, paper, tolerance, measure, untreated=False) -> Claim:
    return Claim(key, exp, source, quantity, paper, tolerance, measure, untreated)


def _mm(col: str, t0: float, t1: float, bound: float) -> Measure:
    def m(r: Runs) -> tuple[str, bool]:
        v = float(np.max(np.abs(_col_window(r.treated, col, t0, t1))))
        return f"{1e3 * v:.1f} mm", v <= bound
    return m


def _min_mm(col: str, bound: float) -> Measure:
    def m(r: Runs) -> tuple[str, bool]:
        v = float(np.min(np.abs(_col(r.treated, col))))
        return f"{1e3 * v:.1f} mm", v <= bound
    return m


def _shoulder() -> list[Claim]:
    return [
        _c("s1.detect", "shoulder_1", "5.1.2 traj. 1, fig. 4b", "detection instant", "1.4 s", "+-0.1 s", detect(1.4)),
        _c("s1.on_z1", "shoulder_1", "fig. 4b-c: det J vanishes when O4 is on z1",
           "argmin |det J| / argmin |O4 xy|", "same instant", "+-0.05 s", coincide("detJ", "rho4")),
        _c("s1.no_error", "shoulder_1", "'followed without any additional error due to the smoothing'",
           "max O6 error, treated vs untreated", "no added error", "<= 1 mm more", no_added_error(1e-3), True),
        _c("s1.x6", "shoulder_1", "fig. 4d: x of O6 from -0.13 to 0.39 m", "x6 at start -> end",
           "-0.13 -> 0.39 m", "+-5 mm", endpoints("x6", -0.13, 0.39, 5e-3)),
        _c("s2.y_flat", "shoulder_2", "5.1.2 traj. 2: first part x evolves, y constant",
           "max |y_d - y_d(0)| on [0, 1.5 s]", "0", "<= 1 mm", reference_flat("yd6", 0.0, 1.5, 1e-3)),
        _c("s2.u_sing", "shoulder_2", "fig. 5b: untreated, det J = 0 reached at 1.5 s",
           "first minimum of |det J| below 0.005", "1.5 s", "+-0.1 s", untreated_sing_instant(1.5), True),
        _c("s2.u_axes", "shoulder_2", "5.1.2: untreated, excessive on axes 1, 4 and 6 (fig. 5)",
           "axes with untreated peak |qdot| >= 2x treated", "1, 4, 6", ">= 2x", excessive((1, 4, 6), "max_qd"), True),
        _c("s2.detect", "shoulder_2", "fig. 6a", "detection instant", "0.6 s", "+-0.1 s", detect(0.6)),
        _c("s2.lambda", "shoulder_2", "fig. 6a: lambda as eq. (33)", "lambda - lambda_max xi((t - t0) / T_lambda)",
           "lambda_max = 0.001", "+-1 %, start +0 or +10 ms", lambda_ramp(0.001, 0.6)),
        _c("s2.point_A", "shoulder_2", "fig. 6b: O4 passes on z1 (point A)", "min |O4 xy|", "0",
           "<= 20 mm", _min_mm("rho4", ZERO_POS)),
        _c("s2.qd1", "shoulder_2", "fig. 6d: peak about 2 rad/s, first axis", "signed peak qdot1",
           "about 2 rad/s", "same sign, +-30 %", signed_peak(1, 2.0)),
        _c("s2.qd4", "shoulder_2", "fig. 6f: -0.4 rad/s for the second one (axis 4)", "signed peak qdot4",
           "-0.4 rad/s", "same sign, +-30 %", signed_peak(4, -0.4)),
        _c("s2.feasible", "shoulder_2", "'joint velocities stay at an acceptable level'", "max |qdot|",
           "acceptable", "< 10 rad/s", summary_below("max_qd", FEASIBLE_QD, "rad/s")),
        _c("s2.smooth", "shoulder_2", "fig. 7: 'a smooth trajectory tracking'", "max O6 error",
           "smooth", "< 20 mm", summary_below("max_pos_err", SMOOTH_ERR, "mm", 1e3)),
        _c("s3.u_excessive", "shoulder_3", "fig. 8: untreated, excessive torques, infeasible velocities",
           "axes with untreated peak |qdot| >= 2x treated", "axis 1 (plotted)", ">= 2x",
           excessive((1,), "max_qd"), True),
        _c("s3.detect", "shoulder_3", "fig. 9a", "detection instant", "0.6 s", "+-0.1 s", detect(0.6)),
        _c("s3.lambda", "shoulder_3", "fig. 9a: lambda as eq. (33)", "lambda - lambda_max xi((t - t0) / T_lambda)",
           "lambda_max = 0.05", "+-1 %, start +0 or +10 ms", lambda_ramp(0.05, 0.6)),
        _c("s3.on_z1", "shoulder_3", "fig. 9b: O4 x, y about 0 between 1.5 s and 3 s",
           "max |O4 xy| on [1.5, 3 s]", "0", "<= 20 mm", _mm("rho4", 1.5, 3.0, ZERO_POS)),
        _c("s3.z_up", "shoulder_3", "fig. 9b: 'while the z coordinate increases'", "z4 on [1.5, 3 s]",
           "increases", "no drop > 1 mm", increases("z4", 1.5, 3.0)),
        _c("s3.feasible", "shoulder_3", "'the joint velocities remain always feasible'", "max |qdot|",
           "feasible", "< 10 rad/s", summary_below("max_qd", FEASIBLE_QD, "rad/s")),
        _c("s3.satisfactory", "shoulder_3", "fig. 10: 'tracking is satisfactory'", "max O6 error",
           "satisfactory", "< 20 mm", summary_below("max_pos_err", SMOOTH_ERR, "mm", 1e3)),
    ]


def _wrist_elbow() -> list[Claim]:
    return [
        _c("w1.q5", "wrist_1", "fig. 12b-c: det J vanishes when q5 = 0", "argmin |det J| / argmin |q5|",
           "same instant", "+-0.05 s", coincide("detJ", "q5")),
        _c("w1.smooth", "wrist_1", "fig. 12d: x, z of O6 'vary smoothly as expected'", "max O6 error",
           "smooth", "< 20 mm", summary_below("max_pos_err", SMOOTH_ERR, "mm", 1e3)),
        _c("w2.u_axes", "wrist_2", "fig. 13: untreated, torques on axes 4 and 6 excessive",
           "axes with untreated peak |tau| >= 2x treated", "4, 6", ">= 2x", excessive((4, 6), "max_tau"), True),
        _c("w2.detect", "wrist_2", "fig. 14b", "detection instant", "0.9 s", "+-0.1 s", detect(0.9)),
        _c("w2.lambda", "wrist_2", "fig. 14b: lambda as eq. (33)", "lambda - lambda_max xi((t - t0) / T_lambda)",
           "lambda_max = 0.009", "+-1 %, start +0 or +10 ms", lambda_ramp(0.009, 0.7)),
        _c("w2.feasible", "wrist_2", "'the angular velocities are realizable'", "max |qdot|",
           "realizable", "< 10 rad/s", summary_below("max_qd", FEASIBLE_QD, "rad/s")),
        _c("w3.u_axes", "wrist_3", "fig. 15: untreated, 'the same effects on axis 4 and 6'",
           "axes with untreated peak |tau| >= 2x treated", "4, 6", ">= 2x", excessive((4, 6), "max_tau"), True),
        _c("w3.detect", "wrist_3", "5.2.3", "detection instant", "1.05 s", "+-0.1 s", detect(1.05)),
        _c("w3.lambda", "wrist_3", "fig. 16a: lambda as eq. (33)", "lambda - lambda_max xi((t - t0) / T_lambda)",
           "lambda_max = 0.05", "+-1 %, start +0 or +10 ms", lambda_ramp(0.05, 0.7)),
        _c("w3.detJ", "wrist_3", "fig. 16: second part, 'the jacobian determinant is equal to zero'",
           "max |det J| on [1.5, 2.25 s]", "0", "<= 0.005", max_abs_in("detJ", 1.5, 2.25, ZERO_DET, "{:.4f}")),
        _c("w3.q5", "wrist_3", "5.2.3: 'actually stays on the singular configuration' (q5 = 0)",
           "max |q5| on [1.5, 2.25 s]", "0", "<= 0.1 rad", max_abs_in("q5", 1.5, 2.25, ZERO_ANGLE, "{:.3f} rad")),
        _c("w3.feasible", "wrist_3", "fig. 16c: 'joint velocities remain always feasible'", "max |qdot|",
           "feasible", "< 10 rad/s", summary_below("max_qd", FEASIBLE_QD, "rad/s")),
        _c("el.q3", "elbow", "fig. 17c: q(3) = 0 between 1.5 s and 2.25 s", "max |q3| on [1.5, 2.25 s]",
           "0", "<= 0.1 rad", max_abs_in("q3", 1.5, 2.25, ZERO_ANGLE, "{:.3f} rad")),
        _c("el.q3_settled", "elbow", "fig. 17c, after 0.1 s on the boundary", "max |q3| on [1.6, 2.25 s]",
           "0", "<= 0.1 rad", max_abs_in("q3", 1.6, 2.25, ZERO_ANGLE, "{:.3f} rad")),
        _c("el.detJ", "elbow", "fig. 17b: det(J) = 0 between 1.5 s and 2.25 s", "max |det J| on [1.5, 2.25 s]",
           "0", "<= 0.005", max_abs_in("detJ", 1.5, 2.25, ZERO_DET, "{:.4f}")),
        _c("el.detJ_settled", "elbow", "fig. 17b, after 0.1 s on the boundary", "max |det J| on [1.6, 2.25 s]",
           "0", "<= 0.005", max_abs_in("detJ", 1.6, 2.25, ZERO_DET, "{:.4f}")),
        _c("el.smooth", "elbow", "'joint velocities vary smoothly'", "max |qdot|", "smooth", "< 10 rad/s",
           summary_below("max_qd", FEASIBLE_QD, "rad/s")),
        _c("el.tracked", "elbow", "'the reference trajectory is tracked as expected'", "max O6 error",
           "as expected", "< 20 mm", summary_below("max_pos_err", SMOOTH_ERR, "mm", 1e3)),
    ]


CLAIMS: list[Claim] = _shoulder() + _wrist_elbow()
