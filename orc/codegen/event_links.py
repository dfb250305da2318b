"""Module-to-module `event` connections (`TG.done -> SUP.go : event`, docs/language.md
"Connections"): each is a latch the writer's event posts and the reader's next job takes.

The reader sees its `in` event port true in the first job it starts after the writer raised the
event (at the same instant when it runs after the writer), and false in the jobs after that
until the writer raises it again; several raises before that job are one event, as a signal is
present or absent in an instant. The generated code calls `post_link(S, k)` when the writer's
event fires and `take_link(S, k)` among the reader's input copies; each target defines both:
the simulators on a member of the run's state (one per run of a batch), the real-time target on
atomics shared by its threads.
"""
from __future__ import annotations

from .. import cpp_names, ir


def event_links(task: ir.RobotTask) -> list[ir.Connection]:
    """The task's event connections, numbered by their order here (the latches' indices)."""
    return [c for c in task.connections if c.sync == "event"]


def posts(task: ir.RobotTask, module: str, port: str) -> tuple[str, ...]:
    """What runs when `module.port` (an out event port) fires: a post to each reader's latch."""
    return tuple(f"post_link(S, {k});" for k, c in enumerate(event_links(task))
                 if c.src_module == module and c.src_port == port)


def takes(task: ir.RobotTask, module: str) -> list[str]:
    """The reader `module`'s copies of its event inputs, at the start of its job."""
    return [f"S.{cpp_names.module_var(module)}.{cpp_names.port_member('in', c.dst_port)} = take_link(S, {k});"
            for k, c in enumerate(event_links(task)) if c.dst_module == module]
