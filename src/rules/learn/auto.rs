//! Choosing `alpha` by k-fold cross-validation: the examples with positive weight are
//! dealt into `folds` folds (a shuffle seeded by the learner's seed); for an `alpha`, a
//! rule set is learned from all folds but one and scored on the held-out one, and the
//! held-out log-likelihoods are summed over the folds. The search evaluates the coarse
//! grid, then the two values halfway (a factor of 2) on either side of the best, and
//! takes the best value seen (the larger alpha on a tie) to learn from all examples.
//! Binding tables, literal bits, the most specific rule of every example and every
//! outcome fit (valid for a range of alphas) are computed once and shared by all runs.

use crate::logic::{ActionId, Example, Symbols};
use crate::rules::rule_set::RuleSet;
use crate::rules::score::{DefaultCost, Score};

use super::cv::{AlphaSelection, Selections, Workers};
use super::params::{LearnParams, LearnReport};

/// The coarse grid, whether to refine around its best value, and the number of folds.
#[derive(Clone, Debug, PartialEq)]
pub struct AlphaSearch {
    /// Candidate values of `alpha` (per literal, against the summed log-likelihood),
    /// ascending.
    pub grid: Vec<f64>,
    /// Also try the best grid value times 2 and divided by 2.
    pub refine: bool,
    /// The number of folds.
    pub folds: usize,
    /// The ways of pricing the default rule's examples to choose among (with alpha).
    pub costs: Vec<DefaultCost>,
    /// The threads that score the pairs: 0 for the rayon pool's number (one inside a
    /// parallel job, where the pool is busy already). The result does not depend on it.
    pub threads: usize,
}

impl Default for AlphaSearch {
    fn default() -> Self {
        AlphaSearch {
            grid: vec![1.0, 4.0, 16.0, 64.0],
            refine: true,
            folds: 3,
            costs: vec![DefaultCost::Fitted, DefaultCost::Prada],
            threads: 0,
        }
    }
}

/// A rule set learned with the chosen `alpha`.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoReport {
    /// The rule set learned from all examples with `alpha`.
    pub report: LearnReport,
    /// The chosen penalty per literal.
    pub alpha: f64,
    /// The chosen pricing of the default rule's examples.
    pub default_cost: DefaultCost,
    /// The held-out (weighted) log-likelihood at `alpha`, summed over the folds: every
    /// example predicted by the rule set learned without its fold. `None` when there
    /// were too few examples to cross-validate (then `alpha` is the given one).
    pub validation_ll: Option<f64>,
    /// The number of folds used (0 without cross-validation).
    pub folds: usize,
    /// `(alpha, pricing, held-out log-likelihood)` for every pair tried.
    pub curve: Vec<(f64, DefaultCost, f64)>,
}

/// Learns the rule set of `action` as [`super::learn_rule_set`] does, with `alpha`
/// chosen by cross-validated held-out likelihood (`params.alpha` is used only when
/// there are fewer than two examples with positive weight). Weighted examples are
/// supported: weights scale both the training likelihood and the held-out score, and
/// an example of weight 0 takes no part. Deterministic for `params.seed`.
pub fn learn_rule_set_auto(
    examples: &[&Example],
    weights: &[f64],
    action: ActionId,
    symbols: &Symbols,
    params: &LearnParams,
    search: &AlphaSearch,
) -> AutoReport {
    let mut shared = learn_rule_sets_auto(examples, weights, &[action], symbols, params, search);
    let report = shared.reports.pop().unwrap_or_else(|| LearnReport {
        rule_set: RuleSet {
            semantics: params.semantics,
            ..RuleSet::new(action)
        },
        score: Score::new(0.0, 0, params.alpha),
        trace: Vec::new(),
        initial_score: 0.0,
    });
    AutoReport {
        report,
        alpha: shared.alpha,
        default_cost: shared.default_cost,
        validation_ll: shared.validation_ll,
        folds: shared.folds,
        curve: shared.curve,
    }
}

