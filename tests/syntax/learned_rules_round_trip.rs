//! A learned rule set printed in the canonical syntax reads back as the same rules
//! (contexts, references, outcomes, probabilities at printed precision), and the
//! read-back rule set predicts as the learned one does.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;

use capel::logic::Example;
use capel::rules::RuleSet;
use capel::rules::learn::{LearnParams, learn_rule_set};
use capel::syntax::ast::{Model, ModelHeader};
use capel::syntax::{Spanned, parse_model, print_model};

#[test]
fn learned_rules_print_and_read_back() {
    let (mut symbols, truth, _) = common::truth("deictic-effect.rules");
    let examples = common::sampled_examples(&truth, &mut symbols, 800, 31);
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let report = learn_rule_set(
        &refs,
        &weights,
        truth.action,
        &symbols,
        &LearnParams::default(),
    );
    assert!(!report.rule_set.rules.is_empty());
    let la = report.rule_set.to_ast(&symbols);
    let model = Model {
        name: Spanned::unspanned("m".to_string()),
        header: ModelHeader {
            domain: Spanned::unspanned("furniture-lite".to_string()),
            ..ModelHeader::default()
        },
        actions: vec![la.clone()],
        comments: Default::default(),
        loc: Default::default(),
    };
    let text = print_model(&model);
    let back = parse_model(&text, "m.rules").unwrap();
    let read = RuleSet::from_ast(&back.actions[0], &mut symbols).unwrap();
    let again = Model {
        actions: vec![read.to_ast(&symbols)],
        ..model.clone()
    };
    assert_eq!(print_model(&again), text);
    assert_eq!(read.rules.len(), report.rule_set.rules.len());
    for ex in &examples {
        let a = report.rule_set.likelihood(ex, 1e-6);
        let b = read.likelihood(ex, 1e-6);
        assert!((a - b).abs() < 1e-3, "{a} vs {b}");
    }
}

#[test]
fn a_rule_set_prints_as_a_learned_action_and_retargets_back() {
    let (mut symbols, truth, _) = common::truth("eq1.rules");
    let examples = common::sampled_examples(&truth, &mut symbols, 400, 32);
    let la = truth.to_ast_as(&symbols, "c3", Some("push"));
    assert_eq!(la.name.node, "c3");
    assert_eq!(la.rules[0].action.predicate.node, "c3");
    let mut read = RuleSet::from_ast(&la, &mut symbols).unwrap();
    assert_ne!(read.action, truth.action);
    assert!(
        examples
            .iter()
            .all(|e| read.rules.iter().all(|r| !r.covers(e)))
    );
    read.retarget(truth.action);
    for e in &examples {
        assert!((read.likelihood(e, 1e-6) - truth.likelihood(e, 1e-6)).abs() < 1e-9);
    }
}
