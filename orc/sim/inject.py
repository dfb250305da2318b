"""`orc run --inject KIND:...@WHEN`: faults injected into the simulation.

    nan:M.p@1.2s                      the output port M.p is NaN after M's first release at or
                                      after 1.2 s (`@A..B`: every release in [A, B))
    torque_pulse:3:50Nm@1.0s..1.1s    50 N*m added to joint 3's command (joints from 1; `N` for a
                                      prismatic joint) in [1.0 s, 1.1 s), before the saturation
    sensor_dropout:q@1.5s..1.6s       the plant's output port q reads zero in [1.5 s, 1.6 s)

Times take us, ms or s; amounts N*m (also `Nm`) on a revolute joint, N on a prismatic one. `--inject` may be given up to
MAX_INJECTIONS times (any mix, overlapping windows allowed): each fault acts on its own. Two on
the same target are refused where one would hide or double the other (two NaN or two dropouts
of one port at once, a NaN and a dropout of one port at once, two pulses on one joint at once).
The text is checked here, as diagnostics pointing into it (`--inject:1:5: error: ...`, with
several `--inject[2]:1:5: ...`); the simulator receives only numbers (`nan:PORT:FROM_US:TO_US`,
ports numbered by orc/codegen/fault_guards.py's port table; one `--inject` each, at most
`orc::kMaxInjections` of templates/runtime/orc/faults.hpp, fixed-size storage), never text
from the spec or the command line.

An injection that cannot take effect is refused: a force on a revolute joint (a torque on a
prismatic one), a pulse of 0, an instant after the run's last (its time limit, `--realtime
--duration`, or a study's `--t-max` or longest point), an interval without an instant where it
acts. What the text alone shows wrong (an unknown kind, no instant, a malformed instant or
amount, joint 0, a pulse of 0; numbers in ASCII digits only) is a usage error (`usage_errors`,
exit 2, before the spec is compiled); what needs the task (a port, a joint, a unit, the run's
end) is exit 1. After a run, `idle_reason` says why one changed nothing: it came only before the
task was active (a NaN that kept a precondition from holding: the task started after it) or
after the run's end; `without_effect` names them for `orc run`, `IdleInjections` counts them
over a study's runs.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from ..context_types import TaskContext
from ..diagnostics import DiagnosticSink
from ..source import SourceFile, Span

SOURCE = "--inject"
MAX_INJECTIONS = 8  # = orc::kMaxInjections (templates/runtime/orc/faults.hpp; tests/test_faults_multi.py)
KINDS = ("nan", "torque_pulse", "sensor_dropout")
_TIME_UNITS = {"us": 1e-6, "ms": 1e-3, "s": 1.0}
_FORCE_UNITS = {"Nm": 1.0, "N*m": 1.0, "N": 1.0}
_NUMBER = r"[+-]?[0-9]+(?:\.[0-9]*)?(?:[eE][+-]?[0-9]+)?"
_WHEN = re.compile(rf"^({_NUMBER})\s*(us|ms|s)(?:\.\.({_NUMBER})\s*(us|ms|s))?$", re.ASCII)
_AMOUNT = re.compile(rf"^({_NUMBER})\s*(N\*m|Nm|N)$", re.ASCII)


@dataclass(frozen=True)
class Injection:
    kind: str
    target: int  # port index (nan, sensor_dropout) or joint index from 0 (torque_pulse)
    from_us: int
    to_us: int  # -1: one release
    amount: float = 0.0  # N*m or N
    label: str = ""  # what is injected, for reports (`TF.e`, `joint 3`)
    source: str = SOURCE  # the diagnostics' file name of its text (`--inject[2]`)
    window_us: tuple[int, int] = (0, 0)  # [from, to) it acts in (one release: [r, r + 1 us), r the release)

    def argument(self) -> str:
        """The simulator's `--inject` value: numbers only (templates/runtime/orc/faults.hpp)."""
        if self.kind == "torque_pulse":
            return f"torque_pulse:{self.target}:{self.amount!r}:{self.from_us}:{self.to_us}"
        return f"{self.kind}:{self.target}:{self.from_us}:{self.to_us}"


def _span(col: int, end: int, src: SourceFile) -> Span:
    """text[col:end] of the option's text `src` (0-based offsets)."""
    return src.span_at(col, end)


