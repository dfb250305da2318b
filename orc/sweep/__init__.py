"""`orc sweep`: a study of a Robot-task over its run-time parameters, built once.

grid.py parses the axes (`--grid M.P=a:b:n`, `--grid M.P=v1,v2`, a vector's number `M.P[i]=...`,
whole values `M.P=[..],[..]`; `--random N`) with diagnostics in the option's text, perturb.py
the `--perturb M.P=normal(S)|uniform(H)` draws, leaves.py addresses the numbers of a value;
points.py checks every point with the spec's checker (checking.py: the task's checks, the
constants and robots folded once) and writes its parameter block (orc/classes/runtime_params.py),
local.py and cluster.py run chunks of points through the simulator's `--batch` (threads here, or
Dask workers), results.py reduces each run's summary to one row and picks the best under the
stated criterion, plots.py draws the heatmaps and the Pareto front, cli.py is the command.
"""
