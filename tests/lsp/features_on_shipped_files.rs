//! Every capability on the shipped files: hover, go to definition (into the domain, the
//! scenario, URDF files and model files), the outline, completion, rename across a
//! domain's open files, quick fixes and formatting.

use std::path::Path;

use serde_json::{Value, json};

use crate::client::{Client, absolute, at, fail, find, position, uri};

const DOMAIN: &str = "domains/furniture/domain.capel";
const SCENARIO: &str = "domains/furniture/box-handle.scenario";
const MODEL: &str = "domains/furniture/snapshots/box-handle-k6.rules";

fn text(path: &str) -> String {
    std::fs::read_to_string(absolute(Path::new(path))).unwrap_or_else(|e| fail(e))
}

fn open(c: &mut Client, path: &str) -> (String, String) {
    let t = text(path);
    let u = c.open(&absolute(Path::new(path)), Some(&t));
    (u, t)
}

/// The numbers of the first learned action of a model text, and of its first outcome
/// that records a support, as the file writes them: (direction, experiences), and
/// (probability, support, the outcome's line).
fn first_action_numbers(t: &str) -> ((String, String), (String, String, String)) {
    let line = t
        .lines()
        .find(|l| l.trim_start().starts_with("(action "))
        .unwrap_or_else(|| fail("no action"));
    let between = |s: &str, from: &str, to: &str| -> String {
        let i = s
            .find(from)
            .unwrap_or_else(|| fail(format!("no `{from}` in {s}")))
            + from.len();
        s[i..]
            .split(to)
            .next()
            .unwrap_or_default()
            .trim()
            .to_string()
    };
    let direction = between(line, ":direction (", ")");
    let experiences = between(line, ":experiences ", " ");
    let outcome = t
        .lines()
        .find(|l| l.contains(":support "))
        .unwrap_or_else(|| fail("no support"));
    let probability = outcome
        .trim_start()
        .trim_start_matches(":outcomes")
        .trim_start()
        .trim_start_matches('(')
        .to_string();
    let probability = probability
        .split_whitespace()
        .next()
        .unwrap_or_default()
        .to_string();
    let support = between(outcome, ":support ", ")");
    (
        (direction, experiences),
        (probability, support, outcome.to_string()),
    )
}

fn hover_text(c: &mut Client, u: &str, pos: Value) -> String {
    let r = c.call("textDocument/hover", at(u, pos));
    r["contents"]["value"]
        .as_str()
        .unwrap_or_else(|| fail(format!("no hover: {r}")))
        .to_string()
}

#[test]
fn hover_shows_declarations_urdf_limits_and_learned_numbers() {
    let mut c = Client::start();
    let (s, st) = open(&mut c, SCENARIO);
    let (m, mt) = open(&mut c, MODEL);

    // A predicate: its declaration and its comment.
    let h = hover_text(&mut c, &s, find(&st, "(blocked o2)", 0, 2));
    assert!(
        h.contains("(blocked ?o)") && h.contains("the object is blocked by a box"),
        "{h}"
    );
    // A type.
    let h = hover_text(&mut c, &s, find(&st, "o3 handle", 0, 4));
    assert!(h.contains("type of domain `furniture`"), "{h}");
    // An object: its type, model, link and joint with the URDF's limits.
    let h = hover_text(&mut c, &s, find(&st, ":object o3", 0, 9));
    assert!(
        h.contains("type `handle`, model `cabinet`, link `handle`"),
        "{h}"
    );
    assert!(
        h.contains("joint `handle_joint` (revolute, limits [-0.8, 0]"),
        "{h}"
    );
    // A URDF joint name.
    let h = hover_text(&mut c, &s, find(&st, ":joint door_hinge", 0, 8));
    assert!(
        h.contains("limits [0, 1.6]") && h.contains("cabinet_handle.urdf"),
        "{h}"
    );
    // A learned action: its direction and experience count, as the file writes them.
    let ((direction, experiences), (probability, support, outcome_line)) =
        first_action_numbers(&mt);
    let h = hover_text(&mut c, &m, find(&mt, "(action c1", 0, 8));
    assert!(
        h.contains(&format!("direction ({direction})"))
            && h.contains(&format!("{experiences} experiences")),
        "{h}"
    );
    // An outcome: its probability and support.
    let outcome_at =
        mt.find(&outcome_line).unwrap_or(0) + outcome_line.find(&probability).unwrap_or(0) + 1;
    let h = hover_text(&mut c, &m, position(&mt, outcome_at));
    let plural = if support == "1" { "" } else { "s" };
    assert!(h.contains(&format!("probability {probability}")), "{h}");
    assert!(
        h.contains(&format!(
            "support: {support} experience{plural} of the action's {experiences}"
        )),
        "{h}"
    );
    assert!(h.starts_with("outcome `"), "{h}");
    // Nothing under the cursor: no hover.
    let r = c.call(
        "textDocument/hover",
        at(&s, json!({ "line": 0, "character": 3 })),
    );
    assert_eq!(r, Value::Null);
    c.finish();
}

