"""`orc lsp`: the language server on stdin/stdout (JSON-RPC, the Language Server Protocol)."""
from __future__ import annotations

import argparse


def cmd_lsp(args: argparse.Namespace) -> int:
    from .rpc import serve  # pygls loads here: no other command pays for it
    from .server import make_server

    server = make_server()
    return serve(server, server.checks.stop)
