Content-Length: 237

{"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"processId": null, "rootUri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------", "capabilities": {}}}Content-Length: 57

{"jsonrpc": "2.0", "method": "initialized", "params": {}}Content-Length: 205

{"jsonrpc": "2.0", "method": "notebookDocument/didChange", "params": {"notebookDocument": {"uri": "file:///n", "version": 2}, "change": {"cells": {"structure": {"array": {"start": 5, "deleteCount": 3}}}}}}Content-Length: 145

{"jsonrpc": "2.0", "id": 2, "method": "notebookDocument/didClose", "params": {"notebookDocument": {"uri": "file:///n"}, "cellTextDocuments": []}}Content-Length: 66

{"jsonrpc": "2.0", "id": 90, "method": "shutdown", "params": null}Content-Length: 52

{"jsonrpc": "2.0", "method": "exit", "params": null}