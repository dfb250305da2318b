// The orc extension: colouring comes from syntaxes/orc.tmLanguage.json (declared in package.json);
// this file starts the language server, `orc lsp` on stdio, for .rt and .robot files.
// Setting `orc.server.command` (default ["orc", "lsp"]) names the program, e.g. a venv's orc.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const [command, ...args] = vscode.workspace.getConfiguration("orc").get("server.command", ["orc", "lsp"]);
  const server = { command, args, transport: TransportKind.stdio };
  client = new LanguageClient("orc", "orc language server", server, {
    documentSelector: [{ scheme: "file", language: "orc" }],
  });
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
