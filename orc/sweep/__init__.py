"""`orc sweep`: a study of a Robot-task over its run-time parameters, built once.

grid.py parses the axes (`--grid M.P=a:b:n`, `--grid M.P=v1,v2`, `--random N`), points.py checks
every point with the spec's checker and writes its parameter block (orc/codegen/runtime_params.py),
local.py and cluster.py run chunks of points through the simulator's `--batch` (threads here, or
Dask workers), results.py reduces each run's summary to one row and picks the best under the
stated criterion, plots.py draws the heatmaps and the Pareto front, cli.py is the command.
"""
