"""The RK4 stages' trigonometry (the robot header's trig_shift, angle addition from the step's
start) against sin/cos in extended precision (numpy's longdouble, 64-bit mantissa: libm's sinl),
and the forward dynamics taking it against the one computing its own.

trig_shift(trig(q0), q, dq) gives cos/sin at q0 + dq; the plant passes q = fl(q0 + dq), the
stage angle it always had. Against the exact sum the error must be at the rounding of the sums
(<= 2 ulp of 1); against libm at q it may also differ by the rounding of q0 + dq itself (half an
ulp of q). A step past the series' range (|dq| > 1/32) or a NaN takes libm's at q: identical.
"""
from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

try:
    from test_model_support import CXX, CXXFLAGS, eigen_include, generated_header, robot
except ImportError:  # tests/ imported as a package
    from tests.test_model_support import CXX, CXXFLAGS, eigen_include, generated_header, robot

DRIVER = r"""
#include <cstdio>
#include "robot_aid_v5.hpp"
using R = orc::robots::robot_AID_V5;
int main() {
  R::Vec q0, dq, qd, tau, a, b;
  R::Data d;
  while (true) {
    for (int i = 0; i < 6; ++i) if (std::scanf("%lf %lf", &q0(i), &dq(i)) != 2) return 0;
    const R::Vec q = q0 + dq;
    const R::Trig t = R::trig_shift(R::trig(q0), q, dq);
    for (int i = 0; i < 6; ++i) std::printf("%.17g %.17g %.17g ", q(i), t.s[i], t.c[i]);
    for (int i = 0; i < 6; ++i) { qd(i) = 0.5 - 0.2 * i; tau(i) = 1.0 + i; }
    R::forward_dynamics(q, t, qd, tau, d, a);
    R::forward_dynamics(q, qd, tau, d, b);
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < 6; ++i) {
      worst = std::max(worst, std::abs(a(i) - b(i)));
      scale = std::max(scale, std::abs(b(i)));
    }
    std::printf("%.17g\n", worst / scale);
  }
}
"""
ULP1 = float(np.finfo(float).eps)  # 2.2e-16, an ulp of 1


@pytest.fixture(scope="module")
def driver(tmp_path_factory) -> Path:
    if CXX is None:
        pytest.skip("no C++ compiler")
    work = tmp_path_factory.mktemp("trig")
    generated_header(robot("AID_V5"), work)
    (work / "driver.cpp").write_text(DRIVER)
    exe = work / "driver"
    subprocess.run([CXX, *CXXFLAGS, "-isystem", str(eigen_include()), f"-I{work}",
                    str(work / "driver.cpp"), "-o", str(exe)], check=True, timeout=300)
    return exe


def _run(driver: Path, q0: np.ndarray, dq: np.ndarray) -> np.ndarray:
    text = "".join(" ".join(f"{float(a)!r} {float(b)!r}" for a, b in zip(x, y)) + "\n" for x, y in zip(q0, dq))
    out = subprocess.run([str(driver)], input=text, capture_output=True, text=True, check=True,
                         timeout=120).stdout
    return np.array([[float(v) for v in line.split()] for line in out.splitlines()])


def test_trig_shift_is_at_rounding(driver: Path) -> None:
    rng = np.random.default_rng(3)
    rows = 3000
    q0 = rng.uniform(-4.0, 4.0, (rows, 6))
    dq = rng.uniform(-1.0, 1.0, (rows, 6)) * 10.0 ** rng.uniform(-8.0, np.log10(0.03125), (rows, 6))
    out = _run(driver, q0, dq)
    q, s, c, fd = out[:, 0:18:3], out[:, 1:18:3], out[:, 2:18:3], out[:, 18]
    exact = q0.astype(np.longdouble) + dq.astype(np.longdouble)  # the sum, not rounded
    err_exact = max(np.max(np.abs(s - np.sin(exact))), np.max(np.abs(c - np.cos(exact))))
    print(f"trig_shift vs the exact sum: {float(err_exact):.3g} (ulp of 1: {ULP1:.3g})")
    assert float(err_exact) <= 2 * ULP1, float(err_exact)
    at_q = np.abs(q - exact)  # the rounding of q0 + dq, which libm at q sees
    err_q = np.maximum(np.abs(s - np.sin(q.astype(np.longdouble))),
                       np.abs(c - np.cos(q.astype(np.longdouble))))
    assert np.all(err_q <= 2 * ULP1 + at_q), float(np.max(err_q - at_q))
    assert np.max(fd) <= 1e-13, np.max(fd)  # the dynamics see the difference at their rounding


def test_trig_shift_takes_libm_past_its_range(driver: Path) -> None:
    q0 = np.array([[0.3, -1.2, 2.0, 0.0, 3.1, -3.0]])
    dq = np.array([[0.04, -0.5, 3.0, np.nan, 1e3, -0.03125]])
    out = _run(driver, q0, dq)[0]
    q, s, c = out[0:18:3], out[1:18:3], out[2:18:3]
    far = [0, 1, 2, 4]  # libm's at q: the same as math.sin (libm's, not numpy's own kernels)
    assert [s[i] for i in far] == [math.sin(q[i]) for i in far]
    assert [c[i] for i in far] == [math.cos(q[i]) for i in far]
    assert np.isnan(s[3]) and np.isnan(c[3])
    assert abs(s[5] - np.sin(q[5])) <= 2 * ULP1  # the series' edge, still by the series