fn definition(c: &mut Client, u: &str, pos: Value) -> (String, Value) {
    let r = c.call("textDocument/definition", at(u, pos));
    (
        r["uri"]
            .as_str()
            .unwrap_or_else(|| fail(format!("no definition: {r}")))
            .to_string(),
        r["range"]["start"].clone(),
    )
}

#[test]
fn definitions_reach_the_domain_the_scenario_urdf_and_model_files() {
    let mut c = Client::start();
    let (s, st) = open(&mut c, SCENARIO);
    let (m, mt) = open(&mut c, MODEL);
    let dt = text(DOMAIN);
    let d = uri(&absolute(Path::new(DOMAIN)));

    // A predicate goes to the domain (not open: read from disk).
    assert_eq!(
        definition(&mut c, &s, find(&st, "(jointOpen o2)", 0, 3)),
        (d.clone(), find(&dt, "jointOpen ?o", 0, 0))
    );
    assert_eq!(
        definition(&mut c, &m, find(&mt, "(jointClosed ?x)", 0, 1)),
        (d.clone(), find(&dt, "jointClosed ?o", 0, 0))
    );
    // A type.
    assert_eq!(
        definition(&mut c, &s, find(&st, "o4 box", 0, 3)),
        (d.clone(), find(&dt, "box)", 0, 0))
    );
    // An object goes to its line.
    assert_eq!(
        definition(&mut c, &s, find(&st, ":object o4", 0, 9)),
        (s.clone(), find(&st, "(o4 box", 0, 1))
    );
    // A config and a task.
    assert_eq!(
        definition(&mut c, &s, find(&st, ":from locked-blocked", 0, 7)),
        (s.clone(), find(&st, "config locked-blocked", 0, 7))
    );
    assert_eq!(
        definition(&mut c, &s, find(&st, ":task open-door", 0, 7)),
        (s.clone(), find(&st, "task open-door", 0, 5))
    );
    // URDF link and joint names go to their lines in the URDF file.
    let urdf = "urdf/cabinet_handle.urdf";
    let ut = text(urdf);
    let u = uri(&absolute(Path::new(urdf))
        .canonicalize()
        .unwrap_or_else(|e| fail(e)));
    let (got, pos) = definition(&mut c, &s, find(&st, ":joint handle_joint", 0, 8));
    assert_eq!(
        std::fs::canonicalize(crate::client::absolute(Path::new(
            got.trim_start_matches("file://")
        )))
        .ok(),
        Path::new(u.trim_start_matches("file://"))
            .canonicalize()
            .ok()
    );
    assert_eq!(pos, find(&ut, "handle_joint\" type", 0, 0));
    let (_, pos) = definition(&mut c, &s, find(&st, ":link door", 0, 7));
    assert_eq!(pos, find(&ut, "door\">", 0, 0));
    // A model path goes to the model file.
    let (got, pos) = definition(
        &mut c,
        &s,
        find(&st, "\"snapshots/box-handle-k6.rules\"", 0, 3),
    );
    assert!(
        got.ends_with("domains/furniture/snapshots/box-handle-k6.rules"),
        "{got}"
    );
    assert_eq!(pos, json!({ "line": 0, "character": 0 }));
    // The domain name goes to the domain.
    assert_eq!(
        definition(&mut c, &m, find(&mt, ":domain furniture", 0, 9)).0,
        d
    );
    c.finish();
}

