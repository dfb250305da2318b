"""docs/architecture.md "Adding a class, step by step", followed by the book: a throwaway observer
(the commanded torque over a per-joint bound) added as a folder of a copy of the package, a spec
that uses it, then `orc check`, one build and one run in that copy. The event must fire at the
first observer release where the probe trace's command exceeds a bound, and the class's trace
column (a member it declares, written from a local of the same name) must hold the ratio.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

try:
    from joint_runs import summary, table
except ImportError:  # tests/ imported as a package
    from tests.joint_runs import summary, table

ROOT = Path(__file__).resolve().parents[1]
TESTS = Path(__file__).resolve().parent
BOUND = np.array([100.0, 40.0, 100.0, 20.0, 20.0, 20.0])  # N*m: joint 2's command crosses 40 mid-motion
OBSERVER_PERIOD = 0.01  # s, the spec's default period

# Steps 1-3 and 5-6: the unit declares its port, parameter, event counts and members; no values.
UNIT = '''"""OBS_TORQUE: the commanded joint torques over a per-joint bound (the walkthrough's class)."""
from __future__ import annotations

from typing import TYPE_CHECKING

from ... import ir
from ..base import ClassUnit, Column, Contribution, MemberSpec, Metric, ParamSpec, PortSpec, member_ref

if TYPE_CHECKING:
    from ...context_types import ModuleContext
    from ...diagnostics import DiagnosticSink


def _check(m: ir.Module, robot: ir.Robot, sink: DiagnosticSink) -> None:
    p = m.param("tau_max")
    if p is None or not isinstance(p.value, tuple) or len(p.value) != robot.dof:
        return  # the generic check reported it
    for j, bound in zip(robot.joints, p.value):
        if float(bound) >= j.tau_max:
            sink.warning(p.span, f"'{m.name}.tau_max' of joint '{j.name}' is not below its saturation "
                                 f"{j.tau_max:g}: the event cannot fire on it")


def _contribute(task: ir.RobotTask, m: ir.Module, mc: ModuleContext) -> Contribution:
    return Contribution(columns=(Column("load", member_ref(mc, "load"), "1", "other"),),
                        metrics=(Metric("t_torque", "first_event", event=m.emits[0], unit="s",
                                        label="torque over its bound"),))


UNIT = ClassUnit(
    "OBS_TORQUE", "observer",
    (PortSpec("tau", "in", "jointvec", doc="the commanded joint torques, N*m (N on a prismatic joint)"),),
    (ParamSpec("tau_max", "vector", "N*m", size="dof", bound="positive", runtime="member",
               doc="the bound on each joint's |torque|, N*m (N on a prismatic joint)"),),
    "joint torque guard: some |tau_i| over tau_max_i", "OBS_TORQUE.hpp.j2",
    min_events=1, max_events=1, check=_check, contribute=_contribute,
    members=(MemberSpec("over", doc="whether some joint was over its bound at the last release"),
             MemberSpec("load", doc="the largest |tau_i| / tau_max_i at the last release, dimensionless")))
'''

# Step 4: flags cleared at every release, raised on entering, NaN counted as over; a local named
# like the member it is stored in (the shadowing a by-the-book class once had).
TEMPLATE = '''{% import "modules/_common.j2" as c %}{{ c.head(m) }}
  bool {{ m.member.over }} = false;
  double {{ m.member.load }} = 0.0;  // max_i |tau_i| / tau_max_i

  int compute(orc::Micros, orc::Micros) noexcept {
    {{ m.ev_member }}.fill(false);
    double load = 0.0;
    bool now = false;
    for (int i = 0; i < {{ m.robot }}::nq; ++i) {
      const double ratio = std::fabs({{ m.io.tau }}(i)) / {{ m.p.tau_max }}(i);
      if (ratio > load) load = ratio;
      now = now || !(ratio <= 1.0);  // NaN counts as over
    }
    if (now && !{{ m.member.over }}) {{ m.ev_member }}[0] = true;  // entering
    {{ m.member.over }} = now;
    {{ m.member.load }} = load;
    return orc::kOk;
  }
};
'''

SPEC_NAME = "specs/examples/puma560_torque_walkthrough.rt"

# The driver runs in the copy: `orc check`, the unit's completeness, then tests/joint_runs.py's
# run (compile, cached build, run with the probe trace), as a class's own test would.
DRIVER = '''import json, sys
copy, tests, spec = sys.argv[1:4]
sys.path[:0] = [copy, tests]
import orc
assert orc.__file__.startswith(copy), orc.__file__
from orc.cli import main
code = main(["check", spec])
from orc.classes import CLASSES
from unit_completeness import omissions
from joint_runs import run
out = run(spec, root=copy)
print("\\nRESULT " + json.dumps({"check": code, "omissions": omissions(CLASSES["OBS_TORQUE"]), "run": str(out)}))
'''


def _spec() -> str:
    text = (ROOT / "specs" / "examples" / "puma560_joint_pd.rt").read_text(encoding="utf-8")
    bounds = ", ".join(f"{b:g}" for b in BOUND)
    text = text.replace("robot_task PumaJointPD", "robot_task PumaTorqueGuard")
    text = text.replace("  observer LIM :", f"  observer TQ : OBS_TORQUE {{ in tau: jointvec; emits torque_high; "
                                          f"tau_max = [{bounds}] N*m; }}\n  observer LIM :")
    text = text.replace("  CO.Gamma -> PR.Gamma", "  CO.Gamma -> TQ.tau : async/async;\n  CO.Gamma -> PR.Gamma")
    return text.replace("  exception joint_lim : T3;", "  exception joint_lim : T3;\n  exception torque_high : T3;")


def _copy_with_the_class(dest: Path) -> None:
    skip = shutil.ignore_patterns("__pycache__", "*.pyc")
    for folder in ("orc", "templates", "grammar", "specs/robots"):
        shutil.copytree(ROOT / folder, dest / folder, ignore=skip)
    unit = dest / "orc" / "classes" / "obs_torque"
    unit.mkdir()
    (unit / "__init__.py").write_text(UNIT, encoding="utf-8")
    (unit / "OBS_TORQUE.hpp.j2").write_text(TEMPLATE, encoding="utf-8")
    (dest / SPEC_NAME).parent.mkdir(parents=True)
    (dest / SPEC_NAME).write_text(_spec(), encoding="utf-8")


@pytest.fixture(scope="module")
def walkthrough(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    copy = tmp_path_factory.mktemp("walkthrough")
    _copy_with_the_class(copy)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    done = subprocess.run([sys.executable, "-c", DRIVER, str(copy), str(TESTS), SPEC_NAME], cwd=copy,
                          env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    result = json.loads(done.stdout.rsplit("RESULT ", 1)[1])
    return result, Path(result["run"])


def test_the_class_checks_clean_and_declares_everything(walkthrough: tuple[dict, Path]) -> None:
    result, _ = walkthrough
    assert result["check"] == 0
    assert result["omissions"] == []


def test_the_event_fires_at_the_first_release_over_a_bound(walkthrough: tuple[dict, Path]) -> None:
    _, out = walkthrough
    aux, s = table(out / "aux.csv"), summary(out)
    t = aux["t"]
    gamma = np.stack([aux[f"CO.Gamma{i}"] for i in range(1, 7)], 1)  # the command the observer reads
    release = np.isclose(np.round(t / OBSERVER_PERIOD) * OBSERVER_PERIOD, t, atol=1e-9)
    over = np.any(np.abs(gamma) > BOUND, axis=1)
    first = float(t[np.nonzero(release & over)[0][0]])
    assert 0.1 < first < 1.4  # mid-motion: neither at rest nor after the end
    assert s["events"]["torque_high"] == pytest.approx(first, abs=1e-9)
    assert s["end_reason"] == "T3:torque_high"
    assert s["t_torque"] == pytest.approx(first, abs=1e-9)  # the class's metric


def test_the_member_column_holds_the_ratio_of_each_release(walkthrough: tuple[dict, Path]) -> None:
    _, out = walkthrough
    aux, trace = table(out / "aux.csv"), table(out / "trace.csv")
    assert np.array_equal(aux["t"], trace["t"])
    t = trace["t"]
    release = np.isclose(np.round(t / OBSERVER_PERIOD) * OBSERVER_PERIOD, t, atol=1e-9)
    gamma = np.stack([aux[f"CO.Gamma{i}"] for i in range(1, 7)], 1)
    ratio = np.max(np.abs(gamma) / BOUND, axis=1)
    assert np.count_nonzero(release) > 10 and np.max(ratio[release]) > 1.0
    np.testing.assert_allclose(trace["load"][release], ratio[release], rtol=1e-12, atol=0)
