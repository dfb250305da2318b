"""Pictures of a Robot-task and its runs: figures of traces (`orc plot`, figures.py), the block
diagram and the automaton (`orc graph`, graph.py), the HTML report (`orc report`, report.py)."""
