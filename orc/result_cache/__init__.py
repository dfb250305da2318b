"""The command result cache: `orc check` and `orc run` of inputs seen before skip the compiler.

A command's front end (parse, check, automaton, generated code) is a pure function of the
files it reads, its options, the environment variables orc reads and orc itself. Its result --
what it printed, its exit status and, for `orc run`, what the run needs of the compiled task
(orc/result_cache/run_plan.py) -- is kept as JSON in `<cache>/front/` (orc/memo_store.py), keyed by
orc's version and the hash of its sources, the installed packages, the Python, the current
folder, the options and the bytes of the top file. Every other file the computation read, every
path whose existence it tested and every folder it listed is recorded while it runs
(orc/result_cache/record.py) and checked again before the entry is used: a changed `use`d file, robot
file, robot library, orc.toml or user module body, or a file that appeared where the loader
looked, sends the command down the full path, which rewrites the entry. `ORC_FRONT_CACHE=0`
turns the cache off (the baseline of bench/bench_front.py). docs/performance.md.

A command the cache cannot answer (a new `--set` value) is computed with three memos that skip
what its new inputs do not reach: the checker's numeric kernels and each file's syntax tree,
by the content of their inputs (orc/memo.py, orc/syntax/tree_memo.py), and, for `orc run`,
the generated code of a task of the same structure (orc/result_cache/structure.py).
"""
