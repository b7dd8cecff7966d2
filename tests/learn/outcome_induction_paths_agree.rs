//! Outcome induction has two ways to decide which experiences an outcome explains: the
//! learner's bit sets over a binding table (with class sums for integer weights), and
//! `outcome_explains` experience by experience (the public `induce_outcomes`, which
//! CAPEL's edits call). Both must give the same fit: refitting every learned rule
//! through the public path reproduces its outcomes and noise exactly, with integer and
//! with fractional weights.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;

use capel::logic::{Example, ObjId, Symbols};
use capel::rules::learn::{LearnParams, induce_outcomes, learn_rule_set};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Learns every action at `alpha` with `weights` and refits each rule through
/// `induce_outcomes` on the experiences it covers; returns how many rules it compared.
fn refit_every_rule(symbols: &Symbols, examples: &[Example], weights: &[f64], alpha: f64) -> usize {
    let refs: Vec<&Example> = examples.iter().collect();
    let params = LearnParams {
        alpha,
        ..LearnParams::default()
    };
    let mut compared = 0;
    for (action, _) in symbols.actions() {
        let rs = learn_rule_set(&refs, weights, action, symbols, &params).rule_set;
        for rule in &rs.rules {
            let subs: Vec<(usize, Vec<ObjId>)> = refs
                .iter()
                .enumerate()
                .filter(|&(i, ex)| weights[i] > 0.0 && rule.covers(ex))
                .filter_map(|(i, ex)| Some((i, rule.bind(ex)?.objects().to_vec())))
                .collect();
            let covered: Vec<(&Example, &[ObjId], f64)> = subs
                .iter()
                .map(|(i, sub)| (refs[*i], sub.as_slice(), weights[*i]))
                .collect();
            let mut refitted = rule.clone();
            induce_outcomes(&mut refitted, &covered, &params.score_params());
            assert_eq!(refitted.outcomes, rule.outcomes, "alpha {alpha}: {rule:?}");
            assert_eq!(
                refitted.noise.to_bits(),
                rule.noise.to_bits(),
                "alpha {alpha}: {rule:?}"
            );
            compared += 1;
        }
    }
    compared
}

#[test]
fn learned_rules_refit_to_themselves_through_the_public_path() {
    let mut compared = 0;
    for seed in 0..6 {
        // Some flipped atoms are on objects no rule binds: changes no outcome names.
        let (symbols, _, examples, _) = common::noisy_sampled_world(seed, 50..150);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xf17);
        let integer = vec![1.0; examples.len()];
        let fractional: Vec<f64> = (0..examples.len())
            .map(|_| {
                if rng.random_bool(0.1) {
                    0.0
                } else {
                    rng.random_range(0.05..1.0)
                }
            })
            .collect();
        for alpha in [1e-5, 0.5, 2.0] {
            compared += refit_every_rule(&symbols, &examples, &integer, alpha);
            compared += refit_every_rule(&symbols, &examples, &fractional, alpha);
        }
    }
    let (symbols, examples) = common::push_train100();
    compared += refit_every_rule(&symbols, &examples, &vec![1.0; examples.len()], 0.5);
    assert!(compared > 300, "only {compared} rules compared");
}
