"""orc.portable against independent computations: the C library's elementary functions (within
one ulp: glibc's are not exactly rounded, these are), numpy's SVD, solve and products."""
from __future__ import annotations

import math
import random

import numpy as np
import pytest

from orc import portable as pt


def ulps(a: float, b: float) -> float:
    return abs(a - b) / math.ulp(b) if b != 0.0 else abs(a) / math.ulp(0.0)


def angles(n: int) -> list[float]:
    rng = random.Random(7)
    return [rng.uniform(-1.0, 1.0) * 10.0 ** rng.randint(-8, 4) for _ in range(n)]


@pytest.mark.parametrize("mine,libm", [(pt.sin, math.sin), (pt.cos, math.cos)], ids=["sin", "cos"])
def test_sin_and_cos_are_within_one_ulp_of_the_c_library(mine, libm) -> None:
    worst = max(ulps(mine(x), libm(x)) for x in angles(3000))
    assert worst <= 1.0


def test_atan2_is_within_one_ulp_of_the_c_library_in_every_quadrant() -> None:
    rng = random.Random(3)
    pairs = [(rng.uniform(-5, 5), rng.uniform(-5, 5)) for _ in range(3000)]
    pairs += [(1e-300, 1.0), (1.0, 1e-300), (-2.0, -1e10), (3.0, -3.0)]
    worst = max(ulps(pt.atan2(y, x), math.atan2(y, x)) for y, x in pairs)
    assert worst <= 1.0


def test_exact_values_and_special_cases() -> None:
    assert pt.sin(0.0) == 0.0 and math.copysign(1.0, pt.sin(-0.0)) == -1.0
    assert pt.cos(0.0) == 1.0 and pt.atan2(1.0, 1.0) == math.pi / 4 and pt.atan2(0.0, -1.0) == math.pi
    assert pt.sin(math.pi) == 1.2246467991473532e-16  # sin(fl(pi)) = pi - fl(pi), rounded
    assert math.isnan(pt.cos(math.inf)) and math.isnan(pt.sin(math.nan))
    # the classic argument-reduction test (K. C. Ng, fdlibm): cos(1e22) = 0.52321478539513894549...,
    # whose nearest double is 0.523214785395138992... (repr 0.523214785395139)
    assert pt.cos(1e22) == 0.523214785395139
    assert pt.ipow(3.0, 4) == 81.0 and pt.ipow(2.0, -3) == 0.125 and pt.fsum([1e100, 1.0, -1e100]) == 1.0


def test_nearest_rotation_is_the_polar_factor_of_an_svd() -> None:
    rng = np.random.default_rng(5)
    for _ in range(50):
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        q *= np.sign(np.linalg.det(q))
        m = q + 0.02 * rng.normal(size=(3, 3))
        u, _, vt = np.linalg.svd(m)
        r = np.array(pt.nearest_rotation(m.tolist()))
        assert np.max(np.abs(r - u @ vt)) < 1e-14
        assert pt.orthonormality_error(r.tolist()) < 1e-15 and abs(pt.det3(r.tolist()) - 1.0) < 1e-15


def test_solve_matches_numpy_and_refuses_a_singular_system() -> None:
    rng = np.random.default_rng(9)
    for n in (1, 3, 8, 17):
        a = rng.normal(size=(n, n)) + n * np.eye(n)
        b = rng.normal(size=n)
        assert np.allclose(pt.solve(a.tolist(), b.tolist()), np.linalg.solve(a, b), rtol=1e-12, atol=1e-14)
    with pytest.raises(ZeroDivisionError):
        pt.solve([[1.0, 2.0], [2.0, 4.0]], [1.0, 2.0])


def test_products_match_numpy_within_rounding() -> None:
    rng = np.random.default_rng(2)
    a, b = rng.normal(size=(4, 4)), rng.normal(size=(4, 4))
    assert np.allclose(pt.matmul(a.tolist(), b.tolist()), a @ b, rtol=0, atol=1e-14)
    assert np.allclose(pt.matvec(a.tolist(), b[0].tolist()), a @ b[0], rtol=0, atol=1e-14)
    assert abs(pt.det3(a[:3, :3].tolist()) - np.linalg.det(a[:3, :3])) < 1e-13
    assert np.allclose(pt.inverse_transpose3(a[:3, :3].tolist()), np.linalg.inv(a[:3, :3]).T, atol=1e-12)
