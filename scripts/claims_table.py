"""The claims table of docs/experiments.md: every measurable statement of section 5 of RR-2654
(tests/reference/claims.py) against orc's runs, under the default readings and the alternatives
of docs/readings.md that change it. The table is written by this script (never by hand) and
tests/test_claims.py fails when the docs differ from what the runs give.

Usage: scripts/claims_table.py [--write-docs]   (ORC_CACHE_DIR makes reruns ~1 s per run)
"""
from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import numpy as np  # noqa: E402
from reference.claims import CLAIMS, Claim, Run, Runs  # noqa: E402

DOC = ROOT / "docs" / "experiments.md"
BEGIN, END = "<!-- BEGIN claims (scripts/claims_table.py) -->", "<!-- END claims -->"
# Alternative readings (docs/readings.md) run for the treated claims: name -> --set overrides.
COORDINATES = ("TG.path=coordinates",)
# Not a reading of the paper: orc's TF_SE3 posture option with lambda_max = 0.003 (docs/targets.md,
# "Staying on, tracked"; the same --set lists as tests/test_staying_on.py).
POSTURE_S3 = ("TF.posture=[1.5708, 0, 0, 0, 0, 0] rad", "TF.posture_weight=[1, 0, 0, 0, 0, 0]",
              "TF.posture_from=1.5 s", "TF.posture_until=3 s", "TF.v_max=0.003 rad",
              "TF.lambda_max=0.003", "CO.mu=30")
POSTURE_W3 = ("TF.posture=[0, 0, 0, 1.5708, 0, 0] rad", "TF.posture_weight=[0, 0, 0, 1, 0, 0]",
              "TF.posture_from=1.5 s", "TF.posture_until=2.25 s", "TF.lambda_max=0.003")
ALTERNATIVES: dict[str, dict[str, tuple[str, ...]]] = {
    "shoulder_1": {},
    "shoulder_2": {"path=coordinates": COORDINATES, "y_filter=off": ("TF.y_filter=off",)},
    "shoulder_3": {"path=coordinates": COORDINATES, "y_filter=off": ("TF.y_filter=off",),
                   "orc posture option": POSTURE_S3},
    "wrist_1": {"path=coordinates": COORDINATES},
    "wrist_2": {"path=coordinates": COORDINATES},
    "wrist_3": {"path=coordinates": COORDINATES, "y_filter=off": ("TF.y_filter=off",),
                "orc posture option": POSTURE_W3},
    "elbow": {"Rd_int2 sign": ("TG.via=[Rd_init, Rd_int1, Rd_int2_sign, Rd_fin]",),
              "path=coordinates": COORDINATES},
}


def load_runs(exp: str, sets: tuple[str, ...], untreated: bool) -> Runs:
    """The runs a claim needs, through tests/sim_runs.py (cached per process)."""
    import sim_runs

    if sets:
        return Runs(Run.load(sim_runs.run_variant(exp, sets)))
    u = Run.load(sim_runs.run(exp, "_untreated")) if untreated else None
    return Runs(Run.load(sim_runs.run(exp)), u)


def evaluate(claim: Claim) -> dict[str, tuple[str, bool]]:
    """orc's value and verdict for `claim` under 'default' and each alternative reading (treated
    claims only: the untreated runs are made under the default readings)."""
    out = {"default": claim.measure(load_runs(claim.exp, (), claim.untreated))}
    if not claim.untreated:
        for name, sets in ALTERNATIVES[claim.exp].items():
            out[name] = claim.measure(load_runs(claim.exp, sets, False))
    return out


def verdict(results: dict[str, tuple[str, bool]]) -> str:
    if results["default"][1]:
        return "holds"
    alt = [name for name, (_, ok) in results.items() if ok and name != "default"]
    return f"holds under {' / '.join(alt)}" if alt else "does not hold"


def row(claim: Claim, results: dict[str, tuple[str, bool]]) -> str:
    others = "; ".join(f"{name}: {text} ({'yes' if ok else 'no'})"
                       for name, (text, ok) in results.items() if name != "default") or "-"
    cells = (claim.key, claim.exp, claim.source, claim.quantity, claim.paper, claim.tolerance,
             results["default"][0], verdict(results), others)
    return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"


def table() -> str:
    lines = ["| claim | experiment | source (RR-2654 section 5) | orc measures | paper | tolerance | "
             "orc (default readings) | verdict | orc under other readings (holds?) |",
             "|---|---|---|---|---|---|---|---|---|"]
    lines += [row(c, evaluate(c)) for c in CLAIMS]
    return "\n".join(lines)


D3, R4 = 0.26, 0.40  # m, Table 1 (specs/robots/aid_v5.robot)


def q3_from_o4(norm: float) -> float:
    """|q3| from |O4| alone: |O4|^2 = d3^2 + r4^2 + 2 d3 r4 cos q3 (the elbow's geometry)."""
    c = (norm ** 2 - D3 ** 2 - R4 ** 2) / (2 * D3 * R4)
    return math.acos(min(1.0, c))


def elbow_row(name: str, sets: tuple[str, ...]) -> str:
    run = load_runs("elbow", sets, False).treated
    tr = run.trace
    t, q3 = tr["t"], tr["q3"]
    i = int(np.argmin(np.abs(t - 1.5)))
    norm = float(np.linalg.norm([tr["x4"][i], tr["y4"][i], tr["z4"][i]]))
    w = (t >= 1.5 - 1e-9) & (t <= 2.25 + 1e-9)
    inside = t[w][np.abs(q3[w]) <= 0.1]
    first = f"{inside[0]:.2f}" if len(inside) else "never"
    gap = 1e3 * (D3 + R4 - float(np.max(np.linalg.norm(np.c_[tr["x4"], tr["y4"], tr["z4"]][w], axis=1))))
    return (f"| {name} | {q3[i]:+.3f} | {1e3 * (D3 + R4 - norm):.2f} | {q3_from_o4(norm):.3f} | "
            f"{1e3 * tr['pos_err'][i]:.1f} | {first} | {gap:.2f} |")


def elbow_table() -> str:
    """Why q3 = 0 at 1.5 s itself holds under no reading: the run at the instant the reference
    reaches the boundary, and |q3| recomputed from |O4| alone."""
    lines = ["| elbow reading | q3 at 1.5 s (rad) | d3 + r4 - abs O4 at 1.5 s (mm) | abs q3 from abs O4 (rad) | "
             "O6 error at 1.5 s (mm) | first t in [1.5, 2.25] with abs q3 <= 0.1 (s) | "
             "closest approach of O4 to the boundary on [1.5, 2.25] (mm) |", "|---|---|---|---|---|---|---|"]
    lines.append(elbow_row("default (boundary)", ()))
    lines += [elbow_row(n, s) for n, s in ALTERNATIVES["elbow"].items()]
    return "\n".join(lines)


def document() -> str:
    """The generated block of docs/experiments.md: the claims, then the elbow's evidence."""
    return table() + "\n\n" + elbow_table()


def block(text: str) -> str:
    return f"{BEGIN}\n{text}\n{END}"


def write_docs(text: str) -> None:
    doc = DOC.read_text()
    pattern = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END), re.S)
    if not pattern.search(doc):
        raise SystemExit(f"{DOC}: no {BEGIN} ... {END} block")
    DOC.write_text(pattern.sub(lambda _: block(text), doc))


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--write-docs", action="store_true", help="replace the block in docs/experiments.md")
    args = ap.parse_args()
    text = document()
    print(text)
    if args.write_docs:
        write_docs(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
