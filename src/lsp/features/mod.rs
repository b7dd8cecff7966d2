//! The requests: each takes the workspace and the request's parameters and hands back
//! the answer as JSON. Bad parameters and positions outside a file are answers too
//! (an error, or nothing found), never a panic.

mod actions;
mod completion;
mod context;
mod definition;
mod diagnostics;
mod formatting;
mod hover;
mod rename;
mod request;
mod symbols;

use serde_json::Value;

use super::workspace::Workspace;
use actions::code_actions;
use completion::completion;
use definition::definition;
use formatting::formatting;
use hover::hover;
use rename::{prepare_rename, rename};
use request::{params, to_json};
use symbols::symbols;

pub use diagnostics::diagnostics;
pub use request::Failure;

/// Answers one request.
pub fn handle(ws: &Workspace, method: &str, p: Value) -> Result<Value, Failure> {
    match method {
        "textDocument/hover" => to_json(hover(ws, params(p)?)),
        "textDocument/definition" => to_json(definition(ws, params(p)?)),
        "textDocument/documentSymbol" => to_json(symbols(ws, params(p)?)),
        "textDocument/completion" => to_json(completion(ws, params(p)?)),
        "textDocument/prepareRename" => to_json(prepare_rename(ws, params(p)?)),
        "textDocument/rename" => to_json(rename(ws, params(p)?)?),
        "textDocument/codeAction" => to_json(code_actions(ws, params(p)?)),
        "textDocument/formatting" => to_json(formatting(ws, params(p)?)?),
        _ => Err(Failure::UnknownMethod),
    }
}