#[test]
fn the_outline_of_a_domain_a_scenario_and_a_model() {
    let mut c = Client::start();
    let names = |v: &Value| -> Vec<String> {
        v.as_array()
            .unwrap_or(&Vec::new())
            .iter()
            .map(|s| s["name"].as_str().unwrap_or_default().to_string())
            .collect()
    };
    let (d, _) = open(&mut c, DOMAIN);
    let r = c.call(
        "textDocument/documentSymbol",
        json!({ "textDocument": { "uri": d } }),
    );
    assert_eq!(names(&r), ["furniture"]);
    assert_eq!(
        names(&r[0]["children"]),
        [
            "frame",
            "plane",
            "handle",
            "knob",
            "latch1",
            "latch2",
            "box",
            "blocked",
            "blocking",
            "joint",
            "jointOpen",
            "jointClosed",
            "partOf",
            "push"
        ]
    );
    let (s, _) = open(&mut c, SCENARIO);
    let r = c.call(
        "textDocument/documentSymbol",
        json!({ "textDocument": { "uri": s } }),
    );
    let children = names(&r[0]["children"]);
    assert_eq!(&children[..6], ["cabinet", "crate", "o1", "o2", "o3", "o4"]);
    assert!(
        children.contains(&"open-unlocked".to_string())
            && children.contains(&"close-and-lock".to_string())
            && children.contains(&"capel-k6".to_string()),
        "{children:?}"
    );
    let (m, _) = open(&mut c, MODEL);
    let r = c.call(
        "textDocument/documentSymbol",
        json!({ "textDocument": { "uri": m } }),
    );
    assert_eq!(r[0]["name"], "box-handle-k6");
    let actions = names(&r[0]["children"]);
    assert_eq!(actions.len(), 6, "{actions:?}");
    let ((_, experiences), _) = first_action_numbers(&text(MODEL));
    assert_eq!(
        r[0]["children"][0]["detail"],
        format!("{experiences} experiences")
    );
    let rules = names(&r[0]["children"][0]["children"]);
    assert_eq!(
        rules.last().map(String::as_str),
        Some("default"),
        "{rules:?}"
    );
    c.finish();
}

fn labels(c: &mut Client, u: &str, pos: Value) -> Vec<String> {
    let r = c.call("textDocument/completion", at(u, pos));
    let items = r
        .as_array()
        .cloned()
        .or_else(|| r["items"].as_array().cloned())
        .unwrap_or_default();
    items
        .iter()
        .map(|i| i["label"].as_str().unwrap_or_default().to_string())
        .collect()
}

#[test]
fn completion_offers_keywords_symbols_objects_configs_and_tasks() {
    let mut c = Client::start();
    let base = text(SCENARIO);
    let edit = |needle: &str, insert: &str| -> (String, usize) {
        let i = base
            .find(needle)
            .unwrap_or_else(|| fail(needle.to_string()))
            + needle.len();
        (
            format!("{}{insert}{}", &base[..i], &base[i..]),
            i + insert.len(),
        )
    };
    let path = absolute(Path::new(SCENARIO));
    let cases: Vec<(&str, &str, Vec<&str>, Vec<&str>)> = vec![
        // Property keywords of an object.
        (
            "(o1 frame :model cabinet :link frame",
            " :gr",
            vec![":graspable"],
            vec![":from"],
        ),
        (
            "(o1 frame :model cabinet :link frame",
            " :",
            vec![":joint", ":open-above", ":binding"],
            vec![":trials"],
        ),
        // Properties of a task.
        (
            "(task open-door :from locked-blocked",
            " :m",
            vec![":max-actions"],
            vec![":model"],
        ),
        // Predicate and type names in a goal.
        (
            ":goal (and (jointOpen o2)",
            " (jo",
            vec!["joint", "jointOpen", "jointClosed"],
            vec!["and"],
        ),
        (
            ":goal (and (jointOpen o2)",
            " (",
            vec!["blocked", "handle", "not"],
            vec![],
        ),
        // Objects as arguments.
        (
            ":goal (and (jointOpen o2)",
            " (blocked o",
            vec!["o1", "o2", "o3", "o4"],
            vec![],
        ),
        // Config names after `:from`, task names after `:task`.
        (
            "(effect unlock-handle",
            " :from l",
            vec!["locked", "locked-blocked"],
            vec!["open", "unlocked"],
        ),
        (
            "(plan hand-model-opens-the-door",
            " :task ",
            vec!["open-door", "close-and-lock"],
            vec![],
        ),
        // URDF joints of the object's model.
        (
            "(o1 frame :model cabinet :link frame",
            " :joint ",
            vec!["door_hinge", "handle_joint"],
            vec![],
        ),
        // Item keywords of a section.
        ("(:tasks", " (", vec!["task"], vec!["config"]),
        (
            "(:expect",
            " (",
            vec!["effect", "never", "plan", "snapshot"],
            vec![],
        ),
    ];
    for (i, (needle, insert, want, not)) in cases.into_iter().enumerate() {
        let (t, cursor) = edit(needle, insert);
        let u = c.open(&path, Some(&t));
        let got = labels(&mut c, &u, position(&t, cursor));
        for w in &want {
            assert!(
                got.iter().any(|g| g == w),
                "case {i} `{insert}`: `{w}` not in {got:?}"
            );
        }
        for n in &not {
            assert!(
                !got.iter().any(|g| g == n),
                "case {i} `{insert}`: `{n}` in {got:?}"
            );
        }
        c.close(&u);
    }
    // In a model: the rule's keywords and the learned actions.
    let mt = text(MODEL);
    let i = mt.find("(rule\n").unwrap_or(0) + 5;
    let t = format!("{} :o{}", &mt[..i], &mt[i..]);
    let u = c.open(&absolute(Path::new(MODEL)), Some(&t));
    assert_eq!(labels(&mut c, &u, position(&t, i + 3)), [":outcomes"]);
    c.finish();
}

