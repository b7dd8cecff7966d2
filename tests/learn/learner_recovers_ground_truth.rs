//! Sample 2,000 examples from hand-written rule sets, learn, and recover the same
//! contexts, references and outcomes, with probabilities within 0.05.
//!
//! These tests use alpha = 5, a BIC-sized penalty (0.5 ln 2000 = 3.8 per parameter): at
//! CAPEL's alpha = 1e-5 the search accepts any likelihood gain, including a split on an
//! irrelevant literal that fits sampling noise.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;

use capel::logic::Example;
use capel::rules::learn::{LearnParams, learn_rule_set};

fn recovers(fixture: &str, seed: u64) {
    let (mut symbols, rs, truth) = common::truth(fixture);
    let examples = common::sampled_examples(&rs, &mut symbols, 2000, seed);
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    let params = LearnParams {
        seed,
        alpha: 5.0,
        ..LearnParams::default()
    };
    let report = learn_rule_set(&refs, &weights, rs.action, &symbols, &params);
    let learned = report.rule_set.to_ast(&symbols);
    common::assert_same_rules(&learned, &truth, 0.05);
    // The probabilities are the maximum-likelihood ones for the true rules on this
    // sample (the 0.05 above is mostly sampling noise: the deictic rule covers ~70 of
    // the 2,000 examples).
    let mut refit = rs.clone();
    refit.refit(&refs, &weights, params.p_min);
    common::assert_same_rules(&learned, &refit.to_ast(&symbols), 0.002);
}

#[test]
fn recovers_the_papers_eq1_rule() {
    recovers("eq1.rules", 1);
}

#[test]
fn recovers_an_effect_on_a_deictic_reference() {
    recovers("deictic-effect.rules", 2);
}

#[test]
fn recovers_three_rules_with_exclusive_contexts() {
    recovers("three-contexts.rules", 3);
}
