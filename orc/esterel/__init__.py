"""Pure Esterel for Robot-task behaviours: parse, expand to the kernel, react constructively,
build the minimised Mealy automaton, print it (text, DOT, C++), generate and verify the ATR.

Public entry points: syntax.parse_module_file / to_esterel_ast, atr.generate_atr,
printer.print_module, automaton.build (-> Automaton.to_text / to_dot / step / run),
cpp.emit_automaton, verify.verify_task, cli.cmd_esterel / cmd_verify. See docs/esterel.md.
"""
