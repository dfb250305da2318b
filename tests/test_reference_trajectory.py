"""TG_SE3 reference: quintic, 4-4 / 4-3-4 via-point splines, eq. (32) geometry."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.reference import so3
from tests.reference.experiments import experiments, frames
from tests.reference.trajectory import (
    ScalarSpline,
    Trajectory,
    poly_eval,
    quintic,
    via_spline,
)

RNG = np.random.default_rng(3)


def test_quintic_c2_by_finite_differences():
    h = 1e-5
    for s in np.linspace(0.01, 0.99, 25):
        _x, dx, ddx = quintic(s)
        assert (quintic(s + h)[0] - quintic(s - h)[0]) / (2 * h) == pytest.approx(dx, abs=1e-6)
        assert (quintic(s + h)[1] - quintic(s - h)[1]) / (2 * h) == pytest.approx(ddx, abs=1e-5)
    assert quintic(0.0) == (0.0, 0.0, 0.0) and quintic(1.0) == (1.0, 0.0, 0.0)
    # derivatives vanish continuously at both ends (C2 with the constant extensions)
    assert max(abs(v) for v in quintic(1e-4)[1:]) < 1e-2
    assert max(abs(v) for v in quintic(1 - 1e-4)[1:]) < 1e-2


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_via_spline_rest_ends_and_c2(n):
    t = np.concatenate([[0.0], np.cumsum(RNG.uniform(0.5, 2.0, n))])
    v = RNG.normal(size=n + 1)
    c = via_spline(t, v)
    degs = [len(ci) - 1 for ci in c]
    if n == 1:
        assert degs == [5]
    else:
        assert degs[0] == 4 and degs[-1] == 4 and all(d == 3 for d in degs[1:-1])
    sp = ScalarSpline(t, v)
    assert np.allclose(sp(t[0] + 1e-12), (v[0], 0, 0), atol=1e-9)
    end = poly_eval(c[-1], t[-1] - t[-2])
    assert np.allclose(end, (v[-1], 0, 0), atol=1e-9)
    for j in range(1, n):
        left = poly_eval(c[j - 1], t[j] - t[j - 1])
        right = poly_eval(c[j], 0.0)
        assert np.allclose(left, right, atol=1e-9)
        assert left[0] == pytest.approx(v[j])
        # finite differences straddling the knot agree with the analytic derivative
        h = 1e-5
        fd = (sp(t[j] + h)[0] - sp(t[j] - h)[0]) / (2 * h)
        assert fd == pytest.approx(left[1], abs=1e-6)


def _fd_check(tr, ts):
    h = 1e-6
    for t in ts:
        a, b, s = tr(t - h), tr(t + h), tr(t)
        assert np.allclose((b.p - a.p) / (2 * h), s.v, atol=1e-5)
        assert np.allclose(so3.log(b.R @ a.R.T) / (2 * h), s.w, atol=1e-5)
        assert np.allclose((b.v - a.v) / (2 * h), s.a, atol=1e-3)


@pytest.mark.parametrize("scheme", ["scalar", "coordinates", "stop"])
def test_trajectory_derivatives(scheme):
    for name in ("shoulder_3", "wrist_2", "elbow"):
        e = experiments()[name]
        tr = Trajectory(frames(e), e.durations, scheme)
        ts = [t for t in np.linspace(0.05, tr.T - 0.05, 17)
              if np.min(np.abs(tr.times - t)) > 1e-3]
        _fd_check(tr, ts)
        for F, tj in zip(frames(e), tr.times):
            s = tr(tj)
            assert np.allclose(s.p, F[:3, 3], atol=1e-9)
            assert np.allclose(s.R, F[:3, :3], atol=1e-8)
        assert np.allclose(tr(tr.T).v, 0) and tr(tr.T).done


def test_scalar_scheme_keeps_the_geometry_of_eq32():
    e = experiments()["shoulder_2"]
    tr = Trajectory(frames(e), e.durations, "scalar")
    for t in np.linspace(0, 1.5, 31):
        s = tr(t)
        assert abs(s.p[1]) < 1e-12            # "y remaining constant"
    F = frames(e)
    for t in np.linspace(1.5, 3.0, 31):      # second segment: straight line, one axis
        s = tr(t)
        d = F[2][:3, 3] - F[1][:3, 3]
        r = s.p - F[1][:3, 3]
        assert np.linalg.norm(np.cross(r, d)) < 1e-12
    e3 = experiments()["shoulder_3"]
    tr3 = Trajectory(frames(e3), e3.durations, "scalar")
    o4 = [tr3(t).p - 0.13 * tr3(t).R[:, 2] for t in np.linspace(1.5, 3.0, 31)]
    assert max(np.linalg.norm(p[:2]) for p in o4) < 1.5e-3   # O4_d on z1


def test_coordinates_scheme_is_c1_at_vias():
    e = experiments()["shoulder_2"]
    tr = Trajectory(frames(e), e.durations, "coordinates")
    a, b = tr(1.5 - 1e-7), tr(1.5 + 1e-7)
    assert np.allclose(a.v, b.v, atol=1e-5) and np.allclose(a.w, b.w, atol=1e-5)
    trs = Trajectory(frames(e), e.durations, "scalar")
    a, b = trs(1.5 - 1e-7), trs(1.5 + 1e-7)
    assert np.linalg.norm(a.v - b.v) > 0.1     # the scalar scheme has a corner
