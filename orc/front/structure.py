"""The generated code of a task by its structure: a run-time value changed, the templates do not run.

The generated files are a function of the template context, the robot (its model header) and
the task's ATR (atr.hpp, atr.strl, atr.txt), and of orc's templates. A run-time parameter
reaches the context only as the values of its slot (orc/codegen/runtime_params.py: written
into params.txt, never into the code), so the context with every slot's values replaced by
their count names the code of every run-time value of a task. `generate` (the generator of
`orc run` through the front-end cache, orc/front/plan.py) looks that structure up in
`<cache>/front/structure/<sha256>.json`, which names the code kept once per content in
`<cache>/front/code/` (orc/front/store.py), and writes only the files that hold values:
params.txt, trace.json (its bands' labels quote values) and context.json. Anything else in the
context that depends on a value (a unit's constant folded from it) changes the key: then the
templates run, as they do for a structure never seen. The key also names orc and the Python
(key.context_digest), the `ORC_*` environment (the automaton's limits) and the robot's and the
ATR's canonical text (orc/front/memo.py).
"""
from __future__ import annotations

import hashlib
import json
from typing import Any

from .. import ir
from ..codegen.model import TaskContext, to_json
from ..esterel import ast as esterel_ast
from . import memo, store
from .key import environment

FORMAT = "orc-structure 1"
MAX_STRUCTURES = 1000
VALUE_FILES = ("params.txt", "trace.json", "context.json")  # written per run-time value
SLOT_FIELDS = {"member", "ctype", "literal", "comment", "key", "kind", "values", "owner"}  # a ParamMember


def _masked(x: Any) -> Any:
    """The context's JSON with every run-time slot's values replaced by their count."""
    if isinstance(x, list):
        return [_masked(v) for v in x]
    if not isinstance(x, dict):
        return x
    if set(x) == SLOT_FIELDS and x["key"]:
        return {**x, "values": len(x["values"])}
    return {k: _masked(v) for k, v in x.items()}


def structure_key(task: ir.RobotTask, ctx: TaskContext, esterel: esterel_ast.Module, context: str) -> str | None:
    """The name of the task's code, or None when an input has no exact canonical text."""
    try:
        blob = json.dumps([FORMAT, context, environment(), _masked(json.loads(to_json(ctx))),
                           sorted(ctx.extra_files.items()), task.name, memo.canonical(task.robot),
                           memo.canonical(esterel)], sort_keys=True)
    except (TypeError, ValueError):
        return None
    return hashlib.sha256(blob.encode()).hexdigest()


def value_files(task: ir.RobotTask, ctx: TaskContext) -> dict[str, str]:
    """The generated files that hold run-time values, as orc.codegen.render writes them."""
    from ..codegen import runtime_params
    from ..codegen.render import trace_description

    return {"context.json": to_json(ctx), "trace.json": trace_description(task, ctx),
            runtime_params.PARAMS_FILE: runtime_params.file_text(ctx.params, ctx.params_shape)}


def generator(context: str | None) -> Any:
    """compile_file's `generate`: the code of a known structure, or the templates (and the code
    kept for the next value)."""
    def generate(task: ir.RobotTask, ctx: TaskContext, esterel: esterel_ast.Module, automaton: Any) -> dict[str, str]:
        key = structure_key(task, ctx, esterel, context) if context is not None else None
        known = store.read_in(store.folder() / "structure", key) if key is not None else None
        code = store.read_code(str(known.get("code"))) if known is not None else None
        if code is not None and not any(name in code for name in VALUE_FILES):
            return dict(sorted({**code, **value_files(task, ctx)}.items()))
        from ..compiler import generate_files

        files = generate_files(task, ctx, esterel, automaton)
        if key is not None:
            name = store.write_code({k: v for k, v in files.items() if k not in VALUE_FILES})
            store.write_in(store.folder() / "structure", key, {"code": name}, MAX_STRUCTURES)
        return files

    return generate
