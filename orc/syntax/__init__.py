"""Source -> tree -> AST: the grammar's tables (grammar_cache.py), parsing with its diagnostics
(parser.py), the syntax tree (ast.py, procedure_ast.py, built by to_ast.py), and reading a program
with its `use`s (loader.py, trees memoized by tree_memo.py). No semantics: orc/check does that."""
