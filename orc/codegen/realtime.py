"""The template context of the real-time target (`orc run --realtime`, docs/timing.md).

templates/task/realtime.cpp.j2 runs the module tasks already generated as POSIX threads
(templates/runtime/orc/rt.hpp). Each thread owns its module object; after every job it
writes a copy of the object into one triple buffer per reader (a triple buffer has one reader),
and a job starts by reading the copies it needs into its thread's view `V`: so the copies of
the logical scheduler become `S.dst.in = V.src.out;`. The plant's thread reads every module
(the trace columns read their members). Events go to the automaton thread through one SPSC
queue per module; the automaton's statements that set a module's parameter (T1 actions,
`S.m_X.p = v;`) are sent back as commands through one SPSC queue per module and run by the
module's own thread before its next job. Generic over the class units: nothing names a class.

Numerical faults (docs/reliability.md) are raised where the logical scheduler raises them, each
in the thread that computes the value: a module's guards (NaN or infinity in an output, a
class's own fault, `limit tracking`) after its job, the plant's (NaN in its sample, `limit
velocity`, `limit saturation`) in the plant's thread, which has its own event queue. Every
thread has its own guard object (orc/faults.hpp FaultGuards: per-thread state, the run's
`--inject`); a deadline miss (a job completing after its next release) raises `M.deadline_miss`
from the module's thread when the task names it, at the logical instant of the release it
overran, as the timed simulation does.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .. import cpp_names, ir
from ..check.deadline_events import DEADLINE_SUFFIX
from ..check.faults import NAN
from ..check.taskset import processors, task_set
from ..context_types import EventHook, Step, TaskContext
from . import fault_guards
from .event_links import takes


@dataclass
class RtBuffer:
    name: str  # the C++ variable of one triple buffer
    writer: str  # the writer module's variable (its object is the value)
    cpp_class: str
    reader: int  # the reading thread (a job index, or the plant's index = len(jobs))


@dataclass(frozen=True)
class RtRead:
    """A buffer read at a job's start: `buffer.read(member)`. first >= 0: the job waits for a
    first value of buffer `first` (its writer comes earlier in the data flow, as the timed
    simulation's kFirst); -1: the latest value, whatever it is."""

    buffer: str
    member: str
    first: int = -1


@dataclass
class RtJob:
    index: int
    name: str
    var: str
    period_us: int
    offset_us: int
    fifo_priority: int
    reads: list[RtRead] = field(default_factory=list)  # what its job start reads
    writes: list[str] = field(default_factory=list)  # buffers its job end writes
    copies: list[str] = field(default_factory=list)
    commands: list[tuple[int, str]] = field(default_factory=list)  # (id, statement) it runs
    miss_bit: int = -1  # the bit of its `M.deadline_miss` event (-1: the task names none)
    processor: int = 0  # its declared processor's index in `processors`: the CPU it is pinned to
    awaits: list[str] = field(default_factory=list)  # buffers its job waits on for a new value (async/sync, sync/sync)
    rendezvous: list[str] = field(default_factory=list)  # buffers whose last value its job waits to see taken (sync/sync)


@dataclass
class RtOutput:
    name: str
    stmts: list[str]  # run by the automaton thread (on the shared atomics)
    commands: list[tuple[int, int]]  # (job index, command id) sent to a module thread


@dataclass(frozen=True)
class RtPolicy:
    """The run-time sizes and instants of the real-time target, each decided here (realtime.cpp.j2)."""

    queue: int  # messages of one thread's queue to the automaton, and of its command queue back
    pending: int  # messages the automaton thread takes from the queues in one drain
    log_per_tick: int  # the automaton's event log: entries per base tick of the run ...
    log_slack: int  # ... and these more
    automaton_offset_us: int  # the automaton thread's release, after each base-tick instant
    start_delay_us: int  # logical instant 0, after the process's start of the threads


# A power of two (orc::rt::SpscQueue): one second of events of a thread released every
# millisecond, so an automaton thread starved for that long on a loaded machine loses none.
QUEUE_CAPACITY = 1024
# Messages per drain: a drain runs every base tick and each thread sends at most one message per
# release, so 256 covers 255 module threads; more wait in their queues for the next drain.
PENDING_MESSAGES = 256
# The automaton's log takes every event it receives and emits, one entry each: four per base
# tick of the run, and 1024 more for a short run's start (start, init_ok, ... at one instant), is
# above what any spec of the repository raises; a full log counts in summary.json's
# events_lost, so a task that raises more shows it.
LOG_EVENTS_PER_TICK = 4
LOG_SLACK = 1024
# Every thread is created and waiting within 50 ms on an ordinary machine, so no thread misses
# instant 0 by its own creation.
START_DELAY_US = 50_000


def policy(base_tick_us: int) -> RtPolicy:
    # The automaton reacts half a base tick after each instant: the modules released at the
    # instant have had that long to finish and send their events, and a drain ends before the
    # next instant's releases, so the events of one instant react together.
    return RtPolicy(QUEUE_CAPACITY, PENDING_MESSAGES, LOG_EVENTS_PER_TICK, LOG_SLACK, base_tick_us // 2,
                    START_DELAY_US)


@dataclass(frozen=True)
class RtEvent:
    mask: str  # the C++ literal of its bit in its thread's EventMask
    hook: Any  # its EventHook (cond "": raised by the thread's loop, a deadline miss)


@dataclass(frozen=True)
class RtThread:
    """A thread that sends the automaton events: a module's (its job index) or the plant's (last)."""

    index: int
    name: str
    events: list[RtEvent]


def mask_literal(mask: int) -> str:
    return f"{mask}ull"


@dataclass
class RtContext:
    jobs: list[RtJob]
    buffers: list[RtBuffer]
    plant_reads: list[RtRead]  # every module's buffer, for the command and the trace
    plant_copies: list[str]
    plant_writes: list[str]  # the buffers the plant's object goes to (the modules reading it)
    plant_fifo_priority: int
    outputs: list[RtOutput]
    event_bits: dict[int, list[tuple[int, Any]]]  # thread (a job, the plant: len(jobs)) -> (bit, EventHook)
    nan_bits: dict[int, int]  # thread -> mask of its bits that are NaN guards (orc_nan): `nan_port`
    stop_bits: dict[int, int] = field(default_factory=dict)  # thread -> its NaN bits handled by a T3: held back
    processors: list[str] = field(default_factory=list)  # C string literals of the declared processors
    policy: RtPolicy | None = None
    threads: list[RtThread] = field(default_factory=list)  # the modules' in job order, the plant's last

    @property
    def nan_masks(self) -> list[str]:
        """Per thread (the plant's last), nan_bits as C++ literals."""
        return [mask_literal(self.nan_bits[t]) for t in range(len(self.jobs) + 1)]

    @property
    def stop_masks(self) -> list[str]:
        """Per thread (the plant's last), stop_bits as C++ literals."""
        return [mask_literal(self.stop_bits[t]) for t in range(len(self.jobs) + 1)]


MAX_EVENT_BITS = 64  # a thread's events travel as one std::uint64_t mask (realtime.cpp.j2 EventMask)


def _bits(task: ir.RobotTask, ctx: TaskContext, jobs: list[RtJob]) -> dict[int, list[tuple[int, Any]]]:
    """The events of each thread, numbered: a module's (its observers', its guards', then its
    deadline miss when the task names it, raised by the thread's loop: no condition), then the
    plant thread's guards (ctx.faults["instant"])."""
    index = {e: i for i, e in enumerate(ctx.event_names)}
    bits: dict[int, list[tuple[int, Any]]] = {}
    for j, s in zip(jobs, ctx.steps):
        hooks = list(s.events)
        ev = task.event(j.name + DEADLINE_SUFFIX)
        if ev is not None:
            j.miss_bit = len(hooks)
            hooks.append(EventHook("", cpp_names.ident(ev.ident, "event identifier"), cpp_names.event_text(ev.name),
                                   index[cpp_names.event_text(ev.name)]))
        bits[j.index] = list(enumerate(hooks))
    bits[len(jobs)] = list(enumerate(ctx.faults.get("instant", [])))
    for t, numbered in bits.items():
        if len(numbered) > MAX_EVENT_BITS:
            who = f"module '{jobs[t].name}'" if t < len(jobs) else f"the plant '{ctx.plant.name}'"
            raise cpp_names.CodegenError(f"{who} raises {len(numbered)} events (its observers', its guards' and its "
                                     f"deadline miss): the real-time target carries at most {MAX_EVENT_BITS} "
                                     "a thread; split the module")
    return bits


def _nan_bits(task: ir.RobotTask, ctx: TaskContext, bits: dict[int, list[tuple[int, Any]]]) -> dict[int, int]:
    """Per thread, the mask of the bits its NaN guards raise (the guard whose event the automaton
    takes first names `nan_port` in the summary)."""
    index = {e: i for i, e in enumerate(ctx.event_names)}
    nan = set(fault_guards.raised(task, index, NAN))
    return {t: sum(1 << b for b, e in hooks if e.name in nan)
            for t, hooks in bits.items()}


def _stop_bits(task: ir.RobotTask, ctx: TaskContext, bits: dict[int, list[tuple[int, Any]]],
               nan_bits: dict[int, int]) -> dict[int, int]:
    """Per thread, its NaN bits whose event the task handles by a T3 (orc's default or its own):
    a job that raises one does not publish its outputs. In logical time the T3 stops the robot
    in the same instant, before any value reaches the plant; in real time the readers would
    run before the automaton's reaction arrives (a NaN command in the plant: `diverged`)."""
    t3 = {h.event for h in task.exceptions if h.kind == "T3"}
    return {t: sum(1 << b for b, e in hooks if e.name in t3 and nan_bits[t] >> b & 1) for t, hooks in bits.items()}


def _copy(c: ir.Connection) -> str:
    return (f"S.{cpp_names.module_var(c.dst_module)}.{cpp_names.port_member('in', c.dst_port)} = "
            f"V.{cpp_names.module_var(c.src_module)}.{cpp_names.port_member('out', c.src_port)};")


def _outputs(ctx: TaskContext, index: dict[str, int], jobs: list[RtJob]) -> list[RtOutput]:
    """The automaton's outputs: statements on a module (`S.m_X.` ...) become commands."""
    out, next_id = [], 0
    for o in ctx.atr["outputs"]:
        stmts, commands = [], []
        for s in o["stmts"]:
            var = s[2:].split(".", 1)[0] if s.startswith("S.") else None
            if var is None or var not in index:
                stmts.append(s)
                continue
            jobs[index[var]].commands.append((next_id, s))
            commands.append((index[var], next_id))
            next_id += 1
        out.append(RtOutput(o["name"], stmts, commands))
    return out


class _Buffers:
    """The triple buffers, one per (writer, reading thread), in the order they are first needed."""

    def __init__(self, cls: dict[str, str], jobs: list[RtJob]) -> None:
        self.cls, self.jobs = cls, jobs
        self.all: list[RtBuffer] = []
        self.index = {j.var: j.index for j in jobs}

    def get(self, writer: str, reader: int) -> RtBuffer:
        for b in self.all:
            if b.writer == writer and b.reader == reader:
                return b
        b = RtBuffer(f"g_tb_{len(self.all)}", writer, self.cls[writer], reader)
        self.all.append(b)
        if writer in self.index:
            self.jobs[self.index[writer]].writes.append(b.name)
        return b


def _module_reads(task: ir.RobotTask, buffers: _Buffers, plant_i: int) -> None:
    """Each job's reads (a buffer per producer) and copies; the plant's buffers are made too."""
    index, jobs = buffers.index, buffers.jobs
    for c in task.connections:
        if c.sync == "event":
            continue
        src, dst = cpp_names.module_var(c.src_module), cpp_names.module_var(c.dst_module)
        reader = index.get(dst, plant_i)
        b = buffers.get(src, reader)
        wait = src in index and index[src] < reader  # an earlier producer: its first value is awaited
        read = RtRead(b.name, f"V.{src}", buffers.all.index(b) if wait else -1)
        if reader != plant_i:
            j = jobs[reader]
            if read not in j.reads:
                j.reads.append(read)
            j.copies.append(_copy(c))
            _synchronise(c.sync, b.name, j, jobs[index[src]] if src in index else None)


def _synchronise(sync: str, buffer: str, reader: RtJob, writer: RtJob | None) -> None:
    """async/sync: every job of the reader waits for a value the writer wrote since the reader
    last read (docs/timing.md, the timed simulation's rule); sync/sync: also the writer's next
    job waits until the reader has taken the previous value. The plant as the writer never
    waits for anyone, and its readers take its latest sample (as in the timed simulation)."""
    if writer is None or sync not in ("async/sync", "sync/sync"):
        return
    if buffer not in reader.awaits:
        reader.awaits.append(buffer)
    if sync == "sync/sync" and buffer not in writer.rendezvous:
        writer.rendezvous.append(buffer)


def realtime_context(task: ir.RobotTask, ctx: TaskContext) -> RtContext:
    steps: list[Step] = ctx.steps
    plant = ctx.plant
    rts = {rt.name: rt for rt in task_set(task, [s.name for s in steps])}
    procs = processors(task)
    jobs = [RtJob(i, s.name, s.var, s.period_us, s.offset_us, 10 + len(steps) - rts[s.name].rank,
                  processor=procs.index(rts[s.name].processor)) for i, s in enumerate(steps)]
    buffers = _Buffers({m.var: m.cpp_class for m in ctx.modules}, jobs)
    plant_i = len(jobs)
    # the plant reads every module: the command, and the trace's columns
    plant_reads = [RtRead(buffers.get(j.var, plant_i).name, f"V.{j.var}") for j in jobs]
    _module_reads(task, buffers, plant_i)
    for j in jobs:
        j.copies += takes(task, j.name)  # the event connections' latches (orc/codegen/event_links.py)
    plant_copies = [_copy(c) for c in task.connections if c.sync != "event" and c.dst_module == plant.name]
    bits = _bits(task, ctx, jobs)
    nan = _nan_bits(task, ctx, bits)
    plant_writes = [b.name for b in buffers.all if b.writer == plant.var]
    stop = _stop_bits(task, ctx, bits, nan)
    threads = [RtThread(t, jobs[t].name if t < len(jobs) else plant.name,
                        [RtEvent(mask_literal(1 << b), hook) for b, hook in bits[t]]) for t in range(len(jobs) + 1)]
    return RtContext(jobs, buffers.all, plant_reads, plant_copies, plant_writes, 11 + len(steps),
                     _outputs(ctx, buffers.index, jobs), bits, nan, stop,
                     [cpp_names.c_string(p) for p in procs], policy(ctx.base_tick_us), threads)


# The real-time target's own runtime headers, beside the simulators' (context.BASE_RUNTIME)
RUNTIME = ("rt.hpp", "rt_log.hpp", "rt_threads.hpp")
