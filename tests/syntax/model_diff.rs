//! `capel diff`: a model against itself is empty; against a hand-edited copy it reports
//! exactly the edit; actions are matched by centroid, not by name.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use capel::diff::{Change, Tolerance, diff_models};
use capel::syntax::{parse_model, print_model};

const HAND: &str = include_str!("../fixtures/rules/box-handle-hand.rules");

fn model(text: &str) -> capel::syntax::ast::Model {
    parse_model(text, "test.rules").unwrap()
}

#[test]
fn a_model_against_itself_is_empty() {
    let m = model(HAND);
    assert!(diff_models(&m, &m, Tolerance::default()).is_empty());
    // Also after a trip through the printer.
    let again = model(&print_model(&m));
    assert!(diff_models(&m, &again, Tolerance::default()).is_empty());
}

#[test]
fn a_hand_edit_is_reported_exactly() {
    let edited = HAND
        .replace("(0.7 (and (not (blocked ?y)) (not (blocking ?x))))\n                 (0.3 (and)))))\n  (action c6", "(0.6 (and (not (blocked ?y)) (not (blocking ?x))))\n                 (0.4 (and)))))\n  (action c6");
    assert_ne!(edited, HAND, "the edit applies");
    let d = diff_models(&model(HAND), &model(&edited), Tolerance::default());
    let got: Vec<(Change, &str, &str)> = d
        .entries
        .iter()
        .map(|e| (e.kind, e.scope.as_str(), e.what.as_str()))
        .collect();
    let scope = "action c5 / rule (c5 ?x) :deictic ((?y (and (blocked ?y)))) :context (and (blocking ?x) (box ?x))";
    assert_eq!(
        got,
        vec![
            (
                Change::Changed,
                scope,
                "outcome (and (not (blocked ?y)) (not (blocking ?x))): 0.7 -> 0.6"
            ),
            (Change::Changed, scope, "outcome (and): 0.3 -> 0.4"),
        ]
    );
    // Within a tolerance of 0.15 the edit is no difference.
    let loose = Tolerance {
        probability: 0.15,
        ..Tolerance::default()
    };
    assert!(diff_models(&model(HAND), &model(&edited), loose).is_empty());
}

#[test]
fn a_removed_rule_and_an_added_outcome_are_reported() {
    let edited = HAND
        .replace(
            "      :context (and (handle ?x) (jointOpen ?x))\n      :outcomes ((0.9 (and (jointClosed ?x) (not (jointOpen ?x))))\n                 (0.1 (and)))))",
            "      :context (and (handle ?x) (jointOpen ?x))\n      :outcomes ((0.9 (and (jointClosed ?x) (not (jointOpen ?x))))\n                 (0.05 (and))\n                 (0.05 noise))))",
        )
        .replace("  (action c6 :direction (0.0 -1.0 0.0) :experiences 38\n    (rule\n      :action (c6 ?x)\n      :deictic ((?y (and (blocked ?y))))\n      :context (and (blocking ?x) (box ?x))\n      :outcomes ((0.7 (and (not (blocked ?y)) (not (blocking ?x))))\n                 (0.3 (and))))))", "  (action c6 :direction (0.0 -1.0 0.0) :experiences 38))");
    let d = diff_models(&model(HAND), &model(&edited), Tolerance::default());
    let got: Vec<(Change, String)> = d
        .entries
        .iter()
        .map(|e| (e.kind, format!("{} | {}", e.scope, e.what)))
        .collect();
    assert_eq!(
        got,
        vec![
            (Change::Changed, "action c4 / rule (c4 ?x) :context (and (handle ?x) (jointOpen ?x)) | outcome (and): 0.1 -> 0.05".to_string()),
            (Change::Added, "action c4 / rule (c4 ?x) :context (and (handle ?x) (jointOpen ?x)) | outcome (0.05 noise)".to_string()),
            (Change::Removed, "action c6 | rule (c6 ?x) :deictic ((?y (and (blocked ?y)))) :context (and (blocking ?x) (box ?x))".to_string()),
        ]
    );
}

#[test]
fn actions_are_matched_by_centroid_not_name() {
    // Swap the names of c1 and c2 (and of the rules' action symbols), turn c1 slightly
    // and rename its variables: the models are the same.
    let swapped = HAND
        .replace("(action c1 ", "(action tmp ")
        .replace("(c1 ?x)", "(tmp ?x)")
        .replace("(action c2 ", "(action c1 ")
        .replace("(c2 ?x)", "(c1 ?x)")
        .replace("(action tmp ", "(action c2 ")
        .replace("(tmp ?x)", "(c2 ?x)")
        .replace(":direction (1.0 0.0 0.0)", ":direction (0.99999 0.005 0.0)")
        .replace("?y", "?door");
    let d = diff_models(&model(HAND), &model(&swapped), Tolerance::default());
    assert!(d.is_empty(), "{d}");
    // A turn beyond the angle tolerance is a change, reported on the matched pair.
    let turned = HAND.replace(
        ":direction (0.0 0.0 -1.0)",
        ":direction (0.0 0.1736 -0.9848)",
    );
    let d = diff_models(&model(HAND), &model(&turned), Tolerance::default());
    assert_eq!(d.entries.len(), 1, "{d}");
    assert_eq!(d.entries[0].scope, "action c3");
    assert_eq!(d.entries[0].what, "direction turned by 10.0 degrees");
}