#[test]
fn rename_reaches_every_open_file_of_the_domain() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| fail(e));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // A copy of the domain, a scenario and a model, so that the edit can be applied.
    let d_path = dir.path().join("domain.capel");
    let s_path = dir.path().join("box-handle.scenario");
    let m_path = dir.path().join("box-handle.rules");
    std::fs::copy(root.join(DOMAIN), &d_path).unwrap_or_else(|e| fail(e));
    let st = text(SCENARIO).replace("../../urdf/", &format!("{}/urdf/", root.display()));
    std::fs::write(&s_path, &st).unwrap_or_else(|e| fail(e));
    std::fs::copy(root.join(MODEL), &m_path).unwrap_or_else(|e| fail(e));
    let mut c = Client::start_in(dir.path());
    let s = c.open(&s_path, None);
    let m = c.open(&m_path, None);
    let d = uri(&d_path);
    let r = c.call(
        "textDocument/prepareRename",
        at(&s, find(&st, "(jointOpen o2)", 0, 3)),
    );
    assert_eq!(r["start"], find(&st, "jointOpen o2", 0, 0));
    let r = c.call("textDocument/rename", json!({ "textDocument": { "uri": s }, "position": find(&st, "(jointOpen o2)", 0, 3), "newName": "isOpen" }));
    let changes = r["documentChanges"].as_array().cloned().unwrap_or_default();
    let files: Vec<&str> = changes
        .iter()
        .filter_map(|c| c["textDocument"]["uri"].as_str())
        .collect();
    // The open scenario and model, and the domain on disk (not open).
    assert_eq!(files, [m.as_str(), s.as_str(), d.as_str()], "{r}");
    for ch in &changes {
        let path = ch["textDocument"]["uri"]
            .as_str()
            .unwrap_or_default()
            .trim_start_matches("file://")
            .to_string();
        let mut t = std::fs::read_to_string(&path).unwrap_or_else(|e| fail(e));
        // Comments are prose: they keep the old name.
        let in_code = |t: &str| {
            t.lines()
                .map(|l| {
                    l.split(';')
                        .next()
                        .unwrap_or("")
                        .matches("jointOpen")
                        .count()
                })
                .sum::<usize>()
        };
        let edits = ch["edits"].as_array().cloned().unwrap_or_default();
        assert_eq!(
            edits.len(),
            in_code(&t),
            "{path}: every `jointOpen` and only those"
        );
        t = apply(&t, &edits);
        assert_eq!(in_code(&t), 0, "{path}");
        std::fs::write(&path, t).unwrap_or_else(|e| fail(e));
    }
    // The renamed files still check (the scenario now lacks the simulator's
    // `jointOpen`: that is what the checker must say, and only that).
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_capel"))
        .args(["check", "--format", "json"])
        .arg(&m_path)
        .current_dir(dir.path())
        .output()
        .unwrap_or_else(|e| fail(e));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap_or_default();
    assert_eq!(v["ok"], true, "{v}");
    // Not a name: refused.
    let r = c.request("textDocument/rename", json!({ "textDocument": { "uri": s }, "position": find(&st, "(jointOpen o2)", 0, 3), "newName": "1bad name" }));
    assert_eq!(r["error"]["code"], -32602, "{r}");
    // An object: within its scenario.
    let r = c.call("textDocument/rename", json!({ "textDocument": { "uri": s }, "position": find(&st, "(o4 box", 0, 1), "newName": "crate1" }));
    let edits = r["documentChanges"][0]["edits"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert_eq!(
        edits.len(),
        st.matches(" o4").count() + st.matches("(o4").count(),
        "{r}"
    );
    c.finish();
}

