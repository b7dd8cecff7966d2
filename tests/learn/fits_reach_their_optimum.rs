//! Every fitted outcome distribution is the optimum of its likelihood: each rule of the
//! models learned from the learner fixtures and from simulated latch experience, under
//! both coverage semantics, refitted by the production solver and by the long-run
//! reference (monotone EM/MM to a change below 1e-15), agrees to 1e-6 per probability
//! and 1e-9 relative in log-likelihood.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;
use crate::support::sim;

use capel::cluster::{self, Params, Strategy};
use capel::logic::{Example, ObjId, Semantics, Symbols};
use capel::rules::learn::{LearnParams, learn_rule_set};
use capel::rules::{
    NOISE_FLOOR, RuleSet, fit_mixture_floor, fit_mixture_reference, mixture_log_likelihood,
};

/// Compares the two solvers on every rule of `rs` over the examples it covers; returns
/// how many fits were compared.
fn compare(rs: &RuleSet, examples: &[&Example], p_min: f64, what: &str) -> usize {
    let mut compared = 0;
    for (ri, rule) in rs.rules.iter().enumerate() {
        let subs: Vec<(&Example, Vec<ObjId>)> = examples
            .iter()
            .filter(|ex| ex.action == rs.action)
            .filter_map(|ex| Some((*ex, rule.bind(ex)?.objects().to_vec())))
            .collect();
        let covered: Vec<(&Example, &[ObjId], f64)> =
            subs.iter().map(|(e, s)| (*e, s.as_slice(), 1.0)).collect();
        let pats = rule.patterns(&covered, rs.semantics);
        let k = rule.outcomes.len();
        let (p, n) = fit_mixture_floor(&pats, k, p_min, NOISE_FLOOR);
        let (q, m) = fit_mixture_reference(&pats, k, p_min, NOISE_FLOOR);
        for (j, (a, b)) in p.iter().zip(&q).enumerate() {
            assert!(
                (a - b).abs() <= 1e-6,
                "{what}: rule {ri} outcome {j}: production {a}, reference {b}"
            );
        }
        assert!((n - m).abs() <= 1e-6, "{what}: rule {ri} noise {n} vs {m}");
        let (lp, lq) = (
            mixture_log_likelihood(&pats, &p, n, p_min),
            mixture_log_likelihood(&pats, &q, m, p_min),
        );
        assert!(
            (lp - lq).abs() <= 1e-9 * lq.abs().max(1.0),
            "{what}: rule {ri} log-likelihood {lp} vs {lq}"
        );
        compared += 1;
    }
    compared
}

fn learn_and_compare(symbols: &Symbols, examples: &[Example], alpha: f64, what: &str) -> usize {
    let refs: Vec<&Example> = examples.iter().collect();
    let mut compared = 0;
    for semantics in Semantics::ALL {
        let params = LearnParams {
            alpha,
            semantics,
            ..LearnParams::default()
        };
        for (action, _) in symbols.actions() {
            let rs = learn_rule_set(&refs, &[], action, symbols, &params).rule_set;
            compared += compare(&rs, &refs, params.p_min, &format!("{what} {semantics}"));
        }
    }
    compared
}

#[test]
fn learned_fixture_rules_have_exact_probabilities() {
    let mut compared = 0;
    for name in [
        "eq1.rules",
        "deictic-effect.rules",
        "three-contexts.rules",
        "one-change-three-contexts.rules",
    ] {
        let (mut symbols, truth, _) = common::truth(name);
        let examples = common::sampled_examples(&truth, &mut symbols, 400, 3);
        for alpha in [1e-5, 0.5] {
            compared += learn_and_compare(&symbols, &examples, alpha, name);
        }
    }
    for seed in 0..3 {
        let (symbols, _, examples, _) = common::noisy_sampled_world(seed, 100..300);
        compared += learn_and_compare(&symbols, &examples, 1e-5, "noisy world");
    }
    assert!(compared > 100, "only {compared} fits compared");
}

#[test]
fn a_learned_latch_model_has_exact_probabilities() {
    let data = sim::collected("latches", 2_000, 2);
    // CAPEL's alpha: many small rules with overlapping outcomes.
    let mut compared = learn_and_compare(&data.symbols, &data.examples, 1e-5, "latches");
    // And CAPEL's own models: K = 9, every action's final rule set.
    let input = data.input();
    let refs: Vec<&Example> = data.examples.iter().collect();
    for semantics in Semantics::ALL {
        let mut params = Params {
            k: 9,
            seed: 1,
            ..Params::default()
        };
        params.learn.semantics = semantics;
        let c = cluster::run(&input, &params, Strategy::CapelSimul);
        for rs in &c.partition.rule_sets {
            compared += compare(rs, &refs, params.learn.p_min, &format!("capel {semantics}"));
        }
    }
    assert!(compared > 100, "only {compared} fits compared");
}
