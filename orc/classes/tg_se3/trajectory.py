"""TG_SE3's trajectory: via frames and durations -> per-segment polynomial constants.

Scheme (docs/simulation.md, "Trajectories"): one scalar path parameter s(t) runs from 0 to n
(n segments) with s = k at via frame k, at rest (s' = s'' = 0) at both ends and C2 at the via
points. interpolation = quintic: each segment its own rest-to-rest quintic 10r^3 - 15r^4 + 6r^5
(a single segment: the paper's case study 1); spline44 / spline434: first and last segments of
degree 4, those in between of degree 3, one linear system for all (2 segments: 4-4, 3: 4-3-4);
auto: quintic for one segment, else the spline. Segment k applies eq. (32) with its local
parameter r = s - k: P = P_k + r (P_{k+1} - P_k), A = A_k Rot(u_k, r Theta_k). With
path = coordinates, each position coordinate gets its own spline through the via values instead
(the attitude still follows eq. (32) with r).
Rotations are projected on SO(3) (nearest rotation: the polar factor) before use: printed frames
are rounded. Every number is computed in orc.portable's arithmetic, so that the coefficients, which
reach params.txt, are the same on every machine.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ... import portable as pt
from ...portable import Mat, Vec


@dataclass(frozen=True)
class Segment:
    t0: float  # s
    T: float  # s
    r: tuple[float, ...]  # 6 coefficients of r(tau), tau = t - t0
    pc: tuple[tuple[float, ...], ...]  # 3 x 6 position polynomial coefficients (m)
    A0: tuple[tuple[float, ...], ...]  # 3x3
    u: tuple[float, float, float]
    theta: float  # rad


def log_so3(R: Mat) -> tuple[Vec, float]:
    """Axis (unit) and angle in [0, pi] of a rotation."""
    c = (pt.fsum((R[0][0], R[1][1], R[2][2])) - 1.0) / 2.0
    w = pt.vex_of_antisymmetric(R)
    s = pt.norm(w)
    theta = pt.atan2(s, max(-1.0, min(1.0, c)))
    if theta < 1e-12:
        return [0.0, 0.0, 1.0], 0.0
    if s > 1e-6:
        return [x / s for x in w], theta
    # near pi: axis from the symmetric part B = (R + I) / 2, its largest diagonal entry's column
    B = [[(R[i][j] + (1.0 if i == j else 0.0)) / 2.0 for j in range(3)] for i in range(3)]
    k = max(range(3), key=lambda i: B[i][i])
    u = [B[i][k] / math.sqrt(max(B[k][k], 1e-300)) for i in range(3)]
    n = pt.norm(u)
    return [x / n for x in u], theta


def degrees(n: int, interpolation: str) -> list[int]:
    if interpolation == "quintic" or (interpolation == "auto" and n == 1):
        return [5] * n
    if n == 1:
        return [5]
    return [4] + [3] * (n - 2) + [4]


def spline(values: list[float], durations: list[float], degs: list[int]) -> list[list[float]]:
    """Coefficients (6 per segment, local time) through `values` at the knots, rest at both ends,
    C2 at inner knots. Quintic segments are rest-to-rest on their own."""
    n = len(durations)
    if all(d == 5 for d in degs):
        out = []
        for k in range(n):
            h, T = values[k + 1] - values[k], durations[k]
            out.append([values[k], 0.0, 0.0, 10 * h / pt.ipow(T, 3), -15 * h / pt.ipow(T, 4),
                        6 * h / pt.ipow(T, 5)])
        return out
    offs = [0]
    for d in degs:
        offs.append(offs[-1] + d + 1)
    A: list[list[float]] = []
    b: list[float] = []

    def row(k: int, tau: float, der: int) -> list[float]:
        r = [0.0] * offs[-1]
        for p in range(der, degs[k] + 1):
            r[offs[k] + p] = math.factorial(p) / math.factorial(p - der) * pt.ipow(tau, p - der)
        return r

    for k in range(n):
        A += [row(k, 0.0, 0), row(k, durations[k], 0)]
        b += [values[k], values[k + 1]]
    A += [row(0, 0.0, 1), row(0, 0.0, 2), row(n - 1, durations[-1], 1), row(n - 1, durations[-1], 2)]
    b += [0.0] * 4
    for k in range(n - 1):
        for der in (1, 2):
            A.append([x - y for x, y in zip(row(k, durations[k], der), row(k + 1, 0.0, der))])
            b.append(0.0)
    x = pt.solve(A, b)
    return [list(x[offs[k]:offs[k + 1]]) + [0.0] * (5 - degs[k]) for k in range(n)]


def segments(via: list[Mat], durations: list[float], interpolation: str,
             path: str) -> list[Segment]:
    """via: 3x4 arrays [R | p]; len(durations) == len(via) - 1 (checked by the caller)."""
    n = len(durations)
    degs = degrees(n, interpolation)
    s = spline([float(k) for k in range(n + 1)], durations, degs)
    R = [pt.nearest_rotation([row[:3] for row in v[:3]]) for v in via]
    P = [[float(row[3]) for row in v[:3]] for v in via]
    coord = ([spline([float(p[c]) for p in P], durations, degs) for c in range(3)]
             if path == "coordinates" else None)
    out, t0 = [], 0.0
    for k in range(n):
        r = list(s[k])
        r[0] -= k
        dp = [a - b for a, b in zip(P[k + 1], P[k])]
        if coord is None:
            pc = [[P[k][c] + dp[c] * r[0]] + [dp[c] * x for x in r[1:]] for c in range(3)]
        else:
            pc = [coord[c][k] for c in range(3)]
        u, th = log_so3(pt.matmul(pt.transpose(R[k]), R[k + 1]))
        out.append(Segment(t0, durations[k], tuple(float(x) for x in r),
                           tuple(tuple(float(x) for x in row) for row in pc),
                           tuple(tuple(float(x) for x in row) for row in R[k]),
                           (float(u[0]), float(u[1]), float(u[2])), float(th)))
        t0 += durations[k]
    return out