/// Rule sets of several actions learned with one alpha, chosen by the sum of their
/// held-out log-likelihoods (what `capel learn-rules --alpha auto` writes).
#[derive(Clone, Debug, PartialEq)]
pub struct SharedAlpha {
    /// One report per action, in the order given.
    pub reports: Vec<LearnReport>,
    /// The chosen penalty per literal.
    pub alpha: f64,
    /// The chosen pricing of the default rule's examples.
    pub default_cost: DefaultCost,
    /// The held-out log-likelihood at `alpha`, summed over folds and actions.
    pub validation_ll: Option<f64>,
    /// The number of folds used (0 without cross-validation).
    pub folds: usize,
    /// `(alpha, pricing, held-out log-likelihood)` for every pair tried.
    pub curve: Vec<(f64, DefaultCost, f64)>,
}

/// [`learn_rule_set_auto`] for several actions sharing one alpha.
pub fn learn_rule_sets_auto(
    examples: &[&Example],
    weights: &[f64],
    actions: &[ActionId],
    symbols: &Symbols,
    params: &LearnParams,
    search: &AlphaSearch,
) -> SharedAlpha {
    let sets: Vec<(ActionId, &[f64])> = actions.iter().map(|&a| (a, weights)).collect();
    learn_weighted_sets_auto(examples, &sets, symbols, params, search)
}

/// Rule sets sharing one alpha, each for an action with its own weights over the same
/// examples (CAPEL's final models: one set per learned action, weighted by
/// `sim_action`, weight 0 outside its experiences), alpha chosen by the sum of their
/// held-out log-likelihoods.
pub fn learn_weighted_sets_auto(
    examples: &[&Example],
    sets: &[(ActionId, &[f64])],
    symbols: &Symbols,
    params: &LearnParams,
    search: &AlphaSearch,
) -> SharedAlpha {
    let select = || Selections {
        sels: sets
            .iter()
            .map(|&(a, w)| AlphaSelection::new(examples, w, a, symbols, params, search.folds))
            .collect(),
    };
    let threads = match (search.threads, rayon::current_thread_index()) {
        (0, Some(_)) => 1,
        (0, None) => rayon::current_num_threads(),
        (n, _) => n,
    }
    .clamp(1, (search.grid.len() * search.costs.len()).max(1));
    std::thread::scope(|scope| {
        let mut workers = Workers::start(scope, threads, &select);
        let folds = workers.folds();
        let mut curve: Vec<(f64, DefaultCost, f64)> = Vec::new();
        if folds > 0 {
            let mut eval = |pairs: Vec<(f64, DefaultCost)>,
                            curve: &mut Vec<(f64, DefaultCost, f64)>| {
                let mut fresh: Vec<(f64, DefaultCost)> = Vec::new();
                for (a, c) in pairs {
                    if a.is_finite()
                        && a >= 0.0
                        && !curve.iter().any(|p| p.0 == a && p.1 == c)
                        && !fresh.contains(&(a, c))
                    {
                        fresh.push((a, c));
                    }
                }
                let values = workers.held_out(&fresh);
                curve.extend(fresh.into_iter().zip(values).map(|((a, c), v)| (a, c, v)));
            };
            let grid = search
                .costs
                .iter()
                .flat_map(|&c| search.grid.iter().map(move |&a| (a, c)));
            eval(grid.collect(), &mut curve);
            if search.refine
                && let Some((b, c, _)) = best_of(&curve)
            {
                eval(vec![(b / 2.0, c), (b * 2.0, c)], &mut curve);
            }
        }
        let (alpha, default_cost, validation_ll) = match best_of(&curve) {
            Some((a, c, v)) => (a, c, Some(v)),
            None => (params.alpha, params.default_cost, None),
        };
        SharedAlpha {
            reports: workers.learn(alpha, default_cost),
            alpha,
            default_cost,
            validation_ll,
            folds,
            curve,
        }
    })
}

/// The pair with the highest held-out log-likelihood (on a tie the larger alpha, then
/// the first pricing tried); `None` for an empty curve.
pub fn best_of(curve: &[(f64, DefaultCost, f64)]) -> Option<(f64, DefaultCost, f64)> {
    let mut best: Option<(f64, DefaultCost, f64)> = None;
    for &p in curve {
        if best.is_none_or(|b| p.2 > b.2 + 1e-9 || (p.2 > b.2 - 1e-9 && p.0 > b.0)) {
            best = Some(p);
        }
    }
    best
}
