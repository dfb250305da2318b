Content-Length: 275

{"jsonrpc": "2.0", "id": 1, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 0, "character": 0}}}Content-Length: 237

{"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"processId": null, "rootUri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------", "capabilities": {}}}Content-Length: 57

{"jsonrpc": "2.0", "method": "initialized", "params": {}}Content-Length: 83

{"jsonrpc": "2.0", "id": 2, "method": "initialize", "params": {"capabilities": {}}}Content-Length: 73

{"jsonrpc": "2.0", "id": 3, "method": "textDocument/hover", "params": {}}Content-Length: 64

{"jsonrpc": "2.0", "id": 4, "method": "no/such", "params": null}Content-Length: 45

{"jsonrpc": "2.0", "id": true, "method": "x"}Content-Length: 2

[]Content-Length: 9

{not jsonContent-Length: 68

{"jsonrpc": "2.0", "method": "$/cancelRequest", "params": {"id": 3}}Content-Length: 77

{"jsonrpc": "2.0", "id": 5, "method": "$/cancelRequest", "params": {"id": 3}}Content-Length: 43

{"jsonrpc": "2.0", "id": 6, "result": null}Content-Length: 65

{"jsonrpc": "2.0", "id": 7, "method": "shutdown", "params": null}Content-Length: 275

{"jsonrpc": "2.0", "id": 8, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 0, "character": 0}}}Content-Length: 52

{"jsonrpc": "2.0", "method": "exit", "params": null}