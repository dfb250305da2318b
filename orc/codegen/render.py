"""Template context -> generated files (text), and writing them only when they change."""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import jinja2

from .. import ir
from ..library import USER
from . import atr, context
from .modules import user_body
from .names import CodegenError
from .perturb import perturbed_robot

ROOT = Path(__file__).resolve().parents[2]
TEMPLATES = ROOT / "templates"
RUNTIME = TEMPLATES / "runtime" / "orc"


def _env() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), undefined=jinja2.StrictUndefined,
                              keep_trailing_newline=True, trim_blocks=False, lstrip_blocks=False,
                              autoescape=False)


def robot_header(robot: ir.Robot) -> str:
    """The robot's unrolled model header (orc.model.codegen; its own banner names the robot file)."""
    from ..model import codegen as model_codegen

    return model_codegen.generate_header(robot)


def generate(task: ir.RobotTask) -> dict[str, str]:
    """Every file of the generated task, relative path -> content (sorted, deterministic)."""
    ctx = context.build_context(task)
    env = _env()
    files: dict[str, str] = {}
    for m in ctx["modules"]:
        files[m["file"]] = env.get_template(m["template"]).render(m=m).rstrip() + "\n"
    files["task.cpp"] = env.get_template("task/task.cpp.j2").render(**ctx)
    files["Makefile"] = env.get_template("task/Makefile.j2").render(**ctx)
    files.update(atr.automaton_files(task, ctx["banner"]))
    files[ctx["robot"]["header"]] = robot_header(task.robot)
    for m in ctx["modules"]:  # CO_SE3 model = perturbed: the controller's own model
        if m["cls"] == "CO_SE3" and m["k"]["model_header"]:
            files[m["k"]["model_header"]] = robot_header(
                perturbed_robot(task.robot, float(m["k"]["perturbation"])))
    for um in task.modules:  # user modules: their bodies, copied as read (orc never runs them)
        if um.cls == USER:
            name, text = user_body(um)
            if files.get(name, text) != text:
                raise CodegenError(f"module '{um.name}': two different body files are named "
                                   f"'{name.removeprefix('user/')}'; rename one")
            files[name] = text
    for h in sorted(os.listdir(RUNTIME)):
        if h.endswith(".hpp"):
            files[f"orc/{h}"] = (RUNTIME / h).read_text()
    files["context.json"] = json.dumps(ctx, indent=1, sort_keys=True) + "\n"
    return dict(sorted(files.items()))


def content_hash(files: dict[str, str], extra: str = "") -> str:
    h = hashlib.sha256()
    for name, text in sorted(files.items()):
        h.update(name.encode() + b"\0" + text.encode() + b"\0")
    h.update(extra.encode())
    return h.hexdigest()[:20]


def write_tree(files: dict[str, str], out: Path, prune: bool = False) -> list[str]:
    """Writes files whose content changed; returns their names. prune: delete other files."""
    changed = []
    for name, text in files.items():
        p = out / name
        if p.exists() and p.read_text() == text:
            continue
        p.parent.mkdir(parents=True, exist_ok=True)
        tmp = p.with_name(p.name + ".tmp")
        tmp.write_text(text)
        os.replace(tmp, p)
        changed.append(name)
    if prune and out.exists():
        for p in sorted(out.rglob("*")):
            if p.is_file() and p.relative_to(out).as_posix() not in files:
                p.unlink()
    return changed
