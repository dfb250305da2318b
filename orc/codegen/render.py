"""Template context -> generated files (text), and writing them only when they change."""
from __future__ import annotations

import json
import os
from pathlib import Path
from typing import TYPE_CHECKING

from .. import classes, ir, resources
from .. import cpp_names as names
from ..classes import runtime_params
from ..context_types import TaskContext, to_json
from ..digest import content_hash
from ..files import write_tree
from . import automaton_class as atr
from . import context, plotinfo

if TYPE_CHECKING:
    import jinja2

__all__ = ["content_hash", "generate", "render_files", "runtime_files", "write_tree"]

TEMPLATES = resources.TEMPLATES
RUNTIME = TEMPLATES / "runtime" / "orc"
CLASS_DIR = Path(classes.__file__).resolve().parent  # class templates: "classes/<unit>/<file>"


def environment() -> jinja2.Environment:
    # jinja2: not imported for trace.json and params.txt alone (orc/result_cache/structure.py)
    from .. import templating

    return templating.environment(CLASS_DIR.parent)


def robot_header(robot: ir.Robot) -> str:
    """The robot's unrolled model header (orc.model.header; its own banner names the robot file)."""
    from ..model import header as model_codegen

    return model_codegen.generate_header(robot)


def trace_description(task: ir.RobotTask, ctx: TaskContext) -> str:
    """trace.json: the units of the trace and probe columns, the metrics and the joints."""
    joints = [{"name": j.name, "type": "revolute" if j.revolute else "prismatic",
               "unit": "rad" if j.revolute else "m"} for j in task.robot.joints]
    plot = plotinfo.plot_description(task, ctx)  # groups and hints of the figures (orc/plot)
    data = {"columns": [{"name": c.name, "unit": c.unit, **plot["columns"].get(c.name, {})} for c in ctx.columns]
            + [{"name": "state", "unit": ""}, {"name": "events", "unit": ""}],
            "probes": [{"name": c.name, "unit": c.unit} for c in ctx.probes],
            "metrics": [{"key": m.key, "kind": m.kind, "unit": m.unit, "label": m.label}
                        for m in ctx.metrics],
            "events": ctx.event_names, "joints": joints, "bands": plot["bands"], "params": plot["params"]}
    return json.dumps(data, indent=1) + "\n"


def runtime_files(task: ir.RobotTask) -> dict[str, str]:
    """The shared runtime (templates/runtime/orc/) and the headers of the task's classes that
    live in their units, all as `orc/<header>`."""
    out = {f"orc/{h}": (RUNTIME / h).read_text() for h in sorted(os.listdir(RUNTIME)) if h.endswith(".hpp")}
    for cls in sorted({m.cls for m in task.modules}):
        unit = classes.unit_of(cls)
        for h in unit.runtime:
            if (unit.folder / h).is_file():
                out[f"orc/{h}"] = (unit.folder / h).read_text()
    return out


def render_files(task: ir.RobotTask, ctx: TaskContext,
                 automaton: dict[str, str] | None = None) -> dict[str, str]:
    """Every file of the generated task from its context, relative path -> content (sorted).
    automaton: the ATR files (atr.automaton_files) when the caller has them already."""
    env = environment()
    files: dict[str, str] = {}
    for m in ctx.modules:
        files[m.file] = env.get_template(m.template).render(m=m).rstrip() + "\n"
    files["task.cpp"] = env.get_template("task/task.cpp.j2").render(**vars(ctx))
    files["Makefile"] = env.get_template("task/Makefile.j2").render(**vars(ctx))
    files.update(automaton if automaton is not None else atr.automaton_files(task, ctx.banner))
    files[ctx.robot["header"]] = robot_header(task.robot)
    files.update(ctx.extra_files)
    files.update(runtime_files(task))
    files["context.json"] = to_json(ctx)
    files["trace.json"] = trace_description(task, ctx)
    files[runtime_params.PARAMS_FILE] = runtime_params.file_text(ctx.params, ctx.params_shape)
    _no_case_collision(files)
    return dict(sorted(files.items()))


def _no_case_collision(files: dict[str, str]) -> None:
    """Generated names are distinct letter case aside (the checker ensures it for modules and
    user bodies; prefixes separate the rest): a last guard before a case-insensitive disk."""
    seen: dict[str, str] = {}
    for name in files:
        other = seen.setdefault(name.casefold(), name)
        if other != name:
            raise names.CodegenError(f"generated files '{other}' and '{name}' differ only by case")


def generate(task: ir.RobotTask) -> dict[str, str]:
    """Every file of the generated task, relative path -> content (sorted, deterministic)."""
    return render_files(task, context.build_context(task))


