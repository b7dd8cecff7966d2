//! The README's first command, `capel demo`, runs the main job on the embedded box-handle
//! scenario: it checks the embedded files, collects, learns, plans and executes both tasks,
//! and exits 0 whether or not the learned model reaches their goals (it reports which).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::process::Command;

#[test]
fn the_demo_runs_end_to_end_and_reports_both_tasks() {
    let out = Command::new(env!("CARGO_BIN_EXE_capel"))
        .arg("demo")
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(out.status.success(), "{text}\n{err}");
    assert!(text.contains("task open-door"), "{text}");
    assert!(text.contains("task close-and-lock"), "{text}");
    assert!(text.contains("demo finished"), "{text}");
    // Each task reports its outcome, and the tally says how many goals were reached.
    let outcomes = text.matches("  reached after ").count() + text.matches("  not reached").count();
    assert_eq!(outcomes, 2, "{text}");
    assert!(text.contains(" of 2 goals reached"), "{text}");
}
