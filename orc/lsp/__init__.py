"""Editor support: a language server for `.rt` files (`orc lsp`, on stdio; docs/editor.md).

`analysis` runs `orc check`'s pipeline on an editor's buffers, `index` finds what each name of a
spec refers to (modules, ports, events, classes, parameters), `describe` words hovers from the
class registry, `complete` proposes classes and parameters, `server` wires these to pygls,
`checks` runs the checks in the background (debounced, the latest text wins), `framing` reads
the input's frames without trusting them and `rpc` answers every message (docs/reliability.md,
"Language server stream").
Only `orc lsp` imports this package (pygls stays out of the other commands).
"""
