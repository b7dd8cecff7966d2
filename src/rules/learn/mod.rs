//! Learning a rule set from weighted examples: the greedy search of Pasula, Zettlemoyer &
//! Kaelbling (2007) over rule sets, with outcome induction by ADD and REMOVE. Hands a
//! [`RuleSet`] (and its score and search trace) to the printer or to CAPEL.
//!
//! CAPEL learns per cluster with [`learn_rule_set`] (members and their weights `w_e`),
//! and prices moving one example with the edit engine of [`edits`] ([`edits::Indexed`]:
//! the exact score change of one edit, without relearning); the pieces are public too: [`RuleSet::coverage`], [`RuleSet::log_likelihood`],
//! [`Rule::refit`], [`induce_outcomes`] and [`explain_example`].
//!
//! **Final models with a chosen alpha.** [`learn_rule_set_auto`]`(examples, weights,
//! action, symbols, &params, &AlphaSearch::default())` learns one action's rule set
//! with `alpha` chosen by 5-fold cross-validated held-out likelihood over
//! [`AlphaSearch::grid`] and returns an [`AutoReport`]: the [`LearnReport`] (its
//! `rule_set`), the chosen `alpha`, `validation_ll` (the held-out weighted
//! log-likelihood at that alpha, summed over the folds) and the whole `curve`.
//! `examples` may hold other actions' examples (they are skipped); `weights[i]` weighs
//! `examples[i]` (CAPEL's `sim_action`) in the training likelihood and in the held-out
//! score, and an example of weight 0 takes no part at all. `params.alpha` is ignored
//! (used only with fewer than two weighted examples); `params.seed` fixes the folds and
//! the search, so the result is deterministic. For several actions sharing one alpha
//! (one `:alpha` in a model header) use [`learn_rule_sets_auto`], which sums the
//! actions' held-out curves before choosing; [`AlphaSelection`] is the step between.
//!
//! **Learned semantics.** Every fitted noise probability is at least
//! [`LearnParams::noise_floor`] (default [`crate::rules::NOISE_FLOOR`]). Deictic
//! references are ordered-unique ([`crate::logic::Binding`]); ExplainExamples refers to
//! the changed objects and to objects reached through relations from bound ones (see
//! `explain.rs`). The search charges `alpha` per context, restriction and outcome
//! literal; [`LearnParams::default_cost`] chooses how the default rule's examples are
//! priced.
//!
//! **Layers**, bottom to top; a file imports only from files below it: `bits` and
//! `params`; `types` (the shared `Cand`, `Fit`, `RuleKey`); `workspace` (binding tables
//! and literal bits); `base` (the current rule set, for pricing edits); `outcomes`
//! (induction, and the fits cached by coverage); `explain` (most specific rules and
//! trimming); `search` (one function per operator); `cv` (folds, held-out scores, the threads that
//! score alphas); `auto` (alpha by cross-validation);
//! `edits` beside them on `types`; this file on top.
//!
//! [`RuleSet`]: crate::rules::RuleSet
//! [`RuleSet::coverage`]: crate::rules::RuleSet::coverage
//! [`RuleSet::log_likelihood`]: crate::rules::RuleSet::log_likelihood

mod auto;
mod base;
mod bits;
mod cv;
pub mod edits;
mod explain;
mod outcomes;
mod params;
mod search;
mod types;
mod workspace;

use crate::logic::{ActionId, Example, ObjId, Symbols};

use super::rule::Rule;
use super::score::ScoreParams;

pub use auto::{
    AlphaSearch, AutoReport, SharedAlpha, best_of, learn_rule_set_auto, learn_rule_sets_auto,
    learn_weighted_sets_auto,
};
pub use cv::AlphaSelection;
pub use params::{LearnParams, LearnReport, Operator};
pub use types::lifted_change;

/// Learns the rule set of `action` from `examples` (examples of other actions are
/// ignored) with per-example `weights` (`weights[i]` for `examples[i]`; missing weights
/// count as 1). Deterministic for a given seed.
pub fn learn_rule_set(
    examples: &[&Example],
    weights: &[f64],
    action: ActionId,
    symbols: &Symbols,
    params: &LearnParams,
) -> LearnReport {
    learn_merged(examples, None, weights, action, symbols, params)
}

/// [`learn_rule_set`] with each example's distinct-example number given: `ids[i]` for
/// `examples[i]`, equal for equal examples (before-state, arguments and after-state) and
/// only for them, as [`edits::distinct_rows`] numbers them. The same rule set, without
/// comparing states.
pub fn learn_rule_set_ids(
    examples: &[&Example],
    ids: &[usize],
    weights: &[f64],
    action: ActionId,
    symbols: &Symbols,
    params: &LearnParams,
) -> LearnReport {
    learn_merged(examples, Some(ids), weights, action, symbols, params)
}

fn learn_merged(
    examples: &[&Example],
    ids: Option<&[usize]>,
    weights: &[f64],
    action: ActionId,
    symbols: &Symbols,
    params: &LearnParams,
) -> LearnReport {
    let ws = workspace::Workspace::of_action_merged(
        examples,
        ids,
        weights,
        action,
        symbols,
        params.score_params(),
    );
    learn_on(ws, action, params)
}

/// The search on a built workspace.
fn learn_on(ws: workspace::Workspace<'_>, action: ActionId, params: &LearnParams) -> LearnReport {
    let mut explained = explain::Explanations::new(ws.n());
    search::learn(&mut outcomes::Fits::new(ws), &mut explained, action, params)
}