/// Applies LSP text edits (non-overlapping) to `text`.
pub fn apply(text: &str, edits: &[Value]) -> String {
    let offset = |p: &Value| -> usize {
        let line = p["line"].as_u64().unwrap_or(0) as usize;
        let col = p["character"].as_u64().unwrap_or(0) as usize;
        let start: usize = text.split_inclusive('\n').take(line).map(str::len).sum();
        let l = text[start..].split('\n').next().unwrap_or("");
        let mut units = 0;
        for (i, ch) in l.char_indices() {
            if units >= col {
                return start + i;
            }
            units += ch.len_utf16();
        }
        start + l.len()
    };
    let mut spans: Vec<(usize, usize, String)> = edits
        .iter()
        .map(|e| {
            (
                offset(&e["range"]["start"]),
                offset(&e["range"]["end"]),
                e["newText"].as_str().unwrap_or_default().to_string(),
            )
        })
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse(s.0));
    let mut out = text.to_string();
    for (a, b, t) in spans {
        out.replace_range(a..b, &t);
    }
    out
}

fn fixes(c: &mut Client, u: &str, t: &str, needle: &str) -> Vec<Value> {
    let pos = find(t, needle, 0, 0);
    let r = c.call(
        "textDocument/codeAction",
        json!({
            "textDocument": { "uri": u },
            "range": { "start": pos, "end": pos },
            "context": { "diagnostics": [] },
        }),
    );
    r.as_array().cloned().unwrap_or_default()
}

