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

mod auto;
mod bits;
pub mod edits;
mod explain;
mod outcomes;
mod search;
mod workspace;

use crate::logic::{ActionId, Example, ObjId, Semantics, Symbols};

use super::rule::Rule;
use super::rule_set::RuleSet;
use super::score::{DEFAULT_ALPHA, DEFAULT_P_MIN, DefaultCost, NOISE_FLOOR, Score, ScoreParams};

pub use auto::{
    AlphaSearch, AlphaSelection, AutoReport, SharedAlpha, best_of, learn_rule_set_auto,
    learn_rule_sets_auto, learn_weighted_sets_auto,
};
pub use outcomes::lifted_change;

/// Learner settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnParams {
    /// Weight of the literal-count penalty, per literal against the summed weighted
    /// log-likelihood (see [`crate::rules::ScoreParams`]); [`learn_rule_set_auto`]
    /// chooses it instead.
    pub alpha: f64,
    /// Probability the noise outcome gives any successor state.
    pub p_min: f64,
    /// The least noise probability of a learned rule or default rule.
    pub noise_floor: f64,
    /// How the search prices the examples left to the default rule.
    pub default_cost: DefaultCost,
    /// Orders the examples ExplainExamples visits (which decides ties).
    pub seed: u64,
    /// At most this many deictic references per rule.
    pub max_refs: usize,
    /// At most this many accepted search steps.
    pub max_steps: usize,
    /// ExplainExamples also trims each most specific rule without the references its
    /// trimmed form leaves unused, and keeps the better when the coverages differ
    /// (README "References through relations"). `capel learn-rules` turns it on; CAPEL's
    /// clustering and final models leave it off (it changes the furniture models).
    pub retrim_unused_refs: bool,
    /// In one round, ExplainExamples trims at most this many most specific rules per
    /// lifted change, going on where the change's last round stopped; a step runs
    /// further rounds only while no operator improves the score, so the search still
    /// stops only where no example's rule improves it. `usize::MAX` (the default):
    /// every example in one round, as Pasula et al. `capel learn-rules` uses 1 (README
    /// "Rule learning": the same models at a fraction of the time); CAPEL keeps
    /// `usize::MAX`, because at its alpha of 1e-5 the many near-ties between rules fall
    /// otherwise in 25 of 425 sweep runs.
    pub explain_budget: usize,
    /// What an outcome explains, and where it is an option ([`Semantics`]).
    pub semantics: Semantics,
}

impl Default for LearnParams {
    fn default() -> Self {
        LearnParams {
            alpha: DEFAULT_ALPHA,
            p_min: DEFAULT_P_MIN,
            noise_floor: NOISE_FLOOR,
            default_cost: DefaultCost::Fitted,
            seed: 0,
            max_refs: 3,
            max_steps: 200,
            retrim_unused_refs: false,
            explain_budget: usize::MAX,
            semantics: Semantics::Pasula,
        }
    }
}

impl LearnParams {
    /// What `capel learn-rules` learns with: both trims of ExplainExamples and an
    /// explain budget of 1 (CAPEL's clustering and final models use the default).
    pub fn learn_rules() -> Self {
        LearnParams {
            retrim_unused_refs: true,
            explain_budget: 1,
            ..LearnParams::default()
        }
    }

    pub fn score_params(&self) -> ScoreParams {
        ScoreParams {
            alpha: self.alpha,
            p_min: self.p_min,
            noise_floor: self.noise_floor,
            default_cost: self.default_cost,
            semantics: self.semantics,
        }
    }
}

/// The search operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Operator {
    ExplainExamples,
    DropRules,
    DropLits,
    DropRefs,
    AddLits,
    AddRefs,
    SplitOnLits,
}

/// What the learner found.
#[derive(Clone, Debug, PartialEq)]
pub struct LearnReport {
    pub rule_set: RuleSet,
    pub score: Score,
    /// The operator and the score after every accepted step, starting after the first.
    pub trace: Vec<(Operator, f64)>,
    /// The score of the default rule alone.
    pub initial_score: f64,
}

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
    let mut ws = workspace_for(examples, weights, action, symbols, params);
    learn_in(&mut ws, action, params)
}

/// The workspace of `action`'s examples (with their weights, missing ones 1).
fn workspace_for<'a>(
    examples: &[&'a Example],
    weights: &[f64],
    action: ActionId,
    symbols: &Symbols,
    params: &LearnParams,
) -> workspace::Workspace<'a> {
    let mut exs = Vec::new();
    let mut w = Vec::new();
    let arity = symbols.action_arity(action);
    for (i, ex) in examples.iter().enumerate() {
        if ex.action == action && ex.args.len() == arity {
            exs.push(*ex);
            w.push(weights.get(i).copied().unwrap_or(1.0).max(0.0));
        }
    }
    let preds: Vec<_> = symbols.predicates().collect();
    workspace::Workspace::new(exs, w, arity, preds, params.score_params())
}

/// The search on the workspace's active examples at its `alpha`.
fn learn_in(
    ws: &mut workspace::Workspace<'_>,
    action: ActionId,
    params: &LearnParams,
) -> LearnReport {
    let initial_score = search::score_of(ws, &[]);
    let found = search::run(ws, params);
    let mut rules = Vec::with_capacity(found.rules.len());
    let mut covered = bits::Bits::zeros(ws.n());
    let mut ll = 0.0;
    let mut lits = 0;
    for c in &found.rules {
        covered.or_with(&c.cov);
        ll += c.fit.ll;
        lits += c.literal_count();
        rules.push(c.to_rule(action, ws.arity));
    }
    let (default, dll) = ws.default_fit(&covered);
    let score = Score::new(ll + dll, lits, ws.params.alpha);
    LearnReport {
        rule_set: RuleSet {
            action,
            rules,
            default,
            semantics: ws.params.semantics,
        },
        score,
        trace: found.trace,
        initial_score,
    }
}

/// Outcome induction for one rule over the examples it covers (`(example, substitution,
/// weight)`): replaces the rule's outcomes and probabilities. CAPEL uses this to refit a
/// rule after adding or removing an example.
pub fn induce_outcomes(
    rule: &mut Rule,
    covered: &[(&Example, &[ObjId], f64)],
    params: &ScoreParams,
) {
    let fit = outcomes::induce_rows(covered, params, &mut outcomes::MixtureMemo::default());
    rule.outcomes = fit.outcomes;
    rule.noise = fit.noise;
}

/// The weighted log-likelihood `rule` would reach on `covered` after outcome induction.
pub fn induced_log_likelihood(covered: &[(&Example, &[ObjId], f64)], params: &ScoreParams) -> f64 {
    outcomes::induce_rows(covered, params, &mut outcomes::MixtureMemo::default()).ll
}

/// The most specific rule covering `ex` (untrimmed), with outcomes induced from `ex`
/// alone: CAPEL's "add a new rule" edit.
pub fn explain_example(ex: &Example, symbols: &Symbols, params: &LearnParams) -> Rule {
    let preds: Vec<_> = symbols.predicates().collect();
    let ((refs, context), _) = explain::most_specific(ex, &preds, params.max_refs);
    let mut rule = Rule::new(ex.action, ex.args.len(), refs, context);
    if let Some(sub) = rule.bind(ex) {
        induce_outcomes(
            &mut rule,
            &[(ex, sub.objects(), 1.0)],
            &params.score_params(),
        );
    }
    rule
}
