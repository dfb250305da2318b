"""Temporal properties of a Robot-task (section 4.2.3 of RR-2654, docs/timing.md): the task set
(taskset), schedulability and latency analysis (analysis), deadline-miss events (events) and
the Gantt chart of a timed run (gantt)."""
