"""`orc lsp`: the language server on stdin/stdout (JSON-RPC, the Language Server Protocol)."""
from __future__ import annotations

import argparse


def cmd_lsp(args: argparse.Namespace) -> int:
    from .server import make_server  # pygls loads here: no other command pays for it

    make_server().start_io()
    return 0
