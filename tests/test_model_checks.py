"""Checks of the models that need no reference library: finite differences, the skew-symmetry
of dM/dt - 2C, energy conservation of the unforced frictionless plant, no heap allocation.

Each runs on the numpy model and on the generated C++ (through the compiled driver).
"""
from __future__ import annotations

import numpy as np
import pytest

try:
    from test_model_support import ROBOT_FILES, cpp_eval, random_states, robot, run_driver
except ImportError:  # tests/ imported as a package
    from tests.test_model_support import ROBOT_FILES, cpp_eval, random_states, robot, run_driver

from orc.model import numeric as nm

ROBOTS = [n for n in ROBOT_FILES if n != "AID_V5_TABLE1"]  # same code paths as AID_V5


def _vee(W: np.ndarray) -> np.ndarray:
    return 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])


def _fd_jacobian(frames_at, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Central differences of the tool pose: [dp/dq; vee(dR/dq R^T)]."""
    T0 = frames_at(q)
    cols = []
    for k in range(q.size):
        e = np.zeros_like(q)
        e[k] = h
        Tp, Tm = frames_at(q + e), frames_at(q - e)
        dp = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        w = _vee((Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T0[:3, :3].T)
        cols.append(np.concatenate([dp, w]))
    return np.column_stack(cols)


def _cpp_tool(name: str, qs: np.ndarray) -> list[np.ndarray]:
    out = []
    for res in cpp_eval(name, qs, np.zeros_like(qs), np.zeros_like(qs)):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = res["R"][-1].reshape(3, 3), res["p"][-1]
        out.append(T)
    return out


@pytest.mark.parametrize("name", ROBOTS)
def test_jacobian_matches_finite_differences_of_fk(name):
    r = robot(name)
    qs, _, _ = random_states(r, 20, seed=11)
    h = 1e-6
    for q in qs:
        J = nm.jacobian(r, q)
        assert np.allclose(_fd_jacobian(lambda x: nm.forward_kinematics(r, x)[-1], q, h), J,
                           atol=1e-8)
    # generated code: FK at q +- h e_k in one batch, then the same differences
    stencil = [qs[0]] + [qs[0] + s * h * e for e in np.eye(r.dof) for s in (1.0, -1.0)]
    tools = dict(zip(map(tuple, stencil), _cpp_tool(name, np.array(stencil))))
    J_fd = _fd_jacobian(lambda x: tools[tuple(x)], qs[0], h)
    J_cpp = cpp_eval(name, qs[:1], qs[:1] * 0, qs[:1] * 0)[0]["J"][0].reshape(6, r.dof)
    assert np.allclose(J_fd, J_cpp, atol=1e-8)


def _dM(M_at, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """dM/dq_k stacked on axis 0, central differences."""
    return np.array([(M_at(q + h * e) - M_at(q - h * e)) / (2 * h) for e in np.eye(q.size)])


@pytest.mark.parametrize("name", ROBOTS)
def test_mdot_minus_2c_is_skew_symmetric(name):
    """C from the Christoffel symbols of M (finite differences): C qd is RNEA's Coriolis term and
    dM/dt - 2C is skew; and with Pinocchio's own C, our dM/dt - 2 C_pin is skew too."""
    pin = pytest.importorskip("pinocchio")
    from tests.support.pinocchio_model import pinocchio_model

    r = robot(name)
    model = pinocchio_model(r)
    data = model.createData()
    qs, qds, _ = random_states(r, 10, seed=12)
    for q, qd in zip(qs, qds):
        dM = _dM(lambda x: nm.mass_matrix(r, x), q)  # dM[k] = dM/dq_k
        Mdot = np.einsum("kij,k->ij", dM, qd)
        C = 0.5 * (np.einsum("kij,k->ij", dM, qd) + np.einsum("jik,k->ij", dM, qd)
                   - np.einsum("ijk,k->ij", dM, qd))
        coriolis = (nm.rnea(r, q, qd, np.zeros(r.dof), with_friction=False)
                    - nm.rnea(r, q, np.zeros(r.dof), np.zeros(r.dof), with_friction=False))
        assert np.allclose(C @ qd, coriolis, atol=1e-6)
        S = Mdot - 2 * C
        assert np.allclose(S, -S.T, atol=1e-6)
        C_pin = pin.computeCoriolisMatrix(model, data, q, qd)
        S_pin = Mdot - 2 * C_pin
        assert np.allclose(S_pin, -S_pin.T, atol=1e-6)


@pytest.mark.parametrize("name", ROBOTS)
def test_generated_power_balance(name):
    """qd^T (dM/dt) qd = 2 qd^T c(q, qd): the skew property along qd, on the generated M and N."""
    r = robot(name)
    qs, qds, _ = random_states(r, 5, seed=13)
    h = 1e-6
    rows, zeros = [], np.zeros(r.dof)
    for q, qd in zip(qs, qds):
        rows += [(q + h * qd, zeros), (q - h * qd, zeros), (q, qd), (q, zeros)]
    res = cpp_eval(name, [a for a, _ in rows], [b for _, b in rows], [zeros] * len(rows))
    for k, qd in enumerate(qds):
        Mp, Mm = (res[4 * k + i]["M"][0].reshape(r.dof, r.dof) for i in (0, 1))
        Mdot = (Mp - Mm) / (2 * h)
        coriolis = res[4 * k + 2]["N"][0] - res[4 * k + 3]["N"][0] - nm.friction(r, qd)
        assert np.isclose(qd @ Mdot @ qd, 2 * qd @ coriolis, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("name", ROBOTS)
def test_energy_conserved_by_unforced_frictionless_plant(name):
    """10 s of RK4 at 1 ms (in the C++ driver; friction cancelled by tau = friction(qd)).

    Energy E = 1/2 qd^T M qd + U(q) is evaluated by the numpy model at every 0.1 s. The drift
    max |E(t) - E(0)| is taken relative to the initial kinetic energy T0 (the strictest scale:
    gravity exchanges far more, e.g. the SCARA quill falls freely for 10 s).
    """
    r = robot(name)
    q0, qd0, _ = random_states(r, 1, seed=14)
    qd0 = 0.5 * qd0[0]  # +-1 rad/s (m/s): a lively but not violent motion
    fv = [j.viscous for j in r.joints]
    fc = [j.coulomb for j in r.joints]
    line = " ".join(repr(float(x)) for x in [*fv, *fc, *q0[0], *qd0])
    rows = run_driver(name, f"S {line} 10000 0.001 100\n")
    qs = [np.array(row[1:], dtype=float) for row in rows if row[0] == "Sq"]
    vs = [np.array(row[1:], dtype=float) for row in rows if row[0] == "Sv"]
    assert len(qs) == 101
    parts = np.array([nm.energy(r, q, v) for q, v in zip(qs, vs)])
    E = parts.sum(axis=1)
    scale = parts[0, 0]
    drift = np.max(np.abs(E - E[0])) / scale
    print(f"{name}: energy drift over 10 s = {drift:.2e} of T0 = {scale:.3g} J "
          f"(potential range {np.ptp(parts[:, 1]):.3g} J)")
    assert drift < 1e-6


@pytest.mark.parametrize("name", ROBOTS)
def test_generated_models_never_allocate(name):
    """The driver replaces operator new (all forms) and counts; 1000 calls of every model."""
    r = robot(name)
    q, qd, tau = (x[0] for x in random_states(r, 1, seed=15))
    line = " ".join(repr(float(x)) for x in [*q, *qd, *tau])
    row = run_driver(name, f"H {line}\n")[0]
    assert row[0] == "news" and row[2] == "probe"
    assert int(row[3]) == 1, "the counting operator new is not in effect"
    assert int(row[1]) == 0, f"{row[1]} heap allocations in 1000 calls"


# The generated headers' sincos_ (the revolute joints' cos/sin once per state, shared by every
# expression): FK against numpy's cos/sin where a trigonometry's paths change: multiples of
# pi/2 and their neighbours, the octant boundaries, large angles, an odd count of revolute
# joints (SCARA: 3).
_SPECIAL = sorted({0.0, 1e-300, -1e-9, 0.5, *(k * np.pi / 4 for k in range(-16, 17)),
                   *(k * np.pi / 2 + d for k in (-3, -1, 1, 2, 5) for d in (-1e-9, 1e-9, -1e-15)),
                   np.nextafter(np.pi / 4, 0.0), np.nextafter(np.pi / 4, 1.0), 1000.5, 9.99e4,
                   1e5, -2.5e5, 1e7, 123456789.0})


@pytest.mark.parametrize("name", ["AID_V5", "SCARA_RRPR"])
def test_cpp_trigonometry_matches_libm(name):
    r = robot(name)
    rng = np.random.default_rng(7)
    qs = []
    for v in _SPECIAL:  # every revolute joint at v (one at -v), prismatic joints at 0.1 m
        q = np.array([v if j.revolute else 0.1 for j in r.joints])
        q[rng.integers(r.dof)] *= -1.0 if r.joints[0].revolute else 1.0
        qs.append(q)
    zero = np.zeros((len(qs), r.dof))
    bad = []
    for q, out in zip(qs, cpp_eval(name, qs, zero, zero)):
        ref = nm.forward_kinematics(r, q)
        got = np.array([np.vstack([np.column_stack([R.reshape(3, 3), p]), [0, 0, 0, 1]])
                        for R, p in zip(out["R"], out["p"])])
        # numpy rounds q + theta offset (an ulp of q: 2e-9 at 1e7), the C++ folds the offset
        tol = 1e-13 + 8 * np.finfo(float).eps * float(np.max(np.abs(q)))
        if not np.max(np.abs(got - ref)) <= tol:
            bad.append((float(q[0]), float(np.max(np.abs(got - ref)))))
    assert not bad, f"C++ FK vs numpy beyond tolerance at (q, difference): {bad}"
    nan = np.array([np.nan if j.revolute else 0.1 for j in r.joints])
    out = cpp_eval(name, [nan], zero[:1], zero[:1])[0]
    assert np.isnan(out["p"][-1]).any(), "a NaN angle must not give a finite pose"
