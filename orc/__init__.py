"""orc: ORCCAD rebuilt. Robot-tasks in, checked IR, Esterel-style automata and C++17/Eigen out."""
__version__ = "0.1.0"
