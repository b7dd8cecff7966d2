// Starts `capel lsp` (the `capel` binary on PATH, or `capel.path`) for capel files.
// Nothing is downloaded: install capel with `cargo install --path .` first.
"use strict";

const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration("capel").get("path") || "capel";
  const server = { command, args: ["lsp"] };
  client = new LanguageClient(
    "capel",
    "capel",
    { run: server, debug: server },
    { documentSelector: [{ scheme: "file", language: "capel" }] }
  );
  context.subscriptions.push(client);
  return client.start().catch((e) => {
    vscode.window.showErrorMessage(
      `capel: cannot start \`${command} lsp\` (${e.message}); is capel on PATH?`
    );
  });
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
