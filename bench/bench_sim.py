"""`make bench`: simulated seconds per wall second of each experiment's closed loop, next to the
same generated task built against a Pinocchio-based robot model (same controller, same
scheduler, same RK4 steps; only the model functions differ: Pinocchio's crba, nonLinearEffects,
aba, computeJointJacobians), in the same run. Targets: >= 700 simulated s per wall s for the
loop with its trace and >= 5x the Pinocchio loop (issue 4); >= 1500 for the loop alone (issue
16, item 6: a `--batch` run that keeps no trace). Also the whole process of a single run with
its trace (start and loading in), wall and CPU. Best of REPEAT runs of each binary; one core.
"""
from __future__ import annotations

import json
import resource
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from sim_runs import EXPERIMENTS, files  # noqa: E402

from orc.sim import proc as proc_mod  # noqa: E402
from orc.sim.build import build, toolchain  # noqa: E402
from tests.support.pinocchio_model import cpp_model_builder  # noqa: E402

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
  struct Trig {};  // Pinocchio computes its own trigonometry
  static Trig trig(const Vec&) noexcept { return {}; }
  static Trig trig_shift(const Trig&, const Vec&, const Vec&) noexcept { return {}; }
  static void forward_dynamics(const Vec& q, const Trig&, const Vec& qd, const Vec& tau, Data& d, Vec& qdd) noexcept {
    forward_dynamics(q, qd, tau, d, qdd);
  }
};
}  // namespace orc::robots
"""


def pinocchio_files(exp: str) -> dict[str, str]:
    from tests.support.robot_loading import load_robot

    f = dict(files(exp))
    robot = load_robot(str(ROOT / "specs/robots/aid_v5.robot"))
    header = next(n for n in f if n == "robot_" + robot.name.lower() + ".hpp")
    js = robot.joints
    f[header] = (ADAPTER.replace("@NAME@", "robot_" + robot.name).replace("@NQ@", str(robot.dof))
                 .replace("@BUILDER@", cpp_model_builder(robot))
                 .replace("@VISC@", ", ".join(repr(j.viscous) for j in js))
                 .replace("@COUL@", ", ".join(repr(j.coulomb) for j in js)))
    return f


def _timed(cmd: list[str]) -> tuple[float, float]:
    """(wall s, CPU s: user + system) of one run of a simulator process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = proc_mod.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd[0]} exited with {proc.returncode}: {proc.stderr.strip()}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def speeds(binary: Path, out: Path) -> dict[str, float]:
    """Simulated s per s, best of REPEAT, of: `trace` the loop with its trace (the summary's
    sim_wall_s: from the first instant to the last, the trace's formatting and writing in);
    `loop` the loop alone (a `--batch` run that keeps no trace: no number formatted, process
    start and loading out); `process` and `process_cpu` the whole process of a single run with
    its trace (start, loading the parameters, the loop, the trace and the summary), wall and CPU."""
    best = {"trace": 0.0, "loop": 0.0, "process": 0.0, "process_cpu": 0.0}
    table = out / "bench_table.txt"
    out.mkdir(parents=True, exist_ok=True)
    table.write_text("run 0 0\n" + binary.params)  # type: ignore[attr-defined]
    params = out / "bench_params.txt"
    params.write_text(binary.params)  # type: ignore[attr-defined]
    single = [str(binary), "--params", str(params), "--trace", str(out / "trace.csv"),
              "--summary", str(out / "summary.json"), "--quiet"]
    for _ in range(REPEAT):
        wall, cpu = _timed(single)
        s = json.loads((out / "summary.json").read_text())
        best["trace"] = max(best["trace"], s["t_end"] / s["sim_wall_s"])
        best["process"] = max(best["process"], s["t_end"] / wall)
        best["process_cpu"] = max(best["process_cpu"], s["t_end"] / max(cpu, 1e-6))
        _timed([str(binary), "--batch", str(table), "--out", str(out)])
        b = json.loads((out / "0.summary.json").read_text())
        best["loop"] = max(best["loop"], b["t_end"] / b["sim_wall_s"])
    return best


def main() -> int:
    inc = PREFIX / "include"
    pin_tc = toolchain(f"-isystem {inc} -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -DBOOST_MPL_LIMIT_LIST_SIZE=30 "
                       "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -Wno-error",
                       f"-L{PREFIX / 'lib'} -Wl,-rpath,{PREFIX / 'lib'} -lpinocchio_default")
    out = ROOT / "build" / "bench"
    print("simulated s per s, best of", REPEAT, "(loop: --batch, no trace; loop+trace: the summary's "
          "sim_wall_s; process: the whole run with its trace, wall and CPU)")
    print(f"{'experiment':12s} {'orc loop':>9s} {'loop+trace':>11s} {'process':>8s} {'proc CPU':>9s}"
          f" {'pin loop':>9s} {'pin l+t':>8s} {'ratio l+t':>9s}")
    worst_speed, worst_loop, worst_ratio = float("inf"), float("inf"), float("inf")
    for exp in EXPERIMENTS:
        ours, _ = build(files(exp))
        theirs, _ = build(pinocchio_files(exp), pin_tc)
        a, b = speeds(ours, out / exp), speeds(theirs, out / f"{exp}_pin")
        ratio = a["trace"] / b["trace"]
        worst_speed, worst_loop = min(worst_speed, a["trace"]), min(worst_loop, a["loop"])
        worst_ratio = min(worst_ratio, ratio)
        print(f"{exp:12s} {a['loop']:9.0f} {a['trace']:11.0f} {a['process']:8.0f} {a['process_cpu']:9.0f}"
              f" {b['loop']:9.0f} {b['trace']:8.0f} {ratio:9.2f}", flush=True)
    print(f"worst: loop alone {worst_loop:.0f} simulated s per wall s (target 1500, issue 16 item 6), "
          f"loop with its trace {worst_speed:.0f} (target 700), ratio {worst_ratio:.2f} (target 5)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
