Content-Length: 109

{"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"rootUri": "file://[x/y", "capabilities": {}}}Content-Length: 160

{"jsonrpc": "2.0", "id": 2, "method": "initialize", "params": {"rootUri": null, "capabilities": {}, "workspaceFolders": [{"uri": "http://[::1/", "name": "w"}]}}Content-Length: 83

{"jsonrpc": "2.0", "id": 3, "method": "initialize", "params": {"capabilities": {}}}Content-Length: 155

{"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {"uri": "file://[x/a.rt", "languageId": "orc", "version": 1, "text": "x"}}}Content-Length: 155

{"jsonrpc": "2.0", "id": 4, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file://[x/a.rt"}, "position": {"line": 0, "character": 0}}}Content-Length: 160

{"jsonrpc": "2.0", "id": 5, "method": "textDocument/definition", "params": {"textDocument": {"uri": "file://[x/a.rt"}, "position": {"line": 0, "character": 0}}}Content-Length: 66

{"jsonrpc": "2.0", "id": 90, "method": "shutdown", "params": null}Content-Length: 52

{"jsonrpc": "2.0", "method": "exit", "params": null}