"""Computations behind the claims that hold under no reading (docs/readings.md, "Defaults
chosen by the claims"): the inverse-kinematic solutions of shoulder 2's final frame, and the
mean axis-4 velocity each needs over segment 2 (q4 = 0 at 1.5 s: segment 1 keeps the attitude).
Independent of orc: FK by chained DH (tests/reference/robot.py), Newton iterations from random
seeds within Table 1's ranges. --write-docs replaces the IK block of docs/readings.md.

Usage: scripts/study_claims.py [--write-docs] [--seeds N]
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from reference import so3  # noqa: E402
from reference.robot import fk_dh, read_robot_file  # noqa: E402

DOC = ROOT / "docs" / "readings.md"
BEGIN, END = "<!-- BEGIN IK (scripts/study_claims.py) -->", "<!-- END IK -->"
RD_FIN = np.array([[0.0, -1.0, 0.0, 0.13], [0.0, 0.0, 1.0, 0.399], [-1.0, 0.0, 0.0, 0.449]])
Q0 = np.array([0.0, -1.57, 1.57, 0.0, -1.57, 0.0])  # shoulder 2's initial configuration
SEGMENT2 = 1.5  # s


def pose_error(q: np.ndarray, T: np.ndarray) -> np.ndarray:
    F = fk_dh(q)
    Re = F[:3, :3] @ T[:3, :3].T
    return np.r_[F[:3, 3] - T[:3, 3], so3.vee(0.5 * (Re - Re.T))]


def newton(T: np.ndarray, q: np.ndarray, iters: int = 60) -> np.ndarray | None:
    h = 1e-7
    for _ in range(iters):
        e = pose_error(q, T)
        if np.linalg.norm(e) < 1e-11:
            # sin-based orientation error also vanishes at rotations by pi: keep true solutions
            return q if so3.angle(fk_dh(q)[:3, :3] @ T[:3, :3].T) < 1e-6 else None
        J = np.column_stack([(pose_error(q + h * np.eye(6)[j], T) - e) / h for j in range(6)])
        q = q - np.linalg.lstsq(J, e, rcond=None)[0]
    return None


def solutions(T: np.ndarray, seeds: int) -> list[np.ndarray]:
    rng = read_robot_file(ROOT / "specs" / "robots" / "aid_v5.robot")["range"]
    lo, hi = np.array([r[0] for r in rng]), np.array([r[1] for r in rng])
    gen, out = np.random.default_rng(0), []
    for _ in range(seeds):
        q = newton(T, gen.uniform(lo, hi))
        if q is None:
            continue
        q = (q + np.pi) % (2 * np.pi) - np.pi
        inside = np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9)
        if inside and not any(np.allclose(q, s, atol=1e-6) for s in out):
            out.append(q)
    return sorted(out, key=lambda s: (s[3], s[0]))


def table(seeds: int) -> str:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = so3.nearest_rotation(RD_FIN[:, :3]), RD_FIN[:, 3]
    lines = ["| solution q (rad) | q - q0 (rad) | dq4 over segment 2 (rad) | mean qdot4 needed (rad/s) |",
             "|---|---|---|---|"]
    for q in solutions(T, seeds):
        d = q - Q0
        lines.append(f"| {' '.join(f'{v:+.3f}' for v in q)} | {' '.join(f'{v:+.3f}' for v in d)} | "
                     f"{d[3]:+.3f} | {d[3] / SEGMENT2:+.2f} |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument("--seeds", type=int, default=600)
    args = ap.parse_args()
    text = table(args.seeds)
    print(text)
    if args.write_docs:
        doc = DOC.read_text()
        pattern = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END), re.S)
        DOC.write_text(pattern.sub(lambda _: f"{BEGIN}\n{text}\n{END}", doc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
