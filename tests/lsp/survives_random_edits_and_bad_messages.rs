//! A server that survives: random edit sequences over the shipped files and fixtures
//! (insertions of half-typed tokens and unbalanced parentheses, deletions of spans),
//! requests at random and out-of-range positions, malformed JSON-RPC and unknown
//! methods. Every request is answered, the server's text stays the editor's, it never
//! panics and its memory stays bounded. `cargo test` runs 1,000 sequences; the ignored
//! test runs 10,000.

use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use crate::client::{Client, absolute, fail, position};

fn files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for dir in [
        "domains/furniture",
        "domains/furniture/snapshots",
        "tests/fixtures/errors",
        "tests/fixtures/scenario",
        "tests/fixtures/rules",
        "tests/fixtures/domain",
    ] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.extension()
                .is_some_and(|x| x == "capel" || x == "rules" || x == "scenario")
            {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Pieces of text an editor passes through while a person types.
const PIECES: &[&str] = &[
    "(",
    ")",
    "((",
    "))",
    "(and",
    "(not ",
    " (jointOpen ?x)",
    ":",
    ":obj",
    ":objects",
    ":from ",
    "?",
    "?x",
    "jointOp",
    "\"",
    "\"../x.urdf\"",
    ";",
    "; note\n",
    "\n",
    " ",
    "0.",
    "-1e400",
    "1e-5",
    "(rule",
    "(action c9",
    ":outcomes ((0.5",
    "noise",
    "é",
    "😀",
    "\t",
    "(o9 handle :model cabinet",
    ":joint ",
    "(config ",
    "(task t :from",
    "\r\n",
];

/// A position anywhere in `text`, or past its end now and then.
fn any_position(rng: &mut ChaCha8Rng, text: &str) -> Value {
    match rng.random_range(0..10) {
        0 => {
            json!({ "line": rng.random_range(0..100_000u32), "character": rng.random_range(0..100_000u32) })
        }
        1 => json!({ "line": 0, "character": u32::MAX }),
        _ => {
            let mut at = rng.random_range(0..=text.len());
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            position(text, at)
        }
    }
}

/// Byte offset of a position in `text`, as the server clamps it.
fn offset(text: &str, p: &Value) -> usize {
    let line = p["line"].as_u64().unwrap_or(0) as usize;
    let col = p["character"].as_u64().unwrap_or(0) as usize;
    let mut start = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i == line {
            let l = l.strip_suffix('\n').unwrap_or(l);
            let mut units = 0;
            for (j, ch) in l.char_indices() {
                if units >= col {
                    return start + j;
                }
                units += ch.len_utf16();
            }
            return start + l.len();
        }
        start += l.len();
    }
    text.len()
}

const REQUESTS: &[&str] = &[
    "textDocument/hover",
    "textDocument/definition",
    "textDocument/completion",
    "textDocument/prepareRename",
    "textDocument/documentSymbol",
    "textDocument/formatting",
    "textDocument/codeAction",
    "textDocument/rename",
];

fn random_request(c: &mut Client, rng: &mut ChaCha8Rng, uri: &str, text: &str) {
    let method = REQUESTS[rng.random_range(0..REQUESTS.len())];
    let pos = any_position(rng, text);
    let params = match method {
        "textDocument/documentSymbol" => json!({ "textDocument": { "uri": uri } }),
        "textDocument/formatting" => {
            json!({ "textDocument": { "uri": uri }, "options": { "tabSize": 2, "insertSpaces": true } })
        }
        "textDocument/codeAction" => {
            let end = any_position(rng, text);
            json!({ "textDocument": { "uri": uri }, "range": { "start": pos, "end": end }, "context": { "diagnostics": [] } })
        }
        "textDocument/rename" => {
            json!({ "textDocument": { "uri": uri }, "position": pos, "newName": if rng.random_bool(0.5) { "renamed" } else { "(bad" } })
        }
        _ => json!({ "textDocument": { "uri": uri }, "position": pos }),
    };
    let r = c.request(method, params);
    if let Some(e) = r.get("error") {
        // Refusals are answers; only these codes are expected.
        let code = e["code"].as_i64().unwrap_or(0);
        assert!(code == -32602 || code == -32803, "{method}: {r}");
    }
}

fn bad_message(c: &mut Client, rng: &mut ChaCha8Rng) {
    match rng.random_range(0..7) {
        0 => {
            c.send_raw(b"Content-Length: 9\r\n\r\n{not json");
            let r = c.response(&Value::Null);
            assert_eq!(r["error"]["code"], -32700, "{r}");
        }
        1 => {
            c.send(&json!({ "jsonrpc": "2.0", "id": 999_001, "method": 42 }));
            let r = c.response(&json!(999_001));
            assert_eq!(r["error"]["code"], -32600, "{r}");
        }
        2 => {
            let r = c.request("textDocument/noSuchThing", json!({}));
            assert_eq!(r["error"]["code"], -32601, "{r}");
        }
        3 => {
            let r = c.request("textDocument/hover", json!({ "position": "nowhere" }));
            assert_eq!(r["error"]["code"], -32602, "{r}");
        }
        4 => {
            // Unknown notifications and edits to files never opened are ignored.
            c.notify("$/unknownNotification", json!([1, 2, 3]));
            c.notify("textDocument/didChange", json!({ "textDocument": { "uri": "file:///nowhere.rules", "version": 3 }, "contentChanges": [{ "text": "(" }] }));
        }
        5 => {
            // A header that is no UTF-8.
            c.send_raw(b"Content-Length: \xff\xfe\r\n\r\n");
            let r = c.response(&Value::Null);
            assert_eq!(r["error"]["code"], -32700, "{r}");
        }
        _ => {
            c.send_raw(b"Content-Length: nine\r\n\r\n");
            let r = c.response(&Value::Null);
            assert_eq!(r["error"]["code"], -32700, "{r}");
        }
    }
}

