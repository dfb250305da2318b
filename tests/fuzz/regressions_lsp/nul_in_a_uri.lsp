Content-Length: 111

{"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"rootUri": "file:///a%00b", "capabilities": {}}}Content-Length: 165

{"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {"uri": "file:///nowhere/a%00b.rt", "languageId": "orc", "version": 1, "text": "x"}}}Content-Length: 168

{"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {"textDocument": {"uri": "file:///nowhere/a%00b.rt", "version": 2}, "contentChanges": [{"text": "y"}]}}Content-Length: 165

{"jsonrpc": "2.0", "id": 2, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///nowhere/a%00b.rt"}, "position": {"line": 0, "character": 0}}}Content-Length: 170

{"jsonrpc": "2.0", "id": 3, "method": "textDocument/definition", "params": {"textDocument": {"uri": "file:///nowhere/a%00b.rt"}, "position": {"line": 0, "character": 0}}}Content-Length: 170

{"jsonrpc": "2.0", "id": 4, "method": "textDocument/completion", "params": {"textDocument": {"uri": "file:///nowhere/a%00b.rt"}, "position": {"line": 0, "character": 0}}}Content-Length: 66

{"jsonrpc": "2.0", "id": 90, "method": "shutdown", "params": null}Content-Length: 52

{"jsonrpc": "2.0", "method": "exit", "params": null}