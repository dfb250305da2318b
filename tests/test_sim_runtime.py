"""The header-only runtime kernels in C++: tests/test_sim_runtime_kernels.cpp (one translation
unit, -Wall -Wextra -Werror) against hand examples, Eigen (LLT, SVD) and finite differences:
Cholesky, the quintic / 4-4 / 4-3-4 path polynomials of generated TG modules, the lambda ramp
restarted in mid-ramp, the SO(3) error of eq. (29) with its feedback sign, eq. (28) and (30),
the y filter bound of eq. (15)."""
from __future__ import annotations

import shlex
import subprocess

from sim_runs import ROOT, files

from orc.sim.toolchain import toolchain

SOURCE = ROOT / "tests" / "test_sim_runtime_kernels.cpp"
TG_OF = ("shoulder_1", "shoulder_2", "shoulder_3", "wrist_2")  # quintic, 4-4, 4-3-4, unequal


def test_runtime_kernels_in_cpp(tmp_path) -> None:
    for exp in TG_OF:  # the generated TG module, its coefficients from the parameter file (orc.codegen)
        block = next(line.split()[2:] for line in files(exp)["params.txt"].splitlines()
                     if line.startswith("TG.trajectory "))
        (tmp_path / f"tg_{exp}.hpp").write_text(
            files(exp)["mt_TG.hpp"] + f"\nconst std::array<double, {len(block)}> kBlock{{ {', '.join(block)} }};\n")
    for name, text in files("shoulder_2").items():  # the runtime as a generated tree holds it
        if name.startswith("orc/"):
            (tmp_path / name).parent.mkdir(exist_ok=True)
            (tmp_path / name).write_text(text)
    tc = toolchain()
    flags = [f for f in shlex.split(tc.cxxflags) if f != "-O2"] + ["-O1"]
    for w in ("-Wall", "-Wextra", "-Werror"):
        if w not in flags:
            flags.append(w)
    exe = tmp_path / "kernels"
    cmd = [tc.cxx, "-std=c++17", *flags, f"-I{tmp_path}", "-isystem", tc.eigen,
           str(SOURCE), "-o", str(exe), *shlex.split(tc.ldflags)]
    build = subprocess.run(cmd, capture_output=True, text=True)
    assert build.returncode == 0, build.stdout + build.stderr
    out = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout.startswith("ok "), out.stdout + out.stderr
    assert int(out.stdout.split()[1]) > 100
