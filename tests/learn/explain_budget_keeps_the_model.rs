//! ExplainExamples with a budget (one most specific rule per lifted change and round,
//! `capel learn-rules`' setting) learns the rule sets that explaining every example in every step learns
//! (`explain_budget: usize::MAX`, Pasula et al.'s operator): on sampled ground-truth
//! worlds with deictic references and exclusive contexts, and through `learn-rules`'
//! cross-validated alpha on the push world's first 100 experiences. (Where two rules
//! score exactly alike, the two searches may keep different ones: a sweep of 585 small
//! sampled problems found 13 such ties and no difference in score.)

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use std::path::PathBuf;

use crate::support::learner as common;

use capel::logic::Example;
use capel::rules::files::{LearnRulesOptions, learn_rules_model};
use capel::rules::learn::{AlphaSearch, LearnParams, learn_rule_set};
use capel::syntax::ast::File;
use capel::syntax::print_checked;

const EVERY_EXAMPLE: usize = usize::MAX;

#[test]
fn sampled_worlds_learn_the_same_rule_sets_with_and_without_a_budget() {
    for (fixture, seed) in [
        ("eq1.rules", 1),
        ("deictic-effect.rules", 2),
        ("three-contexts.rules", 3),
        ("one-change-three-contexts.rules", 4),
    ] {
        let (mut symbols, rs, _) = common::truth(fixture);
        let examples = common::sampled_examples(&rs, &mut symbols, 2000, seed);
        let refs: Vec<&Example> = examples.iter().collect();
        let weights = vec![1.0; refs.len()];
        let learn = |explain_budget: usize| {
            let params = LearnParams {
                seed,
                alpha: 5.0,
                explain_budget,
                ..LearnParams::default()
            };
            learn_rule_set(&refs, &weights, rs.action, &symbols, &params)
        };
        let budget = learn(LearnParams::learn_rules().explain_budget);
        let every = learn(EVERY_EXAMPLE);
        assert_eq!(budget.rule_set, every.rule_set, "{fixture}");
        assert_eq!(budget.score, every.score, "{fixture}");
    }
}

#[test]
fn learn_rules_writes_the_same_model_with_and_without_a_budget() {
    let push = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/push");
    let domain = capel::load::load_domain(&push.join("push.capel")).unwrap();
    let data = push.join("train100.jsonl");
    let text = |explain_budget: usize| {
        let model = learn_rules_model(&LearnRulesOptions {
            data: &data,
            domain: &domain,
            params: LearnParams {
                explain_budget,
                ..LearnParams::learn_rules()
            },
            auto: Some(AlphaSearch::default()),
            name: "learned".into(),
        })
        .unwrap();
        print_checked(&File::Model(model), "learned.rules").unwrap()
    };
    let budget = text(LearnParams::learn_rules().explain_budget);
    assert!(budget.contains("(rule"), "{budget}");
    assert_eq!(budget, text(EVERY_EXAMPLE));
}

#[test]
fn a_budget_that_finds_nothing_goes_through_every_example_and_stops() {
    // At this penalty no rule pays for itself: every round of the budgeted search comes
    // back empty, so it explains the examples round by round until none is left.
    let (mut symbols, rs, _) = common::truth("three-contexts.rules");
    let examples = common::sampled_examples(&rs, &mut symbols, 300, 5);
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    for explain_budget in [1, EVERY_EXAMPLE] {
        let params = LearnParams {
            alpha: 1e6,
            explain_budget,
            ..LearnParams::default()
        };
        let report = learn_rule_set(&refs, &weights, rs.action, &symbols, &params);
        assert!(report.rule_set.rules.is_empty(), "{explain_budget}");
        assert!(report.trace.is_empty(), "{explain_budget}");
    }
}
