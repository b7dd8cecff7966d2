//! `capel render --model` draws each learned action's direction as a labelled arrow at
//! every graspable object, rotated into the object's frame; without a model, none.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use std::process::Command;

use crate::support::root;

fn render(extra: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("scene.svg");
    let o = Command::new(env!("CARGO_BIN_EXE_capel"))
        .arg("render")
        .arg(root().join("domains/furniture/box-handle.scenario"))
        .args(extra)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(&out).unwrap()
}

/// How many text elements of the SVG read exactly `label`.
fn labels(svg: &str, label: &str) -> usize {
    svg.split("</text>")
        .filter(|part| part.rsplit('>').next().is_some_and(|t| t.trim() == label))
        .count()
}

#[test]
fn every_learned_direction_is_an_arrow_at_every_graspable_object() {
    let model = root().join("tests/fixtures/rules/box-handle-hand.rules");
    let text = std::fs::read_to_string(&model).unwrap();
    let actions: Vec<&str> = text
        .lines()
        .filter(|l| l.contains(":direction"))
        .filter_map(|l| l.split_whitespace().nth(1))
        .collect();
    assert!(actions.len() >= 3, "{actions:?}");
    let with = render(&["--model", model.to_str().unwrap()]);
    let without = render(&[]);
    // Box-handle has two graspable objects (the handle and the box), two views each.
    for a in &actions {
        assert_eq!(labels(&with, a), 2 * 2, "{a}");
        assert_eq!(labels(&without, a), 0, "{a}");
    }
}
