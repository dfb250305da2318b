Content-Length: 237

{"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"processId": null, "rootUri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------", "capabilities": {}}}Content-Length: 57

{"jsonrpc": "2.0", "method": "initialized", "params": {}}Content-Length: 77

{"jsonrpc": "2.0", "id": 2, "method": "$/cancelRequest", "params": {"id": 3}}Content-Length: 236

{"jsonrpc": "2.0", "id": 3, "method": "textDocument/didSave", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}}}Content-Length: 62

{"jsonrpc": "2.0", "id": 4, "method": "exit_", "params": null}Content-Length: 66

{"jsonrpc": "2.0", "id": 90, "method": "shutdown", "params": null}Content-Length: 52

{"jsonrpc": "2.0", "method": "exit", "params": null}