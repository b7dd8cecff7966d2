//! Per-example weights enter the fit as they should: outcome probabilities are weighted
//! fractions, zero weight removes an example, and scaling every weight changes nothing.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;

use capel::logic::Example;
use capel::rules::learn::{LearnParams, learn_rule_set};
use capel::rules::{RuleSet, Score};

struct Data {
    symbols: capel::logic::Symbols,
    truth: RuleSet,
    examples: Vec<Example>,
}

fn data() -> Data {
    let (mut symbols, truth, _) = common::truth("eq1.rules");
    let examples = common::sampled_examples(&truth, &mut symbols, 2000, 21);
    Data {
        symbols,
        truth,
        examples,
    }
}

fn learn(d: &Data, weights: &[f64]) -> (RuleSet, Score) {
    let refs: Vec<&Example> = d.examples.iter().collect();
    let params = LearnParams {
        alpha: 5.0,
        ..LearnParams::default()
    };
    let r = learn_rule_set(&refs, weights, d.truth.action, &d.symbols, &params);
    (r.rule_set, r.score)
}

/// The probability of the opening outcome of the (single) learned rule.
fn p_open(rs: &RuleSet) -> f64 {
    assert_eq!(rs.rules.len(), 1, "{rs:?}");
    rs.rules[0]
        .outcomes
        .iter()
        .find(|o| !o.changes.is_empty())
        .map_or(0.0, |o| o.probability)
}

#[test]
fn probabilities_are_weighted_fractions() {
    let d = data();
    let covered: Vec<bool> = d
        .examples
        .iter()
        .map(|e| d.truth.rules[0].covers(e))
        .collect();
    let opened = |e: &Example| !e.is_void();
    let weights: Vec<f64> = d
        .examples
        .iter()
        .map(|e| if opened(e) { 3.0 } else { 1.0 })
        .collect();
    let (n_open, n_stay) =
        d.examples
            .iter()
            .zip(&covered)
            .filter(|(_, c)| **c)
            .fold((0.0, 0.0), |(o, s), (e, _)| {
                if opened(e) {
                    (o + 1.0, s)
                } else {
                    (o, s + 1.0)
                }
            });
    let unweighted = p_open(&learn(&d, &vec![1.0; d.examples.len()]).0);
    let weighted = p_open(&learn(&d, &weights).0);
    // Every covered example is explained, so the noise sits at its floor and the
    // outcomes share the rest.
    let rest = 1.0 - capel::rules::NOISE_FLOOR;
    assert!((unweighted - rest * n_open / (n_open + n_stay)).abs() < 1e-6);
    let expected = rest * 3.0 * n_open / (3.0 * n_open + n_stay);
    assert!(
        (weighted - expected).abs() < 1e-6,
        "weighted {weighted}, expected {expected}"
    );
    assert!(weighted > unweighted + 0.1);
}

#[test]
fn zero_weight_removes_examples() {
    let d = data();
    // Without the opening examples nothing ever changes: the default rule alone remains.
    let weights: Vec<f64> = d
        .examples
        .iter()
        .map(|e| if e.is_void() { 1.0 } else { 0.0 })
        .collect();
    let (rs, score) = learn(&d, &weights);
    assert!(rs.rules.is_empty(), "{rs:?}");
    let floor = capel::rules::NOISE_FLOOR;
    assert!((rs.default.no_change - (1.0 - floor)).abs() < 1e-12);
    let n = weights.iter().sum::<f64>();
    let p_min = capel::rules::DEFAULT_P_MIN;
    assert!((score.log_likelihood - n * (1.0 - floor + floor * p_min).ln()).abs() < 1e-6);
}

#[test]
fn scaling_every_weight_changes_no_probability() {
    let d = data();
    let n = d.examples.len();
    let (a, sa) = learn(&d, &vec![1.0; n]);
    let (b, sb) = learn(&d, &vec![2.5; n]);
    assert!((p_open(&a) - p_open(&b)).abs() < 1e-9);
    assert!((sb.log_likelihood - 2.5 * sa.log_likelihood).abs() < 1e-6 * sb.log_likelihood.abs());
}
