"""A Robot-task as Graphviz DOT (the graphviz package): the block diagram of the paper's
figure 2 (modules as boxes with their ports and period, connections labelled with their sync
kind, observers and the ATR) and the task's automaton (states, transitions `inputs / outputs`).

Node identifiers are made here (`m0`, `s3`), never from spec text; every label is an HTML-like
label whose text went through `_html` (html.escape, control characters dropped), so that no
quote, backslash, newline or `<` of a spec changes the DOT's structure. Nodes and edges carry
a `class` (module, observer, plant, atr; connection, event, action) for tests and styling.
"""
from __future__ import annotations

import html

import graphviz

from .. import ir
from ..esterel.automaton import Automaton

ATR = "atr"


def _html(text: str) -> str:
    """Text for an HTML-like label: printable, with &, <, >, quotes as entities."""
    return html.escape("".join(c if c.isprintable() else " " for c in text), quote=True)


def _period(us: int) -> str:
    return f"{us / 1000:g} ms" if us % 1000 == 0 or us >= 1000 else f"{us} us"


def _ports(m: ir.Module, direction: str) -> str:
    ports = [p for p in m.ports if p.direction == direction]  # PORT ids: index within the side
    colour = "#e8f0ff" if direction == "in" else "#fff0e0"
    cells = [f'<TD PORT="{direction}_{i}" BGCOLOR="{colour}">{_html(p.name)}</TD>' for i, p in enumerate(ports)]
    return "".join(cells) or '<TD BORDER="0"> </TD>'


def _box(m: ir.Module) -> str:
    """Inputs on the top row, name, class and period in the middle, outputs at the bottom."""
    body = (f"<B>{_html(m.name)}</B><BR/>{_html(m.cls)}<BR/>"
            f'<FONT POINT-SIZE="9">every {_html(_period(m.timing.period_us))}</FONT>')
    width = max(1, sum(p.direction == "in" for p in m.ports), sum(p.direction == "out" for p in m.ports))
    return (f'<<TABLE BORDER="0" CELLBORDER="1" CELLSPACING="0" CELLPADDING="3">'
            f"<TR>{_ports(m, 'in')}</TR><TR><TD COLSPAN=\"{width}\">{body}</TD></TR>"
            f"<TR>{_ports(m, 'out')}</TR></TABLE>>")


def _port_ref(task: ir.RobotTask, ids: dict[str, str], module: str, port: str, direction: str) -> str:
    m = task.module(module)
    names = [p.name for p in m.ports if p.direction == direction] if m else []
    side = "s" if direction == "out" else "n"
    return f"{ids[module]}:{direction}_{names.index(port)}:{side}" if port in names else ids[module]


def _feedback(task: ir.RobotTask, c: ir.Connection) -> dict[str, str]:
    """The plant's outputs feed back: they do not rank the boxes, so that data flows down."""
    src = task.module(c.src_module)
    return {"constraint": "false"} if src is not None and src.role == "plant" else {}


def block_diagram(task: ir.RobotTask) -> graphviz.Digraph:
    ids = {m.name: f"m{i}" for i, m in enumerate(task.modules)}
    g = graphviz.Digraph("robot_task", graph_attr={
        "label": f"<Robot-task <B>{_html(task.name)}</B> on {_html(task.robot.name)}"
                 f'<BR/><FONT POINT-SIZE="9">{_html(task.source_path)}</FONT>>',
        "labelloc": "t", "rankdir": "TB", "fontname": "Helvetica"},
        node_attr={"shape": "plain", "fontname": "Helvetica", "fontsize": "11"},
        edge_attr={"fontname": "Helvetica", "fontsize": "9"})
    for m in task.modules:
        style = {"observer": "#f4ffe8", "plant": "#eeeeee"}.get(m.role, "white")
        g.node(ids[m.name], label=_box(m), **{"class": m.role, "style": "filled", "fillcolor": style})
    for c in task.connections:
        g.edge(_port_ref(task, ids, c.src_module, c.src_port, "out"),
               _port_ref(task, ids, c.dst_module, c.dst_port, "in"),
               label=f"<{_html(c.sync)}>", **{"class": "connection"}, **_feedback(task, c))
    _atr(g, task, ids)
    return g


def _atr(g: graphviz.Digraph, task: ir.RobotTask, ids: dict[str, str]) -> None:
    """The ATR: the events modules raise flow into it; T1 actions flow out to their modules."""
    kinds = {h.event: h.kind for h in task.exceptions}
    roles = ({e: "pre-condition" for e in task.preconditions}
             | {e: "post-condition" for e in task.postconditions} | kinds)
    g.node(ATR, label=f"<<B>ATR</B><BR/>{_html(task.name)}>", shape="box", style="rounded,filled",
           fillcolor="#fff8d0", **{"class": "atr"})
    for m in task.modules:
        if m.raises:
            text = "<BR/>".join(_html(f"{e} ({roles[e]})" if e in roles else e) for e in m.raises)
            g.edge(ids[m.name], ATR, label=f"<{text}>", style="dashed", **{"class": "event"})
    for h in task.exceptions:
        targets = sorted({a.module for a in h.actions if a.module in ids})
        for module in targets:
            sets = ", ".join(a.param for a in h.actions if a.module == module)
            g.edge(ATR, ids[module], label=f"<{_html(f'T1 {h.event}: {sets}')}>", style="dotted",
                   **{"class": "action"})


def automaton_graph(a: Automaton) -> graphviz.Digraph:
    g = graphviz.Digraph("automaton", graph_attr={"rankdir": "LR", "label": f"<automaton {_html(a.name)}>",
                                                  "labelloc": "t", "fontname": "Helvetica"},
                         node_attr={"shape": "circle", "fontname": "Helvetica", "fontsize": "11"},
                         edge_attr={"fontname": "Helvetica", "fontsize": "9"})
    g.node("start", shape="point", **{"class": "start"})
    g.edge("start", "s0", **{"class": "start"})
    for s in a.states:
        g.node(f"s{s.index}", label=f"<{_html(s.name)}>", shape="doublecircle" if s.final else "circle",
               tooltip=graphviz.escape(" ".join("".join(c if c.isprintable() else " " for c in p) for p in s.pauses)),
               **{"class": "state"})
    for s in a.states:
        for t in s.transitions:
            g.edge(f"s{s.index}", f"s{t.target}", label=f"<{_html(a.label(t))}>", **{"class": "transition"})
    return g


class RenderError(Exception):
    """Graphviz's `dot` failed or took too long."""


DOT_SECONDS = 60  # a bound on one rendering; the paper's task takes well under a second


def dot_program() -> str | None:
    import shutil

    return shutil.which("dot")


def render(source: str, fmt: str) -> bytes:
    """DOT text -> SVG or PNG bytes by `dot` (which must exist: dot_program())."""
    import subprocess

    dot = dot_program()
    if dot is None:
        raise RenderError("Graphviz's `dot` is not installed")
    try:
        done = subprocess.run([dot, f"-T{fmt}"], input=source.encode(), capture_output=True,
                              timeout=DOT_SECONDS, check=False)
    except subprocess.TimeoutExpired as err:
        raise RenderError(f"`dot` took more than {DOT_SECONDS} s") from err
    if done.returncode != 0:
        raise RenderError(f"`dot` failed: {done.stderr.decode(errors='replace').strip()[:500]}")
    return done.stdout
