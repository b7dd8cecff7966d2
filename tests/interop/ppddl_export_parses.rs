//! The PPDDL export's form, without third-party tools (they judge it in
//! `ppddl_export_judges.rs`): capel's grounding semantics as preconditions, typed
//! parameters, top-level `and` effects with decimal probabilities, no no-op actions, and
//! a problem with a reward, a metric and the horizon.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::Path;

use capel::ppddl::{PpddlForm, PpddlTask, decimal, ppddl_domain, ppddl_domain_name, ppddl_problem};
use capel::syntax::{parse_domain, parse_formula, parse_model};

fn furniture() -> capel::syntax::ast::Domain {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    parse_domain(
        &std::fs::read_to_string(root.join("domains/furniture/domain.capel")).unwrap(),
        "d",
    )
    .unwrap()
}

#[test]
fn box_handle_export_states_capel_semantics() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let domain = furniture();
    let model = parse_model(
        &std::fs::read_to_string(root.join("tests/fixtures/rules/box-handle-hand.rules")).unwrap(),
        "m",
    )
    .unwrap();
    let text = ppddl_domain(&model, &domain, PpddlForm::Rules);
    assert!(text.contains(":typing :equality"), "{text}");
    assert!(
        text.contains("(:types frame plane handle knob latch1 latch2 box object)"),
        "{text}"
    );
    // c1: the handle pulls the one door open.
    assert!(
        text.contains("(:action c1-r1\n    :parameters (?x - handle ?y - plane)"),
        "{text}"
    );
    assert!(text.contains("(graspable ?x)"), "{text}");
    assert!(
        text.contains("(forall (?u1 - plane) (or (= ?u1 ?x) (= ?u1 ?y)))"),
        "the door must be the only plane: {text}"
    );
    assert!(
        text.contains(
            ":effect (and (probabilistic 0.8 (and (not (jointClosed ?y)) (jointOpen ?y)))))"
        ),
        "{text}"
    );
    // c5: the box's reference `blocked` is untyped: one action per type it may have,
    // each with the distinct-object precondition where the types may coincide.
    assert!(
        text.contains("(:action c5-r1-t7\n    :parameters (?x - box ?y - box)"),
        "{text}"
    );
    assert!(text.contains("(not (= ?x ?y))"), "{text}");
    assert!(!text.contains(":effect (and)"), "no no-op actions: {text}");
    let exponent = text
        .as_bytes()
        .windows(3)
        .any(|w| w[0].is_ascii_digit() && w[1] == b'e' && (w[2] == b'-' || w[2].is_ascii_digit()));
    assert!(!exponent, "decimal probabilities only: {text}");
}

#[test]
fn learned_action_export_has_one_action_per_learned_action_and_rules_as_when_effects() {
    let domain = furniture();
    // Two rules over one reference: the second excludes the first on `blocked ?y`, so
    // no exclusion is written; a third rule with another reference must be excluded.
    let model = parse_model(
        "(model m :domain furniture (action c1
           (rule :action (c1 ?x) :deictic ((?y (and (partOf ?x ?y))))
             :context (and (blocked ?y) (handle ?x)) :outcomes ((0.4 (and (not (blocked ?y))))))
           (rule :action (c1 ?x) :deictic ((?y (and (partOf ?x ?y))))
             :context (and (not (blocked ?y))) :outcomes ((0.5 (and (jointOpen ?y)))))
           (rule :action (c1 ?x) :deictic ((?y (and (jointOpen ?y))))
             :context (and) :outcomes ((1.0 (and)))))
           (action c2 (rule :action (c2 ?x) :context (and) :outcomes ((1.0 (and))))))",
        "m",
    )
    .unwrap();
    let text = ppddl_domain(&model, &domain, PpddlForm::Actions);
    assert!(text.contains(":conditional-effects"), "{text}");
    assert!(
        text.contains(
            "(:action c1\n    :parameters (?x - object)\n    :precondition (and (graspable ?x))"
        ),
        "{text}"
    );
    assert_eq!(
        text.matches("(:action ").count(),
        1,
        "c2 changes nothing: {text}"
    );
    // Distinctness as one formula over the variables (plado links them through it).
    let distinct = "(exists (?dy - object) (and (= ?dy ?y) (not (= ?dy ?x))))";
    let unique = "(forall (?u1 - object) (or (forall (?du1 - object) (or (not (= ?du1 ?u1)) (= ?du1 ?x) (= ?du1 ?y))) (not (partOf ?x ?u1))))";
    let third = "(forall (?q1 - object) (or (forall (?dq1 - object) (or (not (= ?dq1 ?q1)) (= ?dq1 ?x))) (not (jointOpen ?q1)) (exists (?qu1 - object) (and (exists (?dqu1 - object) (and (= ?dqu1 ?qu1) (not (= ?dqu1 ?x)) (not (= ?dqu1 ?q1)))) (jointOpen ?qu1)))))";
    assert!(
        text.contains(&format!(
            "(forall (?y - object) (when (and {distinct} (partOf ?x ?y) (blocked ?y) (exists (?ty - handle) (= ?x ?ty)) {unique} {third}) (probabilistic 0.4 (and (not (blocked ?y))))))"
        )),
        "rule 1: its reference unique, rule 2 contradicts it, rule 3 excluded: {text}"
    );
    assert!(
        text.contains(&format!(
            "(when (and {distinct} (partOf ?x ?y) (not (blocked ?y)) {unique} {third}) (probabilistic 0.5 (and (jointOpen ?y))))"
        )),
        "rule 2: {text}"
    );
    assert!(
        text.contains("; c1 rule 3: predicts no change, no effect"),
        "{text}"
    );
}

#[test]
fn probabilities_are_plain_decimals() {
    assert_eq!(decimal(1.0), "1.0");
    assert_eq!(decimal(0.8), "0.8");
    assert_eq!(decimal(5e-4), "0.0005");
    assert_eq!(decimal(1.234e-7), "0.0000001234");
}

#[test]
fn problem_has_types_graspable_objects_reward_metric_and_horizon() {
    let domain = furniture();
    let model = parse_model(
        "(model m :domain furniture (action push (rule :action (push ?x) :context (and (handle ?x) (jointClosed ?x)) :outcomes ((1.0 (and (jointOpen ?x) (not (jointClosed ?x))))))))",
        "m",
    )
    .unwrap();
    let task = PpddlTask {
        name: "open-handle".into(),
        objects: vec!["o1".into(), "o3".into()],
        graspable: vec!["o3".into()],
        atoms: ["(frame o1)", "(handle o3)", "(jointClosed o3)"]
            .map(String::from)
            .to_vec(),
        goal: parse_formula("(jointOpen o3)", "goal").unwrap(),
        max_actions: 4,
    };
    let text = ppddl_problem(&task, &domain, &ppddl_domain_name(&model, &domain));
    assert!(text.starts_with("; horizon: at most 4 actions"), "{text}");
    assert!(text.contains("(:objects o1 - frame o3 - handle)"), "{text}");
    assert!(
        text.contains("(:init (graspable o3) (jointClosed o3))"),
        "{text}"
    );
    assert!(text.contains("(:goal (and (jointOpen o3)))"), "{text}");
    assert!(text.contains("(:goal-reward 1)"), "{text}");
    assert!(text.contains("(:metric maximize (reward))"), "{text}");
}
