//! `capel lsp` driven as an editor drives it: the time from an edit (`didChange`) to the
//! diagnostics of the edited text (`publishDiagnostics` of that version), over the
//! binary's standard input and output, for a 1,000-line scenario and a 10,000-line
//! learned model generated here.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "bench code: a failure should stop the run"
)]

use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use serde_json::{Value, json};

/// A scenario of 1,000 lines: 200 cabinets, each a model line, three objects and a lock.
fn scenario(urdf: &Path) -> String {
    let mut s = String::from("(scenario many-cabinets\n  :domain furniture\n  (:models\n");
    for i in 0..200 {
        s.push_str(&format!(
            "    (cabinet{i} \"{}\" :at ({}.0 0.0 0.0) :yaw-deg 0.0)\n",
            urdf.display(),
            i * 2
        ));
    }
    s.push_str("  )\n  (:objects\n");
    for i in 0..200 {
        let o = 3 * i;
        s.push_str(&format!("    (o{o} frame :model cabinet{i} :link frame)\n"));
        s.push_str(&format!(
            "    (o{} plane :model cabinet{i} :link door :joint door_hinge :closed-below 0.05 :open-above 0.3)\n",
            o + 1
        ));
        s.push_str(&format!(
            "    (o{} handle :model cabinet{i} :link handle :joint handle_joint :closed-above -0.1 :open-below -0.4 :graspable)\n",
            o + 2
        ));
    }
    s.push_str("  )\n  (:locks\n");
    for i in 0..200 {
        let o = 3 * i;
        s.push_str(&format!(
            "    (lock o{} :while (and (jointClosed o{}) (jointClosed o{})))\n",
            o + 1,
            o + 1,
            o + 2
        ));
    }
    s.push_str("  )\n  (:configs (config closed :joints ((o1 0.0) (o2 0.0)))))\n");
    s
}

/// A learned model of 10,000 lines: 40 actions of 50 rules of five lines each.
fn model() -> String {
    let preds = ["jointOpen", "jointClosed", "blocked", "blocking", "joint"];
    let types = ["handle", "knob", "box", "latch1", "latch2", "plane"];
    let mut s = String::from(
        "(model generated :domain furniture :coverage changes :strategy capel-simul :k 40 :seed 1\n",
    );
    for a in 1..=40 {
        s.push_str(&format!(
            "  (action c{a} :template push :direction (0.0 0.6 0.8) :experiences 500\n"
        ));
        for r in 0..50 {
            let p = preds[r % preds.len()];
            let t = types[(r / 5) % types.len()];
            s.push_str(&format!(
                "    (rule\n      :action (c{a} ?x)\n      :context (and ({t} ?x) (not ({p} ?x)))\n      :outcomes ((0.7 (and ({p} ?x)) :support 7)\n                 (0.3 noise :support 3)))\n"
            ));
        }
        s.push_str("  (default :outcomes ((0.95 (and)) (0.05 noise))))\n");
    }
    // The file's last `)` closes the model.
    s.pop();
    s.push_str(")\n");
    s
}

struct Server {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Server {
    fn start(dir: &Path) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_capel"))
            .arg("lsp")
            .current_dir(dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("capel lsp starts");
        let stdin = child.stdin.take().unwrap();
        let stdout = BufReader::new(child.stdout.take().unwrap());
        let mut s = Server {
            child,
            stdin,
            stdout,
        };
        s.send(&json!({ "jsonrpc": "2.0", "id": 1, "method": "initialize", "params": { "capabilities": {} } }));
        while s.recv().get("id").is_none() {}
        s.send(&json!({ "jsonrpc": "2.0", "method": "initialized", "params": {} }));
        s
    }

    fn send(&mut self, v: &Value) {
        let body = v.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        self.stdin.flush().unwrap();
    }

    fn recv(&mut self) -> Value {
        let mut len = 0;
        loop {
            let mut line = String::new();
            assert!(
                self.stdout.read_line(&mut line).unwrap() > 0,
                "the server closed its output"
            );
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(v) = line.strip_prefix("Content-Length: ") {
                len = v.parse().unwrap();
            }
        }
        let mut body = vec![0; len];
        self.stdout.read_exact(&mut body).unwrap();
        serde_json::from_slice(&body).unwrap()
    }

