"""`orc lsp`: the language server on stdin/stdout (JSON-RPC, the Language Server Protocol)."""
from __future__ import annotations

import argparse


def cmd_lsp(args: argparse.Namespace) -> int:
    from ..lsp.rpc import serve  # pygls loads here: no other command pays for it
    from ..lsp.server import make_server

    server = make_server()
    return serve(server, server.checks.stop)
