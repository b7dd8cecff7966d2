//! A language client for the tests: starts `capel lsp`, writes requests and
//! notifications, reads every message the server sends (on a thread of its own, with a
//! timeout, so that a server that hangs fails the test instead of stopping it).

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

use serde_json::{Value, json};

/// How long a test waits for one message before it calls the server hung.
pub const TIMEOUT: Duration = Duration::from_secs(60);

pub struct Client {
    child: Child,
    stdin: Option<ChildStdin>,
    incoming: Receiver<Value>,
    /// Notifications read while waiting for a response.
    pending: Vec<Value>,
    next_id: i64,
    stderr: Option<std::thread::JoinHandle<String>>,
}

pub fn fail(why: impl std::fmt::Display) -> ! {
    panic!("{why}")
}

fn frame(body: &str) -> Vec<u8> {
    format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
}

impl Client {
    /// Starts the server in `dir` and initializes it.
    pub fn start_in(dir: &Path) -> Self {
        let mut c = Self::spawn(dir);
        let init = c.request(
            "initialize",
            json!({ "processId": null, "capabilities": {}, "rootUri": null }),
        );
        assert!(
            init["result"]["capabilities"]["hoverProvider"].as_bool() == Some(true),
            "{init}"
        );
        c.notify("initialized", json!({}));
        c
    }

