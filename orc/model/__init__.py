"""Robot models from the IR: numpy reference evaluation (numeric) and C++ generation (codegen).

Both read only `orc.ir.Robot` (modified Denavit-Hartenberg, Khalil-Kleinfinger convention).
"""
