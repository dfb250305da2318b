"""The pure Esterel kernel: its statements, with the constructors that compute their summaries.

Kernel: nothing, pause, emit, present, suspend, seq, loop, par, trap, exit, signal (the notes'
list), plus the counters of counted delays (Esterel v5's): `KCount` sets a counter on entry,
`KDec` decrements it, and the test `KZero` is true when that decrement brings it to 0. The derived statements of the source AST are expanded into it, with names resolved and
the static checks made, by orc/esterel/kernel_expand.py (which depends on this module, never
the other way); orc/esterel/reaction.py runs kernel programs.

Every node carries `mask` (the bit set of the pause ids below it: a node is active in a state
iff mask & state) and `codes` (completion codes it may return in the instant it starts; a loop
whose body may return 0 is instantaneous).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..source import Span

Ref = tuple[str, object]  # ("i", name) input, ("o", name) output, ("l", decl_id) local


# --------------------------------------------------------------------------- tests
@dataclass(frozen=True, slots=True)
class KSig:
    ref: Ref
    name: str


@dataclass(frozen=True, slots=True)
class KNot:
    arg: KTest


@dataclass(frozen=True, slots=True)
class KAnd:
    args: tuple[KTest, ...]


@dataclass(frozen=True, slots=True)
class KOr:
    args: tuple[KTest, ...]


@dataclass(frozen=True, slots=True)
class KZero:
    """True when counter `cid`'s decrement of this instant brings it to 0 (it held 1 at the
    start of the instant); only tested right after that decrement (orc/esterel/kernel_expand.py)."""

    cid: int
    name: str  # the counter's display name ("c1")


KTest = KSig | KNot | KAnd | KOr | KZero


# --------------------------------------------------------------------------- statements
@dataclass(frozen=True, slots=True)
class KNothing:
    span: Span
    mask: int = 0
    codes: frozenset[int] = frozenset({0})


@dataclass(frozen=True, slots=True)
class KPause:
    span: Span
    pid: int
    mask: int
    codes: frozenset[int] = frozenset({1})


@dataclass(frozen=True, slots=True)
class KEmit:
    span: Span
    ref: Ref
    name: str
    mask: int = 0
    codes: frozenset[int] = frozenset({0})


@dataclass(frozen=True, slots=True)
class KExit:
    span: Span
    depth: int
    mask: int = 0
    codes: frozenset[int] = frozenset()

    def __post_init__(self) -> None:
        object.__setattr__(self, "codes", frozenset({2 + self.depth}))


@dataclass(frozen=True, slots=True)
class KPresent:
    span: Span
    test: KTest
    then: KStmt
    orelse: KStmt
    mask: int
    codes: frozenset[int]


@dataclass(frozen=True, slots=True)
class KSuspend:
    span: Span
    body: KStmt
    test: KTest
    mask: int
    codes: frozenset[int]
    pids: tuple[int, ...]  # pauses kept selected when the body is frozen


@dataclass(frozen=True, slots=True)
class KSeq:
    span: Span
    items: tuple[KStmt, ...]
    mask: int
    codes: frozenset[int]


@dataclass(frozen=True, slots=True)
class KPar:
    span: Span
    branches: tuple[KStmt, ...]
    mask: int
    codes: frozenset[int]
    pids: tuple[int, ...]  # pauses killed when a branch exits a trap


@dataclass(frozen=True, slots=True)
class KLoop:
    span: Span
    body: KStmt
    lid: int
    mask: int
    codes: frozenset[int]


@dataclass(frozen=True, slots=True)
class KTrap:
    span: Span
    body: KStmt
    mask: int
    codes: frozenset[int]


@dataclass(frozen=True, slots=True)
class KSignal:
    span: Span
    decl: int
    name: str
    body: KStmt
    mask: int
    codes: frozenset[int]


@dataclass(frozen=True, slots=True)
class KCount:
    """Counter `cid` := `init` (the entry into a counted delay)."""

    span: Span
    cid: int
    init: int
    mask: int = 0
    codes: frozenset[int] = frozenset({0})


@dataclass(frozen=True, slots=True)
class KDec:
    """Counter `cid` := counter - 1 (an occurrence of the delay's signal)."""

    span: Span
    cid: int
    mask: int = 0
    codes: frozenset[int] = frozenset({0})


KStmt = (KNothing | KPause | KEmit | KExit | KPresent | KSuspend | KSeq | KPar | KLoop | KTrap | KSignal
         | KCount | KDec)


@dataclass(frozen=True, slots=True)
class PauseInfo:
    label: str  # the source statement the pause belongs to ("await A", "halt", "pause")
    span: Span


@dataclass(frozen=True, slots=True)
class CounterInfo:
    """A counted delay's counter: set to `init` on entry, live while pause `pid` is selected."""

    name: str  # "c1", "c2", ... in expansion order
    init: int
    pid: int
    label: str  # the source statement ("await 3 S")
    span: Span


@dataclass(frozen=True, slots=True)
class KProgram:
    name: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    body: KStmt
    pauses: tuple[PauseInfo, ...]
    span: Span
    counters: tuple[CounterInfo, ...] = ()
    tag: str = ""  # keeps its counters' BDD variables apart from another program's in one manager


# --------------------------------------------------------------------------- helpers
def _pids(mask: int) -> tuple[int, ...]:
    return tuple(i for i in range(mask.bit_length()) if mask >> i & 1)


def _trap_codes(codes: frozenset[int]) -> frozenset[int]:
    return frozenset(0 if k in (0, 2) else (1 if k == 1 else k - 1) for k in codes)


def seq(span: Span, items: list[KStmt]) -> KStmt:
    flat: list[KStmt] = []
    for it in items:
        flat.extend(it.items if isinstance(it, KSeq) else (it,))
    flat = [it for it in flat if not isinstance(it, KNothing)] or [KNothing(span)]
    if len(flat) == 1:
        return flat[0]
    codes: set[int] = set()
    alive = True  # control may reach the next item
    for it in flat:
        if not alive:
            break
        codes |= it.codes - {0}
        alive = 0 in it.codes
    if alive:
        codes.add(0)
    mask = 0
    for it in flat:
        mask |= it.mask
    return KSeq(span, tuple(flat), mask, frozenset(codes))


def par(span: Span, branches: list[KStmt]) -> KStmt:
    if len(branches) == 1:
        return branches[0]
    codes = {0}
    for b in branches:
        codes = {max(a, c) for a in codes for c in b.codes}
    mask = 0
    for b in branches:
        mask |= b.mask
    return KPar(span, tuple(branches), mask, frozenset(codes), _pids(mask))


def present(span: Span, test: KTest, then: KStmt, orelse: KStmt) -> KStmt:
    return KPresent(span, test, then, orelse, then.mask | orelse.mask, then.codes | orelse.codes)


def trap(span: Span, body: KStmt) -> KStmt:
    return KTrap(span, body, body.mask, _trap_codes(body.codes))


def suspend(span: Span, body: KStmt, test: KTest) -> KStmt:
    return KSuspend(span, body, test, body.mask, body.codes, _pids(body.mask))


def signal(span: Span, decl: int, name: str, body: KStmt) -> KStmt:
    return KSignal(span, decl, name, body, body.mask, body.codes)