    /// Starts the server in `dir`, not initialized.
    pub fn spawn(dir: &Path) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_capel"))
            .arg("lsp")
            .current_dir(dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| fail(format!("cannot start capel lsp: {e}")));
        let stdout = child.stdout.take().unwrap_or_else(|| fail("no stdout"));
        let mut stderr = child.stderr.take().unwrap_or_else(|| fail("no stderr"));
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut len = 0usize;
                loop {
                    let mut line = String::new();
                    if r.read_line(&mut line).unwrap_or(0) == 0 {
                        return;
                    }
                    let line = line.trim_end();
                    if line.is_empty() {
                        break;
                    }
                    if let Some(v) = line.strip_prefix("Content-Length: ") {
                        len = v.parse().unwrap_or(0);
                    }
                }
                let mut body = vec![0; len];
                if r.read_exact(&mut body).is_err() {
                    return;
                }
                let v: Value = serde_json::from_slice(&body).unwrap_or(Value::Null);
                // Every message is JSON-RPC 2.0, as strict clients (pygls) require.
                assert_eq!(v["jsonrpc"], "2.0", "{v}");
                if tx.send(v).is_err() {
                    return;
                }
            }
        });
        let stderr = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = stderr.read_to_string(&mut s);
            s
        });
        Client {
            stdin: child.stdin.take(),
            child,
            incoming: rx,
            pending: Vec::new(),
            next_id: 0,
            stderr: Some(stderr),
        }
    }

    /// Starts the server in the repository root.
    pub fn start() -> Self {
        Self::start_in(Path::new(env!("CARGO_MANIFEST_DIR")))
    }

    pub fn send_raw(&mut self, bytes: &[u8]) {
        let stdin = self.stdin.as_mut().unwrap_or_else(|| fail("stdin closed"));
        stdin
            .write_all(bytes)
            .unwrap_or_else(|e| fail(format!("the server's stdin: {e}")));
        let _ = stdin.flush();
    }

    pub fn send(&mut self, v: &Value) {
        self.send_raw(&frame(&v.to_string()));
    }

    pub fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({ "jsonrpc": "2.0", "method": method, "params": params }));
    }

    fn recv(&mut self) -> Value {
        match self.incoming.recv_timeout(TIMEOUT) {
            Ok(v) => v,
            Err(RecvTimeoutError::Timeout) => fail("the server sent nothing for 60 s"),
            Err(RecvTimeoutError::Disconnected) => {
                let status = self.child.wait().ok();
                fail(format!("the server closed its output (status {status:?})"))
            }
        }
    }

    /// Sends a request and waits for its response (whole: `result` or `error`).
    pub fn request(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        self.send(&json!({ "jsonrpc": "2.0", "id": id, "method": method, "params": params }));
        self.response(&json!(id))
    }

    /// Waits for the response with `id`.
    pub fn response(&mut self, id: &Value) -> Value {
        loop {
            let v = self.recv();
            if v.get("method").is_none() && &v["id"] == id {
                return v;
            }
            self.pending.push(v);
        }
    }

    /// The result of a request that must succeed.
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        let r = self.request(method, params);
        assert!(r.get("error").is_none(), "{method} failed: {r}");
        r["result"].clone()
    }

    /// Waits for the diagnostics of `uri` at `version` (the last ones published).
    pub fn diagnostics(&mut self, uri: &str, version: i64) -> Vec<Value> {
        loop {
            if let Some(i) = self.pending.iter().rposition(|v| {
                v["method"] == "textDocument/publishDiagnostics"
                    && v["params"]["uri"] == uri
                    && v["params"]["version"] == version
            }) {
                let v = self.pending.remove(i);
                self.pending.retain(|p| {
                    !(p["method"] == "textDocument/publishDiagnostics" && p["params"]["uri"] == uri)
                });
                return v["params"]["diagnostics"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default();
            }
            let v = self.recv();
            self.pending.push(v);
        }
    }

    /// Waits until the server has handled everything sent so far (a request's answer
    /// comes after the diagnostics of every earlier edit), then forgets the diagnostics
    /// published until then.
    pub fn sync(&mut self) {
        let r = self.request("capel/sync", Value::Null);
        assert_eq!(r["error"]["code"], -32601, "{r}");
        self.pending
            .retain(|p| p["method"] != "textDocument/publishDiagnostics");
    }

    /// Opens a file with its text on disk (or `text`), version 1.
    pub fn open(&mut self, path: &Path, text: Option<&str>) -> String {
        let uri = uri(path);
        let text = match text {
            Some(t) => t.to_string(),
            None => std::fs::read_to_string(path)
                .unwrap_or_else(|e| fail(format!("{}: {e}", path.display()))),
        };
        let lang = path.extension().and_then(|e| e.to_str()).unwrap_or("capel");
        self.notify(
            "textDocument/didOpen",
            json!({ "textDocument": { "uri": uri, "languageId": lang, "version": 1, "text": text } }),
        );
        uri
    }

    pub fn close(&mut self, uri: &str) {
        self.notify(
            "textDocument/didClose",
            json!({ "textDocument": { "uri": uri } }),
        );
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Closes the server's input and waits for it: whether it exited with status 0.
    pub fn wait_success(&mut self) -> bool {
        drop(self.stdin.take());
        self.child.wait().is_ok_and(|s| s.success())
    }

    /// Ends the session; returns the server's standard error.
    pub fn finish(mut self) -> String {
        let r = self.request("shutdown", Value::Null);
        assert!(r.get("error").is_none(), "shutdown: {r}");
        self.notify("exit", Value::Null);
        drop(self.stdin.take());
        let status = self.child.wait().unwrap_or_else(|e| fail(e));
        let err = self
            .stderr
            .take()
            .and_then(|h| h.join().ok())
            .unwrap_or_default();
        assert!(status.success(), "capel lsp exited with {status}: {err}");
        err
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        if self.stdin.is_some() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// The `file:` URI the server names `path` by (absolute; spaces and other bytes
/// percent-encoded).
pub fn uri(path: &Path) -> String {
    let abs = absolute(path);
    let mut s = String::from("file://");
    for b in abs.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

pub fn absolute(path: &Path) -> PathBuf {
    if path.is_absolute() {
        path.to_path_buf()
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
    }
}

/// The LSP position (line, UTF-16 column) of byte `at` of `text`.
pub fn position(text: &str, at: usize) -> Value {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count();
    let col: usize = before
        .rsplit('\n')
        .next()
        .unwrap_or("")
        .chars()
        .map(char::len_utf16)
        .sum();
    json!({ "line": line, "character": col })
}

/// The position of the `n`th (0-based) occurrence of `needle` in `text`, plus `offset`
/// bytes.
pub fn find(text: &str, needle: &str, n: usize, offset: usize) -> Value {
    let at = text
        .match_indices(needle)
        .nth(n)
        .map(|(i, _)| i + offset)
        .unwrap_or_else(|| fail(format!("`{needle}` not found {n} times")));
    position(text, at)
}

/// Text document and position parameters.
pub fn at(uri: &str, pos: Value) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": pos })
}
