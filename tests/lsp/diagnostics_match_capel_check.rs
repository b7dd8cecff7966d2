//! The server's diagnostics are `capel check --format json`'s problems, one for one: the
//! same codes, severities, messages, labels, help and spans, on every shipped file and
//! fixture, including the malformed ones of `tests/fixtures/errors/`.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use crate::client::{Client, absolute, fail, position};

/// Every domain, model and scenario file of `domains/` and `tests/fixtures/`.
fn capel_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p
                .extension()
                .is_some_and(|x| x == "capel" || x == "rules" || x == "scenario")
            {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    walk(&root.join("domains"), &mut out);
    walk(&root.join("tests/fixtures"), &mut out);
    out.sort();
    out
}

/// `capel check --format json FILE`'s problems, as the server must publish them: the
/// range from the span, the message with the help on a line of its own.
fn expected(path: &Path, text: &str) -> Vec<Value> {
    let out = Command::new(env!("CARGO_BIN_EXE_capel"))
        .args(["check", "--format", "json"])
        .arg(path)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap_or_else(|e| fail(e));
    let v: Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
    v["problems"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .map(|p| {
            assert_eq!(
                p["file"].as_str(),
                Some(path.to_str().unwrap_or_default()),
                "a problem in another file"
            );
            let start = p["span"]["start"].as_u64().unwrap_or(0) as usize;
            let end = p["span"]["end"].as_u64().unwrap_or(0) as usize;
            let mut message = p["message"].as_str().unwrap_or_default().to_string();
            if let Some(h) = p["help"].as_str() {
                message.push_str("\nhelp: ");
                message.push_str(h);
            }
            serde_json::json!({
                "code": p["code"],
                "severity": if p["severity"] == "error" { 1 } else { 2 },
                "message": message,
                "label": p["label"],
                "help": p["help"],
                "range": { "start": position(text, start), "end": position(text, end) },
            })
        })
        .collect()
}

fn published(d: &[Value]) -> Vec<Value> {
    d.iter()
        .map(|d| {
            serde_json::json!({
                "code": d["code"],
                "severity": d["severity"],
                "message": d["message"],
                "label": d["data"]["label"],
                "help": d["data"]["help"],
                "range": d["range"],
            })
        })
        .collect()
}

#[test]
fn every_fixture_has_the_problems_capel_check_reports() {
    let files = capel_files();
    assert!(files.len() > 60, "only {} files found", files.len());
    let mut c = Client::start();
    let errors = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/errors");
    let mut error_files = 0;
    let mut with_problems = 0;
    let mut differences = Vec::new();
    for f in &files {
        let path = absolute(f);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| fail(e));
        let want = expected(&path, &text);
        let uri = c.open(&path, None);
        let got = published(&c.diagnostics(&uri, 1));
        c.close(&uri);
        if f.parent() == Some(errors.as_path()) {
            error_files += 1;
            with_problems += usize::from(!got.is_empty());
        }
        if got != want {
            differences.push(format!(
                "{}:\n  capel check: {}\n  capel lsp:   {}",
                f.display(),
                serde_json::to_string_pretty(&want).unwrap_or_default(),
                serde_json::to_string_pretty(&got).unwrap_or_default()
            ));
        }
    }
    let stderr = c.finish();
    assert!(
        differences.is_empty(),
        "{} of {} files differ:\n{}",
        differences.len(),
        files.len(),
        differences.join("\n")
    );
    // Every fixture of `tests/fixtures/errors/` has at least one problem.
    assert!(error_files >= 40, "only {error_files} error fixtures");
    assert_eq!(
        with_problems, error_files,
        "error fixtures without a diagnostic"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn an_edit_to_an_open_domain_rechecks_the_files_that_name_it() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| fail(e));
    let domain = dir.path().join("d.capel");
    let model = dir.path().join("m.rules");
    let d_text = "(domain d\n  (:types t)\n  (:predicates (p ?o))\n  (:action a ?x))\n";
    let m_text = "(model m :domain d\n  (action a\n    (rule :action (a ?x) :context (and (p ?x)) :outcomes ((1.0 (and (not (p ?x))))))))\n";
    std::fs::write(&domain, d_text).unwrap_or_else(|e| fail(e));
    std::fs::write(&model, m_text).unwrap_or_else(|e| fail(e));
    let mut c = Client::start_in(dir.path());
    let m = c.open(&model, None);
    assert_eq!(c.diagnostics(&m, 1), Vec::<Value>::new());
    let d = c.open(&domain, None);
    assert_eq!(c.diagnostics(&d, 1), Vec::<Value>::new());
    c.sync();
    // Rename `p` in the domain only (unsaved): the model's `p` is now undeclared.
    let at = d_text.find("(p ?o)").unwrap_or(0) + 1;
    c.notify(
        "textDocument/didChange",
        serde_json::json!({
            "textDocument": { "uri": d, "version": 2 },
            "contentChanges": [{ "range": { "start": position(d_text, at), "end": position(d_text, at + 1) }, "text": "q" }],
        }),
    );
    let after = c.diagnostics(&m, 1);
    let codes: Vec<&str> = after.iter().filter_map(|d| d["code"].as_str()).collect();
    assert_eq!(
        codes,
        ["capel::check::undeclared", "capel::check::undeclared"],
        "{after:?}"
    );
    assert!(
        after[0]["message"]
            .as_str()
            .unwrap_or_default()
            .contains("did you mean `q`?"),
        "{after:?}"
    );
    c.finish();
}
