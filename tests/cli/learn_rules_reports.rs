//! `capel learn-rules` says on standard error what it learned, as `capel learn` does:
//! the rules and actions written, the alpha (chosen or given), the cross-validated
//! held-out log-likelihood when alpha was chosen, and the seconds taken; the numbers are
//! those of the file it wrote.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use std::process::Command;

use crate::support::root;

/// Runs learn-rules on the push fixture with `extra` arguments; returns the report line
/// and the written model.
fn learn_rules(extra: &[&str]) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("push.rules");
    let fixtures = root().join("tests/fixtures/push");
    let o = Command::new(env!("CARGO_BIN_EXE_capel"))
        .arg("learn-rules")
        .arg(fixtures.join("train100.jsonl"))
        .arg("--domain")
        .arg(fixtures.join("push.capel"))
        .args(extra)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    (
        err.trim().to_string(),
        std::fs::read_to_string(&out).unwrap(),
    )
}

/// The value of header key `key` (`:alpha`) in a model file.
fn header(model: &str, key: &str) -> Option<String> {
    model.lines().find_map(|l| {
        let rest = l.trim().strip_prefix(key)?.strip_prefix(' ')?;
        Some(rest.trim().to_string())
    })
}

#[test]
fn the_report_matches_the_written_model() {
    let (line, model) = learn_rules(&[]);
    let rules = model.matches("(rule").count();
    let actions = model.matches("(action ").count();
    let alpha = header(&model, ":alpha").unwrap();
    let ll = header(&model, ":validation-ll").unwrap();
    let folds = header(&model, ":folds").unwrap();
    let expected = format!(
        "learned {rules} rules for {actions} actions (alpha {alpha}, {folds}-fold held-out ll {ll}) in "
    );
    assert!(
        line.starts_with(&expected),
        "`{line}` is not `{expected}...`"
    );
    let seconds = line[expected.len()..].split(' ').next().unwrap();
    assert!(seconds.parse::<f64>().unwrap() >= 0.0, "{line}");
    assert!(line.ends_with("push.rules"), "{line}");
    assert!(rules > 0 && actions == 2, "{model}");
}

#[test]
fn a_given_alpha_reports_no_held_out_likelihood() {
    let (line, model) = learn_rules(&["--alpha", "0.5"]);
    assert_eq!(header(&model, ":alpha").as_deref(), Some("0.5"));
    assert!(header(&model, ":validation-ll").is_none(), "{model}");
    assert!(line.contains("(alpha 0.5) in "), "{line}");
}