def parse_injections(texts: list[str], ctx: TaskContext, sink: DiagnosticSink,
                     sources: dict[str, SourceFile], end: tuple[int, str] | None = None) -> list[Injection] | None:
    """Every injection `texts` ask for (one `--inject` each), or None after diagnostics: each
    text's own, then the pairs on one target that make no sense together. `end`: the runs' last
    instant (us) and what sets it (default: the task's time limit)."""
    names = _names(texts)
    if len(texts) > MAX_INJECTIONS:  # the simulator holds MAX_INJECTIONS (fixed-size storage)
        extra = names[MAX_INJECTIONS]
        sources[extra] = SourceFile(extra, texts[MAX_INJECTIONS])
        sink.error(_span(0, len(texts[MAX_INJECTIONS]), sources[extra]),
                   f"at most {MAX_INJECTIONS} --inject per run (here {len(texts)})")
        return None
    parsed = [parse_injection(t, ctx, sink, sources, n, end) for t, n in zip(texts, names)]
    done = [i for i in parsed if i is not None]
    if len(done) < len(parsed):
        return None
    for k, later in enumerate(done):
        for earlier in done[:k]:
            clash = _clash(earlier, later)
            if clash:
                whole = [_span(0, len(sources[i.source].text), sources[i.source]) for i in (later, earlier)]
                sink.error(whole[0], clash, sink.note(whole[1], "the other one"))
    return None if sink.has_errors else done


def _clash(a: Injection, b: Injection) -> str | None:
    """Why two injections make no sense together, or None (different targets, or apart in time)."""
    if a.target != b.target or (a.kind == "torque_pulse") != (b.kind == "torque_pulse"):
        return None
    if not (a.window_us[0] < b.window_us[1] and b.window_us[0] < a.window_us[1]):
        return None
    if a.kind == b.kind == "torque_pulse":
        return (f"two torque pulses on {a.label} at once: the amounts would add; "
                "give one pulse per interval")
    if a.kind == b.kind:
        return f"two {a.kind} injections on {a.label} at once: the second changes nothing; give one"
    return (f"a nan and a sensor_dropout on {a.label} at once: the NaN hides the dropout; "
            "give them disjoint intervals")


def _names(texts: list[str]) -> list[str]:
    return [SOURCE] if len(texts) == 1 else [f"{SOURCE}[{k + 1}]" for k in range(len(texts))]


@dataclass(frozen=True)
class _Form:
    """An injection's text as written, checked without the task: its kind, the target's text,
    the instants (us, to = -1: one release) and a pulse's amount."""

    kind: str
    target: str
    target_col: int
    times: tuple[int, int]
    when_col: int
    amount: float = 0.0
    unit: str = ""  # the amount's unit as written: N*m, Nm or N


def usage_errors(texts: list[str], sink: DiagnosticSink, sources: dict[str, SourceFile]) -> bool:
    """Whether any text is malformed on its own (diagnostics in `sink`): checked before the
    spec is compiled, a usage error (exit 2)."""
    for text, name in zip(texts[:MAX_INJECTIONS], _names(texts)):
        _form(text, sink, sources, name)
    return sink.has_errors


def _form(text: str, sink: DiagnosticSink, sources: dict[str, SourceFile], source: str) -> _Form | None:
    src = sources[source] = SourceFile(source, text)
    what, at, when = text.partition("@")
    kind, _, rest = what.partition(":")
    if kind not in KINDS:
        sink.error(_span(0, len(kind), src), f"unknown fault '{kind}', expected one of {', '.join(KINDS)} "
                                             "(KIND:TARGET@WHEN, e.g. nan:TF.e@1.2s)")
        return None
    if not at:
        sink.error(_span(0, len(text), src), f"'{kind}' needs an instant: {kind}:...@1.2s or @1.0s..1.1s")
        return None
    times = _when(when, len(what) + 1, sink, src)
    head = len(kind) + 1
    amount = _amount(rest, head, sink, src) if kind == "torque_pulse" else (rest, 0.0, "")
    if times is None or amount is None:
        return None
    if kind == "torque_pulse" and times[1] < 0:
        sink.error(_span(len(what) + 1, len(text), src), "a torque pulse lasts an interval: @1.0s..1.1s")
        return None
    return _Form(kind, amount[0], head, times, len(what) + 1, amount[1], amount[2])


def _amount(text: str, col: int, sink: DiagnosticSink, src: SourceFile) -> tuple[str, float, str] | None:
    """A pulse's `JOINT:AMOUNT`: (the joint's text, the amount, its unit)."""
    joint, colon, amount = text.partition(":")
    if not (joint.isascii() and joint.isdigit() and len(joint) <= 6 and int(joint) >= 1):
        sink.error(_span(col, col + len(joint), src), f"'{joint}' is not a joint: a joint's number, from 1")
        return None
    m = _AMOUNT.match(amount) if colon else None
    if m is None:
        at = col + len(joint) + 1
        sink.error(_span(at, at + len(amount), src),
                   f"'{amount}' is not a torque or a force (50Nm, 50 N*m; 50N for a prismatic joint)")
        return None
    value = float(m.group(1)) * _FORCE_UNITS[m.group(2)]
    if not 0 < abs(value) <= 1e9:  # 0: a pulse that adds nothing
        at = col + len(joint) + 1
        sink.error(_span(at, at + len(amount), src), "a pulse's amount is not 0 and at most 1e9 in size")
        return None
    return joint, value, m.group(2)


