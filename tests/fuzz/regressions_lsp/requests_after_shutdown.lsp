Content-Length: 237

{"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"processId": null, "rootUri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------", "capabilities": {}}}Content-Length: 57

{"jsonrpc": "2.0", "method": "initialized", "params": {}}Content-Length: 65

{"jsonrpc": "2.0", "id": 2, "method": "shutdown", "params": null}Content-Length: 276

{"jsonrpc": "2.0", "id": 3, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 14, "character": 4}}}Content-Length: 83

{"jsonrpc": "2.0", "id": 4, "method": "initialize", "params": {"capabilities": {}}}Content-Length: 65

{"jsonrpc": "2.0", "id": 5, "method": "shutdown", "params": null}Content-Length: 52

{"jsonrpc": "2.0", "method": "exit", "params": null}