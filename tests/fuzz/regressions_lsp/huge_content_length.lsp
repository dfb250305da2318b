Content-Length: 237

{"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"processId": null, "rootUri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------", "capabilities": {}}}Content-Length: 57

{"jsonrpc": "2.0", "method": "initialized", "params": {}}Content-Length: 1000000000000

{"jsonrpc": "2.0", "id": 2, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 14, "character": 4}}}Content-Length: 74

{"jsonrpc": "2.0", "id": 3, "method": "orc/waitForChecks", "params": null}Content-Length: 66

{"jsonrpc": "2.0", "id": 90, "method": "shutdown", "params": null}Content-Length: 52

{"jsonrpc": "2.0", "method": "exit", "params": null}