def parse_injection(text: str, ctx: TaskContext, sink: DiagnosticSink, sources: dict[str, SourceFile],
                    source: str = SOURCE, end: tuple[int, str] | None = None) -> Injection | None:
    """The injection `text` asks for in the task of `ctx`, or None after diagnostics (pointing
    into the text, as the file `source`); `end`: the run's last instant (us) and what sets it
    (default: the task's time limit)."""
    form = _form(text, sink, sources, source)
    if form is None:
        return None
    src = sources[source]
    if form.kind == "torque_pulse":
        target = _pulse(form, ctx, sink, src)
    else:
        target = _port(form.target, form.target_col, form.kind, ctx, sink, src)
    if target is None:
        return None
    times, whole = form.times, _span(form.when_col, len(text), src)
    period, offset, who = _acting(form.kind, target[2], ctx)
    first = _first_at(times[0], period, offset)
    if times[1] >= 0 and first >= times[1]:
        sink.error(whole, f"no instant of the interval is one where {who} (every {period} us from {offset} us): "
                          "the fault would change nothing; widen it, or give one instant")
        return None
    end_us, end_why = end or (ctx.t_max_us, "its time limit: the motion and 2 s after it")
    if first > end_us:
        sink.error(whole, f"the run's last instant is t = {end_us / 1e6:g} s ({end_why}): the fault "
                          f"at {times[0] / 1e6:g} s would change nothing; give an earlier instant")
        return None
    window = (times[0], times[1] if times[1] >= 0 else first + 1)
    return Injection(form.kind, target[0], times[0], times[1], target[1], target[2], source, window)


def _acting(kind: str, target: str, ctx: TaskContext) -> tuple[int, int, str]:
    """(period us, offset us, what) of the instants where an injection on `target` acts: the
    releases of the port's module (nan), every instant (sensor_dropout, after the plant's
    sample), the plant's command instants (torque_pulse)."""
    if kind == "sensor_dropout":
        return ctx.base_tick_us, 0, "the plant is sampled"
    if kind == "torque_pulse":
        return ctx.plant.period_us, 0, f"the plant '{ctx.plant.name}' takes its command"
    module = target.partition(".")[0]
    m = next((m for m in ctx.modules if m.name == module), None)
    return (m.period_us, m.offset_us, f"'{module}' is released") if m else (ctx.base_tick_us, 0, "the plant is sampled")


