"""Building and running generated Robot-task simulators: build cache, runs, traces, plots."""
