"""`make bench`: simulated seconds per wall second of each experiment's closed loop, next to the
same generated task built against a Pinocchio-based robot model (same controller, same
scheduler, same RK4 steps; only the model functions differ: Pinocchio's crba, nonLinearEffects,
aba, computeJointJacobians), in the same run. Targets (issue 4): >= 700 simulated s per wall s
for the whole loop, >= 5x the Pinocchio loop. Best of REPEAT runs of each binary; one core.
"""
from __future__ import annotations

import sys
import sysconfig
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from sim_runs import EXPERIMENTS, files  # noqa: E402

from orc.model.reference import cpp_model_builder  # noqa: E402
from orc.sim.build import build, toolchain  # noqa: E402
from orc.sim.run import simulate  # noqa: E402

REPEAT = 5
PREFIX = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"

ADAPTER = r"""// Benchmark only: the robot-model interface of orc::robots::@NAME@ implemented with Pinocchio.
#pragma once
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody/sample-models.hpp>
#include <array>
#include <Eigen/LU>

namespace orc::robots {
@BUILDER@
struct @NAME@ {
  static constexpr int nq = @NQ@;
  using Vec = Eigen::Matrix<double, nq, 1>;
  using Mat = Eigen::Matrix<double, nq, nq>;
  using Jac = Eigen::Matrix<double, 6, nq>;
  struct Data {
    std::array<Eigen::Matrix3d, nq + 1> R;
    std::array<Eigen::Vector3d, nq + 1> p;
  };
  static constexpr std::array<double, nq> visc = {@VISC@}, coul = {@COUL@};
  static pinocchio::Model& model() { static pinocchio::Model m = build_model(); return m; }
  static pinocchio::Data& pdata() { static pinocchio::Data d(model()); return d; }
  static Vec friction(const Vec& qd) noexcept {
    Vec f;
    for (int i = 0; i < nq; ++i) f(i) = visc[i] * qd(i) + coul[i] * (qd(i) > 0 ? 1.0 : (qd(i) < 0 ? -1.0 : 0.0));
    return f;
  }
  static void forward_kinematics(const Vec& q, Data& d) noexcept {
    auto& pd = pdata();
    pinocchio::computeJointJacobians(model(), pd, q);
    pinocchio::updateFramePlacements(model(), pd);
    for (int i = 0; i < nq; ++i) { d.R[i] = pd.oMi[i + 1].rotation(); d.p[i] = pd.oMi[i + 1].translation(); }
    const auto& T = pd.oMf[model().getFrameId("tool")];
    d.R[nq] = T.rotation(); d.p[nq] = T.translation();
  }
  static void jacobian(const Data&, Jac& J) noexcept {
    Eigen::Matrix<double, 6, Eigen::Dynamic> Jd(6, nq);
    Jd.setZero();
    pinocchio::getFrameJacobian(model(), pdata(), model().getFrameId("tool"), pinocchio::LOCAL_WORLD_ALIGNED, Jd);
    J = Jd;
  }
  template <class M6> static double det6(const M6& A) noexcept { return A.determinant(); }
  static void mass_matrix(const Vec& q, Data&, Mat& M) noexcept {
    pinocchio::crba(model(), pdata(), q);
    M = pdata().M;
    M.template triangularView<Eigen::StrictlyLower>() = M.transpose().template triangularView<Eigen::StrictlyLower>();
  }
  static void nonlinear_effects(const Vec& q, const Vec& qd, Data&, Vec& n) noexcept {
    n = pinocchio::nonLinearEffects(model(), pdata(), q, qd);
    n += friction(qd);
  }
  static void forward_dynamics(const Vec& q, const Vec& qd, const Vec& tau, Data&, Vec& qdd) noexcept {
    qdd = pinocchio::aba(model(), pdata(), q, qd, Vec(tau - friction(qd)));
  }
};
}  // namespace orc::robots
"""


def pinocchio_files(exp: str) -> dict[str, str]:
    from orc.model.loading import load_robot

    f = dict(files(exp))
    robot = load_robot(str(ROOT / "specs/robots/aid_v5.robot"))
    header = next(n for n in f if n == "robot_" + robot.name.lower() + ".hpp")
    js = robot.joints
    f[header] = (ADAPTER.replace("@NAME@", "robot_" + robot.name).replace("@NQ@", str(robot.dof))
                 .replace("@BUILDER@", cpp_model_builder(robot))
                 .replace("@VISC@", ", ".join(repr(j.viscous) for j in js))
                 .replace("@COUL@", ", ".join(repr(j.coulomb) for j in js)))
    return f


def best_speed(binary: Path, out: Path) -> float:
    best = 0.0
    for _ in range(REPEAT):
        s = simulate(binary, out, quiet=True)
        best = max(best, s["t_end"] / s["sim_wall_s"])
    return best


def main() -> int:
    inc = PREFIX / "include"
    pin_tc = toolchain(f"-isystem {inc} -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -DBOOST_MPL_LIMIT_LIST_SIZE=30 "
                       "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -Wno-error",
                       f"-L{PREFIX / 'lib'} -Wl,-rpath,{PREFIX / 'lib'} -lpinocchio_default")
    out = ROOT / "build" / "bench"
    print(f"{'experiment':12s} {'orc (sim s/s)':>14s} {'pinocchio (sim s/s)':>20s} {'ratio':>7s}")
    worst_speed, worst_ratio = float("inf"), float("inf")
    for exp in EXPERIMENTS:
        ours, _ = build(files(exp))
        theirs, _ = build(pinocchio_files(exp), pin_tc)
        a, b = best_speed(ours, out / exp), best_speed(theirs, out / f"{exp}_pin")
        worst_speed, worst_ratio = min(worst_speed, a), min(worst_ratio, a / b)
        print(f"{exp:12s} {a:14.0f} {b:20.0f} {a / b:7.2f}", flush=True)
    print(f"worst: {worst_speed:.0f} simulated s per wall s (target 700), "
          f"ratio {worst_ratio:.2f} (target 5)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
