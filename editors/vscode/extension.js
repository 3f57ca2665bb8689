// Starts `gracec lsp --stdio` for .grace files (diagnostics, hover, completion, definition,
// formatting). The command is the setting `grace.server.command`.
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const [command, ...args] = vscode.workspace
    .getConfiguration("grace")
    .get("server.command", ["gracec", "lsp", "--stdio"]);
  const serverOptions = { command, args };
  const clientOptions = {
    documentSelector: [
      { scheme: "file", language: "grace" },
      { scheme: "untitled", language: "grace" },
    ],
  };
  client = new LanguageClient("grace", "Grace language server", serverOptions, clientOptions);
  context.subscriptions.push({ dispose: () => client && client.stop() });
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
