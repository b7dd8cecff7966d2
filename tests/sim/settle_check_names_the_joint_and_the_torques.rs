//! `capel check --settle` (the library's `sim::check_settled`): a configuration that does
//! not hold through settling is a diagnostic on its joint value, with the value set and
//! reached and the hinge friction against the lid's gravity torque.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::sim::check_settled;

#[test]
fn a_lid_that_falls_shut_is_reported_with_its_friction_and_gravity_torque() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("tests/fixtures/expect/config-does-not-hold.scenario");
    let text = std::fs::read_to_string(&path).unwrap();
    let diags = check_settled(&path, None).unwrap();
    assert_eq!(diags.problems.len(), 1, "{}", diags.render_plain());
    let p = &diags.problems[0];
    assert_eq!(p.code, "capel::check::settle");
    assert_eq!(&text[p.span.start..p.span.end], "1.0");
    assert!(p.message.contains("`lid-open`"), "{}", p.message);
    assert!(
        p.label.starts_with("set 1.0000, reached -0.0006"),
        "{}",
        p.label
    );
    let help = p.help.as_deref().unwrap();
    assert!(help.contains("friction 0.05 N·m"), "{help}");
    assert!(help.contains("m·g·r = 1.962 N·m"), "{help}");
    assert!(p.path().is_some());
}

#[test]
fn the_shipped_scenarios_hold_every_configuration() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for s in ["box-handle", "latches", "drawer"] {
        let path = root.join(format!("domains/furniture/{s}.scenario"));
        let diags = check_settled(&path, None).unwrap();
        assert!(diags.is_empty(), "{s}: {}", diags.render_plain());
    }
}
