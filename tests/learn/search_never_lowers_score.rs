//! The greedy search only accepts improving steps, the score it reports is the score
//! of the rule set it returns, and on ground-truth data it does at least as well as the
//! true rules refitted.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;

use capel::logic::Example;
use capel::rules::learn::{LearnParams, learn_rule_set};

fn check(fixture: &str, seed: u64, alpha: f64) {
    let (mut symbols, truth, _) = common::truth(fixture);
    let examples = common::sampled_examples(&truth, &mut symbols, 1000, seed);
    let refs: Vec<&Example> = examples.iter().collect();
    let weights: Vec<f64> = (0..refs.len())
        .map(|i| 0.5 + (i % 3) as f64 * 0.25)
        .collect();
    let params = LearnParams {
        seed,
        alpha,
        ..LearnParams::default()
    };
    let report = learn_rule_set(&refs, &weights, truth.action, &symbols, &params);

    assert!(!report.trace.is_empty(), "{fixture}: no step accepted");
    let mut last = report.initial_score;
    for (op, s) in &report.trace {
        assert!(
            *s > last,
            "{fixture}: {op:?} lowered the score from {last} to {s}"
        );
        last = *s;
    }
    assert!((report.score.total - last).abs() < 1e-6 * last.abs().max(1.0));

    // Recomputed from the rule set alone (binding, unique coverage, outcome matching).
    let again = report
        .rule_set
        .score(&refs, &weights, &params.score_params());
    assert!(
        (again.total - report.score.total).abs() < 1e-6 * again.total.abs().max(1.0),
        "{fixture}: reported {:?}, recomputed {again:?}",
        report.score
    );

    let mut refit = truth.clone();
    refit.refit(&refs, &weights, params.p_min);
    let truth_score = refit.score(&refs, &weights, &params.score_params());
    assert!(
        report.score.total >= truth_score.total - 1e-6,
        "{fixture}: learned {:?} below the refitted truth {truth_score:?}",
        report.score
    );
}

#[test]
fn eq1_at_capel_alpha() {
    check("eq1.rules", 11, 1e-5);
}

#[test]
fn deictic_effect_at_capel_alpha() {
    check("deictic-effect.rules", 12, 1e-5);
}

#[test]
fn three_contexts_at_capel_alpha() {
    check("three-contexts.rules", 13, 1e-5);
}

#[test]
fn three_contexts_with_a_strong_penalty() {
    check("three-contexts.rules", 14, 5.0);
}
