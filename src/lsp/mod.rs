//! `capel lsp`: a language server over standard input and output, for domain, model and
//! scenario files. The editor's text goes through the same parser, checker and printer
//! as `capel check` and `capel fmt`; hands back diagnostics, hovers, definitions, the
//! outline, completions, renames, quick fixes and formatting edits.
//!
//! Built on `lsp-types` (the protocol's types) and `lsp-server`'s message types, the
//! pair rust-analyzer uses: synchronous, no async runtime, so one loop handles one
//! message at a time and a test sees the same answers in the same order every run. The
//! framing is the server's own (`transport`), so that a malformed message is answered
//! with a JSON-RPC error and the session goes on.

mod document;
mod features;
mod index;
mod transport;
mod workspace;

use std::collections::BTreeSet;
use std::io::{self, Write};

use lsp_server::{Message, Notification, Request, RequestId, Response};
use lsp_types::notification::Notification as _;
use lsp_types::{
    CodeActionKind, CodeActionProviderCapability, CompletionOptions, HoverProviderCapability,
    InitializeResult, OneOf, PublishDiagnosticsParams, RenameOptions, ServerCapabilities,
    ServerInfo, TextDocumentSyncCapability, TextDocumentSyncKind, Uri,
};
use serde_json::{Value, json};
use std::sync::mpsc::{Receiver, TryRecvError};

use document::Document;
pub use document::{LineIndex, path_to_uri, uri_to_path};
use transport::Incoming;
use workspace::Workspace;

/// JSON-RPC and LSP error codes the server answers with.
mod code {
    pub const METHOD_NOT_FOUND: i32 = -32601;
    pub const INVALID_PARAMS: i32 = -32602;
    pub const INTERNAL: i32 = -32603;
    pub const NOT_INITIALIZED: i32 = -32002;
    pub const INVALID_REQUEST: i32 = -32600;
    pub const REQUEST_FAILED: i32 = -32803;
}

/// Serves one client on standard input and output until it sends `exit` or closes the
/// stream.
pub fn serve_stdio() -> io::Result<()> {
    let (tx, rx) = std::sync::mpsc::sync_channel(16);
    // Reads frames on their own thread, so that the loop can tell whether more edits are
    // waiting before it spends time on diagnostics.
    let reader = std::thread::spawn(move || -> io::Result<()> {
        let stdin = io::stdin();
        let mut input = stdin.lock();
        while let Some(frame) = transport::read(&mut input)? {
            let exit =
                matches!(&frame, Incoming::Message(Message::Notification(n)) if n.method == "exit");
            if tx.send(frame).is_err() || exit {
                break;
            }
        }
        Ok(())
    });
    let stdout = io::stdout();
    let mut server = Server::new(stdout.lock());
    server.run(&rx)?;
    drop(rx);
    // The reader may still wait on a stdin the client keeps open after `exit`: it ends
    // with the process.
    if reader.is_finished() {
        reader.join().unwrap_or(Ok(()))?;
    }
    Ok(())
}

/// Where the session is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    Uninitialized,
    Running,
    ShutDown,
}

struct Server<W: Write> {
    out: W,
    state: State,
    ws: Workspace,
    /// Files whose diagnostics are out of date, published when no message waits.
    stale: BTreeSet<String>,
}

impl<W: Write> Server<W> {
    fn new(out: W) -> Self {
        Server {
            out,
            state: State::Uninitialized,
            ws: Workspace::default(),
            stale: BTreeSet::new(),
        }
    }

    fn run(&mut self, rx: &Receiver<Incoming>) -> io::Result<()> {
        loop {
            let frame = match rx.try_recv() {
                Ok(f) => f,
                Err(TryRecvError::Empty) => {
                    self.publish_stale()?;
                    match rx.recv() {
                        Ok(f) => f,
                        Err(_) => return Ok(()),
                    }
                }
                Err(TryRecvError::Disconnected) => return Ok(()),
            };
            match frame {
                Incoming::Malformed { code, id, reason } => {
                    self.send(json!({
                        "jsonrpc": "2.0",
                        "id": id.unwrap_or(Value::Null),
                        "error": { "code": code, "message": reason },
                    }))?;
                }
                Incoming::Message(Message::Request(r)) => self.request(r)?,
                Incoming::Message(Message::Notification(n)) => {
                    if n.method == "exit" {
                        return Ok(());
                    }
                    self.notification(n);
                }
                // The server sends no requests, so no response is awaited.
                Incoming::Message(Message::Response(_)) => {}
            }
        }
    }

    fn send(&mut self, v: Value) -> io::Result<()> {
        transport::write(&mut self.out, &v)
    }

    fn respond(&mut self, r: Response) -> io::Result<()> {
        let mut v = json!(r);
        if let Some(o) = v.as_object_mut() {
            o.insert("jsonrpc".to_string(), json!("2.0"));
        }
        self.send(v)
    }

    fn error(&mut self, id: RequestId, code: i32, message: String) -> io::Result<()> {
        self.respond(Response::new_err(id, code, message))
    }

