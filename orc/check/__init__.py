"""AST -> checked IR (orc/ir.py): the checker (program.py, task.py, procedure.py) and its concerns,
each reporting to the diagnostic sink and going on: values and frames folded with units
(values.py), parameters, robots, events, faults, timing declarations, bounds and sizes, and the
schedulability analysis of the module tasks (taskset.py, schedulability.py, schedule.py)."""
