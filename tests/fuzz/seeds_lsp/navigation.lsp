Content-Length: 237

{"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"processId": null, "rootUri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------", "capabilities": {}}}Content-Length: 57

{"jsonrpc": "2.0", "method": "initialized", "params": {}}Content-Length: 1184

{"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt", "languageId": "orc", "version": 1, "text": "// RR-2654 section 5.1.2, trajectory 2: leaving the shoulder singularity in another plane\n// (figure 3a (b), figures 5-7). x moves first, then y: Rd_int puts O4 on the z1 axis.\n// The paper gives 3 s in all and reaches the singular point at 1.5 s: two 1.5 s segments.\n// Detected at 0.6 s with det_s = 0.025; peak |qdot1| about 2 rad/s with the treatment.\nuse \"common/se3_tracking.rt\";\n\nconst Rd_init = [[0.0, 0.0, 1.0, -0.13], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.40]];\nconst Rd_int = [[0.0, 0.0, 1.0, 0.13], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.40]];\nconst Rd_fin = [[0.0, -1.0, 0.0, 0.13], [0.0, 0.0, 1.0, 0.399], [-1.0, 0.0, 0.0, 0.449]];\n\nrobot_task Shoulder2 extends SE3Tracking {\n  TG.via = [Rd_init, Rd_int, Rd_fin];\n  TG.durations = [1.5 s, 1.5 s];\n  PR.q0 = [0.0, -1.57, 1.57, 0.0, -1.57, 0.0] rad;\n  SING.det_s = 0.025;\n  TF.lambda_max = 0.001;\n  TF.T_lambda = 600 ms;\n}\n"}}}Content-Length: 276

{"jsonrpc": "2.0", "id": 2, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 14, "character": 4}}}Content-Length: 276

{"jsonrpc": "2.0", "id": 3, "method": "textDocument/hover", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 16, "character": 5}}}Content-Length: 281

{"jsonrpc": "2.0", "id": 4, "method": "textDocument/definition", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 14, "character": 3}}}Content-Length: 281

{"jsonrpc": "2.0", "id": 5, "method": "textDocument/completion", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 16, "character": 5}}}Content-Length: 280

{"jsonrpc": "2.0", "id": 6, "method": "textDocument/completion", "params": {"textDocument": {"uri": "file:///orc-fuzz-lsp-work-----------------------------------------------------------------------------------------------/shoulder_2.rt"}, "position": {"line": 4, "character": 2}}}Content-Length: 74

{"jsonrpc": "2.0", "id": 7, "method": "orc/waitForChecks", "params": null}Content-Length: 66

{"jsonrpc": "2.0", "id": 90, "method": "shutdown", "params": null}Content-Length: 52

{"jsonrpc": "2.0", "method": "exit", "params": null}