#[test]
fn quick_fixes_correct_misspelled_names_and_keywords_and_close_parentheses() {
    let mut c = Client::start();
    let path = absolute(Path::new(SCENARIO));
    let base = text(SCENARIO);
    let cases = [
        // A misspelled predicate, object, config, type, URDF joint, property and section.
        (
            "(and (jointOpen o2)) :max",
            "(and (jointOpn o2)) :max",
            "jointOpn",
            "jointOpen",
        ),
        (
            ":object o4 :direction (0.0 1.0",
            ":object o44 :direction (0.0 1.0",
            "o44",
            "o4",
        ),
        (
            ":from locked-blocked :goal",
            ":from lockd-blocked :goal",
            "lockd-blocked",
            "locked-blocked",
        ),
        ("(o4 box :model", "(o4 bx :model", "bx", "box"),
        (
            ":joint door_hinge",
            ":joint door_hing",
            "door_hing",
            "door_hinge",
        ),
        (
            "handle_joint :closed-above",
            "handle_joint :closed-abov",
            ":closed-abov",
            ":closed-above",
        ),
        ("(:configs", "(:config", ":config", ":configs"),
    ];
    for (from, to, at_text, want) in cases {
        let t = base.replacen(from, to, 1);
        assert_ne!(t, base, "{from}");
        let u = c.open(&path, Some(&t));
        let actions = fixes(&mut c, &u, &t, at_text);
        let titles: Vec<&str> = actions.iter().filter_map(|a| a["title"].as_str()).collect();
        assert_eq!(
            titles,
            [format!("Replace `{at_text}` with `{want}`")],
            "{to}: {actions:?}"
        );
        let edits = actions[0]["edit"]["documentChanges"][0]["edits"]
            .as_array()
            .cloned()
            .unwrap_or_default();
        assert_eq!(apply(&t, &edits), base, "{to}");
        c.close(&u);
        c.sync();
    }
    // A missing `)`: the fix closes the form where its last token ends.
    let model = text(MODEL);
    // A rule's context that ends its line, without its last `)`.
    let line = model
        .lines()
        .find(|l| l.trim_start().starts_with(":context (and (") && l.ends_with("))"))
        .unwrap_or_else(|| fail("no context line"));
    let t = model.replacen(
        &format!("{line}\n"),
        &format!("{}\n", &line[..line.len() - 1]),
        1,
    );
    assert_ne!(t, model);
    let u = c.open(&absolute(Path::new(MODEL)), Some(&t));
    let diags = c.diagnostics(&u, 1);
    assert_eq!(diags[0]["code"], "capel::syntax::unclosed", "{diags:?}");
    let actions = fixes(
        &mut c,
        &u,
        &t,
        &line.trim_start()[":context ".len()..line.trim_start().len() - 1],
    );
    let titles: Vec<&str> = actions.iter().filter_map(|a| a["title"].as_str()).collect();
    assert_eq!(titles, ["Insert the missing `)`"], "{actions:?}");
    let edits = actions[0]["edit"]["documentChanges"][0]["edits"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert_eq!(apply(&t, &edits), model);
    // No problem there: no fix.
    let u = c.open(&path, Some(&base));
    assert!(fixes(&mut c, &u, &base, "(o3 handle").is_empty());
    c.finish();
}

#[test]
fn formatting_prints_the_canonical_form_and_refuses_a_syntax_error() {
    let mut c = Client::start();
    let path = absolute(Path::new(DOMAIN));
    let canonical = text(DOMAIN);
    let messy = canonical
        .replace("(:types frame", "(:types    frame")
        .replace("\n    (joint ?o)", "  (joint   ?o)");
    assert_ne!(messy, canonical);
    let u = c.open(&path, Some(&messy));
    let edits = c.call(
        "textDocument/formatting",
        json!({ "textDocument": { "uri": u }, "options": { "tabSize": 2, "insertSpaces": true } }),
    );
    let edits = edits.as_array().cloned().unwrap_or_default();
    assert_eq!(apply(&messy, &edits), canonical);
    c.close(&u);
    // Already canonical: no edit.
    let u = c.open(&path, Some(&canonical));
    let edits = c.call(
        "textDocument/formatting",
        json!({ "textDocument": { "uri": u }, "options": { "tabSize": 2, "insertSpaces": true } }),
    );
    assert_eq!(edits, json!([]));
    c.close(&u);
    // A syntax error: refused with a message, no edit.
    let broken = canonical.replace("(jointOpen ?o)", "(jointOpen ?o");
    let u = c.open(&path, Some(&broken));
    let r = c.request(
        "textDocument/formatting",
        json!({ "textDocument": { "uri": u }, "options": { "tabSize": 2, "insertSpaces": true } }),
    );
    assert_eq!(r["error"]["code"], -32803, "{r}");
    let msg = r["error"]["message"].as_str().unwrap_or_default();
    assert!(
        msg.starts_with("cannot format a file with 1 syntax error: line "),
        "{msg}"
    );
    c.finish();
}

#[test]
fn every_quick_fix_offered_on_the_error_fixtures_removes_its_problem() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/errors");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| fail(e))
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    let mut c = Client::start();
    let mut fixed = Vec::new();
    for path in &files {
        let t = std::fs::read_to_string(path).unwrap_or_else(|e| fail(e));
        let u = c.open(path, Some(&t));
        let before = c.diagnostics(&u, 1);
        let r = c.call(
            "textDocument/codeAction",
            json!({
                "textDocument": { "uri": u },
                "range": { "start": position(&t, 0), "end": position(&t, t.len()) },
                "context": { "diagnostics": [] },
            }),
        );
        let actions = r.as_array().cloned().unwrap_or_default();
        // One fix per problem that carries one, no more.
        let with_fix = before
            .iter()
            .filter(|d| !d["data"]["fix"].is_null())
            .count();
        assert_eq!(actions.len(), with_fix, "{}: {actions:?}", path.display());
        for (i, a) in actions.iter().enumerate() {
            let target = &a["diagnostics"][0];
            let edits = a["edit"]["documentChanges"][0]["edits"]
                .as_array()
                .cloned()
                .unwrap_or_default();
            let after_text = apply(&t, &edits);
            let version = 2 + i as i64;
            c.notify(
                "textDocument/didChange",
                json!({
                    "textDocument": { "uri": u, "version": version },
                    "contentChanges": [{ "text": after_text }],
                }),
            );
            let after = c.diagnostics(&u, version);
            assert!(
                !after
                    .iter()
                    .any(|d| d["code"] == target["code"] && d["message"] == target["message"]),
                "{}: `{}` did not remove {target}: {after:?}",
                path.display(),
                a["title"]
            );
            fixed.push(format!(
                "{}: {}",
                path.file_name()
                    .and_then(|n| n.to_str())
                    .unwrap_or_default(),
                a["title"]
            ));
        }
        c.close(&u);
        c.sync();
    }
    c.finish();
    // The fixtures' misspellings and missing parentheses all have their fix.
    for want in [
        "undeclared-predicate.rules: \"Replace `jointOpn` with `jointOpen`\"",
        "syntax-unclosed.rules: \"Insert the missing `)`\"",
        "expectation-out-of-range.scenario: \"Replace `shutt` with `shut`\"",
    ] {
        assert!(
            fixed.iter().any(|f| f == want),
            "{want} not among {fixed:#?}"
        );
    }
}