def _first_at(t_us: int, period_us: int, offset_us: int) -> int:
    """The first instant offset + k * period (k >= 0) at or after t_us."""
    return offset_us + max(0, -(-(t_us - offset_us) // period_us)) * period_us


def _when(text: str, col: int, sink: DiagnosticSink, src: SourceFile) -> tuple[int, int] | None:
    m = _WHEN.match(text)
    if not m:
        sink.error(_span(col, col + len(text), src), f"'{text}' is not an instant or an interval "
                                                     "(1.2s, 1.0s..1.1s; units us, ms, s)")
        return None
    start = float(m.group(1)) * _TIME_UNITS[m.group(2)]
    end = float(m.group(3)) * _TIME_UNITS[m.group(4)] if m.group(3) else None
    if not 0 <= start <= 1e9 or (end is not None and not start < end <= 1e9):
        sink.error(_span(col, col + len(text), src), "the instants must satisfy 0 <= FROM < TO <= 1e9 s")
        return None
    return int(round(start * 1e6)), (int(round(end * 1e6)) if end is not None else -1)


def _port(text: str, col: int, kind: str, ctx: TaskContext, sink: DiagnosticSink, src: SourceFile
          ) -> tuple[int, float, str] | None:
    """nan: any guarded output port `M.p`; sensor_dropout: a plant output (`q` or `PR.q`)."""
    plant = ctx.plant.name
    name = f"{plant}.{text}" if kind == "sensor_dropout" and "." not in text else text
    table = [(m.name, pm.port) for m in ctx.modules for pm in m.outputs if pm.ctype != "bool"]
    index = {f"{m}.{p}": i for i, (m, p) in enumerate(table)}
    allowed = [n for n in index if kind == "nan" or n.startswith(plant + ".")]
    if name not in allowed:
        which = "a numeric output port" if kind == "nan" else f"an output port of the plant '{plant}'"
        sink.error(_span(col, col + len(text), src), f"'{text}' is not {which}; one of: {', '.join(allowed)}")
        return None
    return index[name], 0.0, name


def _pulse(form: _Form, ctx: TaskContext, sink: DiagnosticSink, src: SourceFile) -> tuple[int, float, str] | None:
    """The joint of a pulse (from 1) and its amount, in the unit of the joint's kind."""
    joint, col = form.target, form.target_col
    n = int(ctx.robot["nq"])
    if not 1 <= int(joint) <= n:
        sink.error(_span(col, col + len(joint), src), f"'{joint}' is not a joint: 1 to {n}")
        return None
    unit = next((c.unit for c in ctx.columns if c.name == f"tau{int(joint)}"), "N*m")  # N*m or N (joint_unit)
    if (form.unit == "N") != (unit == "N"):
        kind, wanted = ("prismatic", "a force in N (50N)") if unit == "N" else ("revolute", "a torque in N*m (50Nm, 50 N*m)")
        at = col + len(joint) + 1
        sink.error(_span(at, len(src.text.partition("@")[0]), src),
                   f"joint {int(joint)} is {kind}: its pulse is {wanted}, not {form.unit}")
        return None
    return int(joint) - 1, form.amount, f"joint {int(joint)}"


def without_effect(texts: list[str], ctx: TaskContext, summary: dict[str, Any]) -> list[str]:
    """After a run: why each injection of `texts` changed nothing, if it did not (idle_reason);
    [] when the task never started (that run fails on its own: exit 5)."""
    done = parse_injections(texts, ctx, DiagnosticSink(), {}) or []
    return [f"{i.source} '{text}' changed nothing: {why}; give an instant within the active run"
            for text, i in zip(texts, done) if (why := idle_reason(i, ctx, summary))]


def idle_reason(i: Injection, ctx: TaskContext, summary: dict[str, Any]) -> str | None:
    """Why injection `i` changed nothing in the run of `summary`, or None (it acted, or the task
    never started): every instant where it acts came after the run's end, or (a NaN, a pulse)
    before the task was active (its preconditions all held: a NaN at 0 s that kept `init_ok`
    from holding; the plant takes no command before)."""
    held = list((summary.get("preconditions") or {}).values())
    t_end = summary.get("t_end")
    if any(not isinstance(t, (int, float)) for t in [*held, t_end]):
        return None
    active_us, end_us = round(max(held, default=0) * 1e6), round(float(t_end) * 1e6)  # type: ignore[arg-type]
    period, offset, _ = _acting(i.kind, i.label, ctx)
    since = 0 if i.kind == "sensor_dropout" else active_us
    acts = _first_at(max(i.from_us, since), period, offset) if i.to_us >= 0 else _first_at(i.from_us, period, offset)
    if since <= acts <= end_us and (i.to_us < 0 or acts < i.to_us):
        return None
    if acts > end_us or since > end_us:
        return f"the run ended at t = {end_us / 1e6:.3f} s ({summary.get('end_reason')}) before it"
    return f"it acted only before the task was active (its preconditions all held at t = {active_us / 1e6:.3f} s)"


class IdleInjections:
    """The runs of a study in which each injection changed nothing (orc sweep --inject)."""

    def __init__(self, texts: list[str], ctx: TaskContext) -> None:
        self.texts, self.ctx = texts, ctx
        self.injections = parse_injections(texts, ctx, DiagnosticSink(), {}) or []
        self.idle: list[dict[int, str]] = [{} for _ in self.injections]  # point -> why, per injection
        self.seen: set[int] = set()  # the points run (a chunk rerun on a cluster: seen once)

    @property
    def runs(self) -> int:
        return len(self.seen)

    def see(self, summaries: dict[int, dict[str, Any]]) -> None:
        for index, summary in summaries.items():
            self.seen.add(index)
            for k, i in enumerate(self.injections):
                why = idle_reason(i, self.ctx, summary)
                if why:
                    self.idle[k][index] = why

    def lines(self) -> list[tuple[str, bool]]:
        """One line per injection idle in some run, and whether it was idle in every run."""
        out = []
        for text, i, idle in zip(self.texts, self.injections, self.idle):
            if idle:
                first = min(idle)
                out.append((f"{i.source} '{text}' changed nothing in {len(idle)} of {self.runs} runs "
                            f"(e.g. point {first}: {idle[first]})", len(idle) == self.runs))
        return out