    fn request(&mut self, r: Request) -> io::Result<()> {
        match (self.state, r.method.as_str()) {
            (State::Uninitialized, "initialize") => {
                self.state = State::Running;
                let result = InitializeResult {
                    capabilities: capabilities(),
                    server_info: Some(ServerInfo {
                        name: "capel".to_string(),
                        version: Some(env!("CARGO_PKG_VERSION").to_string()),
                    }),
                };
                return self.respond(Response::new_ok(r.id, result));
            }
            (State::Uninitialized, _) => {
                return self.error(
                    r.id,
                    code::NOT_INITIALIZED,
                    "the server is not initialized: send `initialize` first".to_string(),
                );
            }
            (_, "initialize") => {
                return self.error(
                    r.id,
                    code::INVALID_REQUEST,
                    "`initialize` was already sent".to_string(),
                );
            }
            (State::ShutDown, _) => {
                return self.error(
                    r.id,
                    code::INVALID_REQUEST,
                    "the server is shut down: send `exit`".to_string(),
                );
            }
            (State::Running, "shutdown") => {
                self.state = State::ShutDown;
                return self.respond(Response::new_ok(r.id, Value::Null));
            }
            (State::Running, _) => {}
        }
        // A request answers about the text as it is now: diagnostics are published
        // before it, so that a client sees them in the order of its edits.
        self.publish_stale()?;
        let id = r.id.clone();
        // INVARIANT: handlers do not panic (bad input is an error answer); should one,
        // the request gets an internal error and the session goes on.
        let answer = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            features::handle(&self.ws, &r.method, r.params)
        }));
        match answer {
            Ok(Ok(v)) => self.respond(Response::new_ok(id, v)),
            Ok(Err(features::Failure::UnknownMethod)) => self.error(
                id,
                code::METHOD_NOT_FOUND,
                format!("capel lsp does not handle `{}`", r.method),
            ),
            Ok(Err(features::Failure::Params(e))) => self.error(id, code::INVALID_PARAMS, e),
            Ok(Err(features::Failure::Refused(e))) => self.error(id, code::REQUEST_FAILED, e),
            Err(_) => self.error(
                id,
                code::INTERNAL,
                format!("capel lsp failed on `{}`; this is a bug in capel", r.method),
            ),
        }
    }

    fn notification(&mut self, n: Notification) {
        if self.state != State::Running {
            return;
        }
        use lsp_types::notification as N;
        match n.method.as_str() {
            N::DidOpenTextDocument::METHOD => {
                if let Ok(p) =
                    serde_json::from_value::<lsp_types::DidOpenTextDocumentParams>(n.params)
                {
                    let d = p.text_document;
                    self.ws
                        .open(Document::new(d.uri.clone(), d.text, d.version));
                    self.touched(&d.uri);
                }
            }
            N::DidChangeTextDocument::METHOD => {
                if let Ok(p) =
                    serde_json::from_value::<lsp_types::DidChangeTextDocumentParams>(n.params)
                {
                    let uri = p.text_document.uri;
                    if let Some(doc) = self.ws.docs.get_mut(uri.as_str()) {
                        doc.apply(p.content_changes, p.text_document.version);
                        self.touched(&uri);
                    }
                }
            }
            N::DidSaveTextDocument::METHOD => {
                // A saved file may be another's domain or URDF on disk: check them all.
                self.stale.extend(self.ws.docs.keys().cloned());
            }
            N::DidCloseTextDocument::METHOD => {
                if let Ok(p) =
                    serde_json::from_value::<lsp_types::DidCloseTextDocumentParams>(n.params)
                {
                    let uri = p.text_document.uri;
                    let was_domain = self.ws.get(&uri).is_some_and(|d| d.kind() == Some("capel"));
                    self.ws.close(&uri);
                    self.stale.remove(uri.as_str());
                    // Clear what the editor shows for a file no longer open.
                    let _ = self.send(json!({
                        "jsonrpc": "2.0",
                        "method": N::PublishDiagnostics::METHOD,
                        "params": PublishDiagnosticsParams::new(uri, Vec::new(), None),
                    }));
                    if was_domain {
                        self.stale.extend(self.ws.docs.keys().cloned());
                    }
                }
            }
            _ => {}
        }
    }

    /// A file changed: its diagnostics are stale, and when it is a domain, so are those
    /// of every other open file (they may name it).
    fn touched(&mut self, uri: &Uri) {
        self.stale.insert(uri.as_str().to_string());
        if self.ws.get(uri).is_some_and(|d| d.kind() == Some("capel")) {
            self.stale.extend(self.ws.docs.keys().cloned());
        }
    }

    fn publish_stale(&mut self) -> io::Result<()> {
        for key in std::mem::take(&mut self.stale) {
            let Some(doc) = self.ws.docs.get(&key) else {
                continue;
            };
            let diagnostics = features::diagnostics(&self.ws, doc);
            let params =
                PublishDiagnosticsParams::new(doc.uri.clone(), diagnostics, Some(doc.version));
            self.send(json!({
                "jsonrpc": "2.0",
                "method": "textDocument/publishDiagnostics",
                "params": params,
            }))?;
        }
        Ok(())
    }
}

fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Kind(
            TextDocumentSyncKind::INCREMENTAL,
        )),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec!["(".to_string(), ":".to_string(), " ".to_string()]),
            ..CompletionOptions::default()
        }),
        rename_provider: Some(OneOf::Right(RenameOptions {
            prepare_provider: Some(true),
            work_done_progress_options: Default::default(),
        })),
        code_action_provider: Some(CodeActionProviderCapability::Options(
            lsp_types::CodeActionOptions {
                code_action_kinds: Some(vec![CodeActionKind::QUICKFIX]),
                ..Default::default()
            },
        )),
        document_formatting_provider: Some(OneOf::Left(true)),
        ..ServerCapabilities::default()
    }
}
