"""What a `behavior` block reads: the signals its statements test, found by walking its AST.

A signal counts as tested when it appears in a signal expression (`present`, or the delay of
`await`, `abort`, `suspend`, `every`, `loop ... each`) and is not a local signal of the block
(`signal S in ... end` shadows an event of the same name). Emitting a signal is not handling it.
"""
from __future__ import annotations

import dataclasses

from lark import Token, Tree


def signals_tested(body: object) -> frozenset[str]:
    """Names tested by the Esterel statement `body` (orc.esterel.ast, or a raw lark tree)."""
    if isinstance(body, Tree):
        return frozenset(_tested_in_tree(body))
    return frozenset(_tested(body))


def _tested(node: object) -> set[str]:
    from .esterel import ast as es  # the Esterel front end is another package: import lazily

    if isinstance(node, es.SigRef):
        return {node.name}
    if isinstance(node, es.Signal):
        return _tested(node.body) - set(node.names)
    if isinstance(node, (tuple, list)):
        return set().union(*(_tested(x) for x in node)) if node else set()
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        return set().union(*(_tested(getattr(node, f.name)) for f in dataclasses.fields(node)))
    return set()


def _tested_in_tree(tree: Tree[Token]) -> set[str]:
    """Fallback when orc.esterel is absent: every name under an `es_sig` node (no shadowing)."""
    out: set[str] = set()
    for sub in tree.iter_subtrees():
        if sub.data == "es_sig":
            out.update(str(t) for t in sub.children if isinstance(t, Token) and t.type == "NAME")
    return out
