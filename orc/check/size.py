"""The size of a task orc checks (docs/language.md, "Size bounds").

The checker's work is linear in the modules, events and list elements of a task (each item is
looked up by name, never compared with every other); these bounds keep the whole of `orc
check` short, including what grows faster than linearly by nature: the exact response-time
analysis (each module against the modules of higher priority with other periods or release
jitters, iterated once more per same-release wait in a chain) and the task's automaton, built
over its events (orc/esterel). Past a bound: an error at the first item beyond it, and that
item and the rest are not checked further.
"""
from __future__ import annotations

MAX_MODULES = 1000  # modules of one robot task, the plant included
MAX_EVENTS = 256  # events of one robot task: the signals of its automaton
MAX_LIST_ITEMS = 10_000  # elements of one list value: via frames, durations, a matrix's rows
MAX_SYNC_WAITS = 64  # same-release waits (async/sync, sync/sync links at one period): release jitters
