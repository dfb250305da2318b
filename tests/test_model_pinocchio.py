"""The numpy model and the generated C++ against Pinocchio, an independent implementation.

Same parameters (tests.support.pinocchio_model builds the pin.Model from the IR), 200 random states inside
the joint ranges per robot; FK of every frame and the tool, the tool and per-frame Jacobians, M,
N (Pinocchio's nonLinearEffects + the IR friction law, Pinocchio having no joint friction) and
forward dynamics (Pinocchio's ABA, armature = rotor inertia) agree to 1e-9 relative.
"""
from __future__ import annotations

import zlib

import numpy as np
import pytest

try:
    from test_model_support import cpp_eval, random_states, rel_err, robot
except ImportError:  # tests/ imported as a package
    from tests.test_model_support import cpp_eval, random_states, rel_err, robot

pin = pytest.importorskip("pinocchio")

from orc.model import numeric as nm
from tests.support.pinocchio_model import pinocchio_model

ROBOTS = ["AID_V5", "AID_V5_TABLE1", "PUMA560", "SCARA_RRPR"]
COUNT, TOL = 200, 1e-9


def _pinocchio_reference(name: str):
    """Per state: frames (N+1, 4, 4), J tool, J of each frame origin, M, N, qdd."""
    r = robot(name)
    model = pinocchio_model(r)
    data = model.createData()
    tool = model.getFrameId("tool")
    qs, qds, taus = random_states(r, COUNT, seed=zlib.crc32(name.encode()))
    refs = []
    for q, qd, tau in zip(qs, qds, taus):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        frames = [data.oMi[i].homogeneous for i in range(1, r.dof + 1)]
        frames.append(data.oMf[tool].homogeneous)
        pin.computeJointJacobians(model, data, q)
        J = pin.getFrameJacobian(model, data, tool, pin.LOCAL_WORLD_ALIGNED)
        Jf = [pin.getJointJacobian(model, data, i, pin.LOCAL_WORLD_ALIGNED)
              for i in range(1, r.dof + 1)]
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle
        fr = nm.friction(r, qd)
        N = pin.nonLinearEffects(model, data, q, qd) + fr
        qdd = pin.aba(model, data, q, qd, tau - fr)
        refs.append({"frames": np.array(frames), "J": J.copy(), "Jf": [x.copy() for x in Jf],
                     "M": M.copy(), "N": N.copy(), "qdd": qdd.copy()})
    return (qs, qds, taus), refs


@pytest.fixture(scope="module", params=ROBOTS)
def case(request):
    return request.param, *_pinocchio_reference(request.param)


def _check(errors: dict[str, float]) -> None:
    bad = {k: v for k, v in errors.items() if not v <= TOL}
    assert not bad, f"relative errors above {TOL}: {bad}"


def test_numpy_model_matches_pinocchio(case):
    name, (qs, qds, taus), refs = case
    r = robot(name)
    err: dict[str, float] = {}
    for q, qd, tau, ref in zip(qs, qds, taus, refs):
        cur = {
            "frames": rel_err(nm.forward_kinematics(r, q), ref["frames"]),
            "J": rel_err(nm.jacobian(r, q), ref["J"]),
            "Jframe": max(rel_err(nm.jacobian(r, q, f), ref["Jf"][f - 1])
                          for f in range(1, r.dof + 1)),
            "M": rel_err(nm.mass_matrix(r, q), ref["M"]),
            "N": rel_err(nm.nonlinear_effects(r, q, qd), ref["N"]),
            "qdd": rel_err(nm.forward_dynamics(r, q, qd, tau), ref["qdd"]),
            "ID": rel_err(nm.rnea(r, q, qd, ref["qdd"]), tau),
        }
        err = {k: max(err.get(k, 0.0), v) for k, v in cur.items()}
    print(f"{name} numpy vs Pinocchio, max relative error:", err)
    _check(err)


def test_generated_cpp_matches_pinocchio(case):
    name, (qs, qds, taus), refs = case
    r = robot(name)
    n = r.dof
    err: dict[str, float] = {}
    for out, ref in zip(cpp_eval(name, qs, qds, taus), refs):
        frames = np.array([np.vstack([np.column_stack([R.reshape(3, 3), p]), [0, 0, 0, 1]])
                           for R, p in zip(out["R"], out["p"])])
        cur = {
            "frames": rel_err(frames, ref["frames"]),
            "J": rel_err(out["J"][0].reshape(6, n), ref["J"]),
            "Jframe": max(rel_err(out["JF"][f].reshape(6, n), ref["Jf"][f]) for f in range(n)),
            "M": rel_err(out["M"][0].reshape(n, n), ref["M"]),
            "N": rel_err(out["N"][0], ref["N"]),
            "qdd": rel_err(out["A"][0], ref["qdd"]),
        }
        if n == 6:
            cur["det"] = abs(out["det"][0][0] - np.linalg.det(ref["J"])) / max(
                abs(np.linalg.det(ref["J"])), 1e-3)
        err = {k: max(err.get(k, 0.0), v) for k, v in cur.items()}
    print(f"{name} generated C++ vs Pinocchio, max relative error:", err)
    _check(err)