/// Resident memory of a process, in KiB (Linux).
fn rss_kib(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn run(sequences: u64) {
    let files = files();
    assert!(files.len() > 50, "{} files", files.len());
    let texts: Vec<String> = files
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap_or_else(|e| fail(e)))
        .collect();
    let mut c = Client::start();
    let mut rss = Vec::new();
    let (mut edits, mut requests) = (0u64, 0u64);
    for seq in 0..sequences {
        let mut rng = ChaCha8Rng::seed_from_u64(seq);
        let k = rng.random_range(0..files.len());
        let path = absolute(&files[k]);
        let mut text = texts[k].clone();
        let uri = c.open(&path, Some(&text));
        let mut version = 1;
        for _ in 0..rng.random_range(1..12) {
            let start = any_position(&mut rng, &text);
            let end = if rng.random_bool(0.5) {
                start.clone()
            } else {
                any_position(&mut rng, &text)
            };
            let insert = if rng.random_bool(0.7) {
                PIECES[rng.random_range(0..PIECES.len())]
            } else {
                ""
            };
            let (a, b) = (offset(&text, &start), offset(&text, &end));
            let (a, b) = (a.min(b), a.max(b));
            text.replace_range(a..b, insert);
            version += 1;
            edits += 1;
            c.notify(
                "textDocument/didChange",
                json!({ "textDocument": { "uri": uri, "version": version }, "contentChanges": [{ "range": { "start": start, "end": end }, "text": insert }] }),
            );
            match rng.random_range(0..4) {
                0 => {
                    bad_message(&mut c, &mut rng);
                    requests += 1;
                }
                1 | 2 => {
                    random_request(&mut c, &mut rng, &uri, &text);
                    requests += 1;
                }
                _ => {}
            }
        }
        // The server's text is the editor's: the diagnostics of the edited file equal
        // those of its final text opened afresh.
        let edited = c.diagnostics(&uri, version);
        c.close(&uri);
        c.sync();
        let uri = c.open(&path, Some(&text));
        let fresh = c.diagnostics(&uri, 1);
        assert_eq!(
            edited,
            fresh,
            "sequence {seq} on {}: the server's text drifted from the editor's",
            files[k].display()
        );
        c.close(&uri);
        c.sync();
        if seq % 50 == 49
            && let Some(kib) = rss_kib(c.pid())
        {
            rss.push(kib);
        }
    }
    let stderr = c.finish();
    assert!(!stderr.contains("panicked"), "{stderr}");
    eprintln!(
        "{sequences} sequences, {edits} edits, {requests} requests and bad messages; resident KiB every 50: {rss:?}"
    );
    // Memory stays bounded: what the server holds after closing every file does not grow
    // with the number of sequences.
    if let (Some(first), Some(last)) = (rss.get(rss.len() / 4), rss.last()) {
        assert!(*last < 400 * 1024, "resident memory {last} KiB");
        assert!(
            *last < first + 64 * 1024,
            "resident memory grew from {first} to {last} KiB: {rss:?}"
        );
    }
}

#[test]
fn a_thousand_random_edit_sequences_and_bad_messages() {
    run(1_000);
}

#[test]
#[ignore = "10,000 sequences take minutes; run with `cargo test --test lsp -- --ignored`"]
fn ten_thousand_random_edit_sequences_and_bad_messages() {
    run(10_000);
}

#[test]
fn requests_before_initialize_and_after_shutdown_are_refused() {
    let mut c = Client::spawn(Path::new(env!("CARGO_MANIFEST_DIR")));
    let r = c.request("textDocument/hover", json!({}));
    assert_eq!(r["error"]["code"], -32002, "{r}");
    let r = c.request("initialize", json!({ "capabilities": {} }));
    assert!(r["result"]["capabilities"].is_object(), "{r}");
    let r = c.request("initialize", json!({ "capabilities": {} }));
    assert_eq!(r["error"]["code"], -32600, "{r}");
    let r = c.request("shutdown", Value::Null);
    assert_eq!(r["result"], Value::Null, "{r}");
    let r = c.request("textDocument/hover", json!({}));
    assert_eq!(r["error"]["code"], -32600, "{r}");
    c.notify("exit", Value::Null);
    assert!(
        c.wait_success(),
        "the server did not exit cleanly after `exit`"
    );
}