    /// Waits for the diagnostics of `version`; returns how many there are.
    fn diagnostics(&mut self, version: i64) -> usize {
        loop {
            let v = self.recv();
            if v["method"] == "textDocument/publishDiagnostics" && v["params"]["version"] == version
            {
                return v["params"]["diagnostics"].as_array().map_or(0, Vec::len);
            }
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The CPU time (user + system) a process has used, from `/proc/PID/stat` (Linux).
fn cpu_time(pid: u32) -> Option<Duration> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The fields after the command name, which is in parentheses.
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
    // Linux reports in USER_HZ, 100 a second on every architecture it runs on.
    Some(Duration::from_millis(ticks * 10))
}

/// Times edit -> diagnostics on `file`: each iteration inserts a space in the middle of
/// the file or takes it out again. Then prints the server's own CPU time per edit over
/// 200 more edits, which the machine's load sways less than the wall time.
fn edit_to_diagnostics(c: &mut Criterion, name: &str, dir: &Path, file: &Path, text: &str) {
    let mut server = Server::start(dir);
    let uri = format!("file://{}", file.display());
    server.send(
        &json!({ "jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
        "textDocument": { "uri": uri, "languageId": "capel", "version": 1, "text": text } } }),
    );
    let problems = server.diagnostics(1);
    assert_eq!(
        problems, 0,
        "{name}: the generated file has {problems} problems"
    );
    let line = text.lines().count() / 2;
    let mut version = 1;
    c.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                version += 1;
                let change = if version % 2 == 0 {
                    json!({ "range": { "start": { "line": line, "character": 0 }, "end": { "line": line, "character": 0 } }, "text": " " })
                } else {
                    json!({ "range": { "start": { "line": line, "character": 0 }, "end": { "line": line, "character": 1 } }, "text": "" })
                };
                let start = Instant::now();
                server.send(&json!({ "jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
                    "textDocument": { "uri": uri, "version": version }, "contentChanges": [change] } }));
                let problems = server.diagnostics(version);
                total += start.elapsed();
                assert_eq!(problems, 0);
            }
            total
        })
    });
    let pid = server.child.id();
    if let Some(before) = cpu_time(pid) {
        let n = 200;
        for _ in 0..n {
            version += 1;
            let change = if version % 2 == 0 {
                json!({ "range": { "start": { "line": line, "character": 0 }, "end": { "line": line, "character": 0 } }, "text": " " })
            } else {
                json!({ "range": { "start": { "line": line, "character": 0 }, "end": { "line": line, "character": 1 } }, "text": "" })
            };
            server.send(
                &json!({ "jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
                "textDocument": { "uri": uri, "version": version }, "contentChanges": [change] } }),
            );
            server.diagnostics(version);
        }
        if let Some(after) = cpu_time(pid) {
            eprintln!(
                "{name}: the server's CPU time per edit: {:.1} ms",
                (after - before).as_secs_f64() * 1e3 / f64::from(n)
            );
        }
    }
}

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        root.join("domains/furniture/domain.capel"),
        dir.path().join("domain.capel"),
    )
    .unwrap();
    let scenario_path = dir.path().join("many-cabinets.scenario");
    let text = scenario(&root.join("urdf/cabinet_handle.urdf"));
    assert!(
        text.lines().count() >= 1_000,
        "{} lines",
        text.lines().count()
    );
    std::fs::write(&scenario_path, &text).unwrap();
    edit_to_diagnostics(
        c,
        "lsp/edit-to-diagnostics/scenario-1000-lines",
        dir.path(),
        &scenario_path,
        &text,
    );
    let model_path = dir.path().join("generated.rules");
    let text = model();
    assert!(
        text.lines().count() >= 10_000,
        "{} lines",
        text.lines().count()
    );
    std::fs::write(&model_path, &text).unwrap();
    edit_to_diagnostics(
        c,
        "lsp/edit-to-diagnostics/model-10000-lines",
        dir.path(),
        &model_path,
        &text,
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(10));
    targets = bench
}
criterion_main!(benches);
