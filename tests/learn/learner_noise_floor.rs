//! Noise probabilities never fall below the floor, in rules or the default rule, even
//! at the paper's alpha (where most rules explain their examples without noise); and
//! pricing the default rule as libPRADA does leaves it fewer experiences.

#![allow(
    clippy::unwrap_used,
    reason = "test code: a failure should stop the run"
)]

use crate::support::learner as common;

use capel::logic::{Example, Symbols};
use capel::rules::learn::{LearnParams, learn_rule_set};
use capel::rules::{Coverage, DefaultCost, NOISE_FLOOR, RuleSet};

fn learn(symbols: &Symbols, examples: &[Example], params: &LearnParams) -> Vec<RuleSet> {
    let refs: Vec<&Example> = examples.iter().collect();
    let weights = vec![1.0; refs.len()];
    symbols
        .actions()
        .map(|(a, _)| learn_rule_set(&refs, &weights, a, symbols, params).rule_set)
        .collect()
}

#[test]
fn no_learned_noise_is_below_the_floor() {
    let (symbols, examples) = common::push_train100();
    for default_cost in [DefaultCost::Fitted, DefaultCost::Prada] {
        let params = LearnParams {
            default_cost,
            ..LearnParams::default()
        };
        let sets = learn(&symbols, &examples, &params);
        let mut rules = 0;
        for rs in &sets {
            assert!(rs.default.noise >= NOISE_FLOOR - 1e-12, "{:?}", rs.default);
            for r in &rs.rules {
                rules += 1;
                assert!(r.noise >= NOISE_FLOOR - 1e-12, "{default_cost:?}: {r:?}");
                let total: f64 = r.outcomes.iter().map(|o| o.probability).sum::<f64>() + r.noise;
                assert!((total - 1.0).abs() < 1e-9, "{r:?}");
            }
        }
        assert!(rules > 10, "{default_cost:?}: only {rules} rules");
    }
}

#[test]
fn prada_pricing_leaves_the_default_rule_less() {
    let (symbols, examples) = common::push_train100();
    let share = |cost: DefaultCost| {
        let params = LearnParams {
            alpha: 0.5,
            default_cost: cost,
            ..LearnParams::default()
        };
        let sets = learn(&symbols, &examples, &params);
        let to_default = examples
            .iter()
            .filter(|e| {
                let rs = sets.iter().find(|s| s.action == e.action).unwrap();
                matches!(rs.coverage(e), Coverage::Default { .. })
            })
            .count();
        to_default as f64 / examples.len() as f64
    };
    let fitted = share(DefaultCost::Fitted);
    let prada = share(DefaultCost::Prada);
    assert!(prada < fitted, "prada {prada} fitted {fitted}");
}