/// Outcome induction for one rule over the examples it covers (`(example, substitution,
/// weight)`): replaces the rule's outcomes and probabilities. CAPEL uses this to refit a
/// rule after adding or removing an example.
pub fn induce_outcomes(
    rule: &mut Rule,
    covered: &[(&Example, &[ObjId], f64)],
    params: &ScoreParams,
) {
    let fit = outcomes::induce_rows(covered, params);
    rule.outcomes = fit.outcomes;
    rule.noise = fit.noise;
}

/// The weighted log-likelihood `rule` would reach on `covered` after outcome induction.
pub fn induced_log_likelihood(covered: &[(&Example, &[ObjId], f64)], params: &ScoreParams) -> f64 {
    outcomes::induce_rows(covered, params).ll
}

/// The most specific rule covering `ex` (untrimmed), with outcomes induced from `ex`
/// alone: CAPEL's "add a new rule" edit.
pub fn explain_example(ex: &Example, symbols: &Symbols, params: &LearnParams) -> Rule {
    let preds: Vec<_> = symbols.predicates().collect();
    let (key, _) = explain::most_specific(ex, &preds, params.max_refs);
    let mut rule = Rule::new(ex.action, ex.args.len(), key.refs, key.context);
    if let Some(sub) = rule.bind(ex) {
        induce_outcomes(
            &mut rule,
            &[(ex, sub.objects(), 1.0)],
            &params.score_params(),
        );
    }
    rule
}

#[cfg(test)]
pub(crate) mod tests {
    #![allow(
        clippy::unwrap_used,
        reason = "test code: a failure should stop the run"
    )]

    use std::collections::BTreeSet;
    use std::path::Path;

    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::logic::Semantics;
    use crate::rules::RuleSet;

    /// The push world's 100 training experiences with their symbols.
    pub(crate) fn push_world() -> (Symbols, Vec<Example>) {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/push");
        let path = root.join("push.capel");
        let text = std::fs::read_to_string(&path).unwrap();
        let domain = crate::syntax::parse_domain(&text, &path.display().to_string()).unwrap();
        let mut symbols = Symbols::from_domain(&domain).unwrap();
        let data =
            crate::experience::read_examples(&root.join("train100.jsonl"), &mut symbols).unwrap();
        (symbols, data.examples)
    }

    /// The search on a workspace of one row per example.
    fn learn_per_example(
        examples: &[&Example],
        weights: &[f64],
        action: ActionId,
        symbols: &Symbols,
        params: &LearnParams,
    ) -> LearnReport {
        let ws = workspace::Workspace::of_action(
            examples,
            weights,
            action,
            symbols,
            params.score_params(),
        );
        learn_on(ws, action, params)
    }

    /// The same rules, references, contexts and outcomes, the probabilities within
    /// rounding.
    fn assert_same(merged: &RuleSet, examples: &RuleSet) {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9;
        assert_eq!(merged.rules.len(), examples.rules.len());
        for (m, e) in merged.rules.iter().zip(&examples.rules) {
            assert_eq!((&m.deictic, &m.context), (&e.deictic, &e.context));
            assert_eq!(m.outcomes.len(), e.outcomes.len());
            for (a, b) in m.outcomes.iter().zip(&e.outcomes) {
                assert_eq!(a.changes, b.changes);
                assert!(close(a.probability, b.probability), "{a:?} against {b:?}");
            }
            assert!(close(m.noise, e.noise));
        }
        assert!(close(merged.default.no_change, examples.default.no_change));
        assert!(close(merged.default.noise, examples.default.noise));
    }

    /// Equal examples merged into one row of their summed weight learn the model that
    /// one row per example learns, up to the rounding of the sums: every experience of
    /// the push world three times, at weights 1 and at random weights (a fifth of them
    /// 0), under both coverage semantics and two search seeds.
    #[test]
    fn merged_rows_learn_what_one_row_per_example_learns() {
        let (symbols, examples) = push_world();
        let tripled: Vec<&Example> = examples.iter().chain(&examples).chain(&examples).collect();
        let actions: BTreeSet<ActionId> = examples.iter().map(|e| e.action).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let random: Vec<f64> = tripled
            .iter()
            .map(|_| {
                if rng.random::<f64>() < 0.2 {
                    0.0
                } else {
                    rng.random()
                }
            })
            .collect();
        let mut rules = 0;
        for weights in [vec![1.0; tripled.len()], random] {
            for semantics in [Semantics::Pasula, Semantics::Changes] {
                for seed in 0..2 {
                    let params = LearnParams {
                        seed,
                        semantics,
                        ..LearnParams::default()
                    };
                    for &action in &actions {
                        let merged = learn_rule_set(&tripled, &weights, action, &symbols, &params);
                        let each = learn_per_example(&tripled, &weights, action, &symbols, &params);
                        assert_same(&merged.rule_set, &each.rule_set);
                        assert_eq!(
                            merged.trace.iter().map(|t| t.0).collect::<Vec<_>>(),
                            each.trace.iter().map(|t| t.0).collect::<Vec<_>>()
                        );
                        rules += merged.rule_set.rules.len();
                    }
                }
            }
        }
        // The comparison is of learned rules, not of default rules alone.
        assert!(rules >= 16, "{rules} rules learned");
    }
}
