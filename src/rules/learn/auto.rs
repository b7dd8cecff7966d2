//! Choosing `alpha` by k-fold cross-validation: the examples with positive weight are
//! dealt into `folds` folds (a shuffle seeded by the learner's seed); for an `alpha`, a
//! rule set is learned from all folds but one and scored on the held-out one, and the
//! held-out log-likelihoods are summed over the folds. The search evaluates the coarse
//! grid, then the two values halfway (a factor of 2) on either side of the best, and
//! takes the best value seen (the larger alpha on a tie) to learn from all examples.
//! Binding tables, literal bits, the most specific rule of every example and every
//! outcome fit (valid for a range of alphas) are computed once and shared by all runs.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::logic::{ActionId, Example, Symbols};
use crate::rules::rule_set::{DefaultRule, RuleSet};
use crate::rules::score::{DefaultCost, Score};

use super::bits::Bits;
use super::explain::Explanations;
use super::outcomes::Fits;
use super::params::{LearnParams, LearnReport};
use super::search;
use super::types::{Cand, positive};
use super::workspace::Workspace;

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
}

impl Default for AlphaSearch {
    fn default() -> Self {
        AlphaSearch {
            grid: vec![1.0, 4.0, 16.0, 64.0],
            refine: true,
            folds: 3,
            costs: vec![DefaultCost::Fitted, DefaultCost::Prada],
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
    let mut sels: Vec<AlphaSelection<'_>> = sets
        .iter()
        .map(|&(a, w)| AlphaSelection::new(examples, w, a, symbols, params, search.folds))
        .collect();
    let folds = sels.iter().map(|s| s.folds()).max().unwrap_or(0);
    let mut curve: Vec<(f64, DefaultCost, f64)> = Vec::new();
    if folds > 0 {
        let mut eval = |a: f64, c: DefaultCost, curve: &mut Vec<(f64, DefaultCost, f64)>| {
            if a.is_finite() && a >= 0.0 && !curve.iter().any(|p| p.0 == a && p.1 == c) {
                let v: f64 = sels.iter_mut().map(|s| s.held_out(a, c)).sum();
                curve.push((a, c, v));
            }
        };
        for &c in &search.costs {
            for &a in &search.grid {
                eval(a, c, &mut curve);
            }
        }
        if search.refine
            && let Some((b, c, _)) = best_of(&curve)
        {
            eval(b / 2.0, c, &mut curve);
            eval(b * 2.0, c, &mut curve);
        }
    }
    let (alpha, default_cost, validation_ll) = match best_of(&curve) {
        Some((a, c, v)) => (a, c, Some(v)),
        None => (params.alpha, params.default_cost, None),
    };
    SharedAlpha {
        reports: sels
            .into_iter()
            .map(|s| s.learn(alpha, default_cost))
            .collect(),
        alpha,
        default_cost,
        validation_ll,
        folds,
        curve,
    }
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

/// One action's examples dealt into folds, with the workspace every run shares: the
/// held-out likelihood of any alpha, then the rule set learned from all examples.
pub struct AlphaSelection<'a> {
    fits: Fits<'a>,
    explained: Explanations,
    w_all: Vec<f64>,
    action: ActionId,
    params: LearnParams,
    folds: Vec<Fold>,
}

/// One fold of the cross-validation.
struct Fold {
    /// The training examples.
    active: Bits,
    /// Their weights (0 for the held-out ones).
    weights: Vec<f64>,
    /// The held-out examples.
    held: Vec<usize>,
}

impl<'a> AlphaSelection<'a> {
    /// Deals `action`'s examples with positive weight into `folds` folds (none when
    /// fewer than two such examples).
    pub fn new(
        examples: &[&'a Example],
        weights: &[f64],
        action: ActionId,
        symbols: &Symbols,
        params: &LearnParams,
        folds: usize,
    ) -> Self {
        let ws = Workspace::of_action(examples, weights, action, symbols, params.score_params());
        let n = ws.n();
        let w_all = ws.w.clone();
        let mut order: Vec<usize> = (0..n).filter(|&i| w_all[i] > 0.0).collect();
        let k = folds.min(order.len());
        let mut sel = AlphaSelection {
            explained: Explanations::new(n),
            fits: Fits::new(ws),
            w_all,
            action,
            params: *params,
            folds: Vec::new(),
        };
        if k < 2 {
            return sel;
        }
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(params.seed ^ 0x0a1f_a5e1));
        let mut fold_of = vec![usize::MAX; n];
        for (j, &i) in order.iter().enumerate() {
            fold_of[i] = j % k;
        }
        for f in 0..k {
            let mut active = positive(&sel.w_all);
            let mut w = sel.w_all.clone();
            let mut held = Vec::new();
            for i in 0..n {
                if fold_of[i] == f {
                    held.push(i);
                    w[i] = 0.0;
                    // Zero weight alone would still let held-out states decide overlaps.
                    active.clear(i);
                }
            }
            sel.folds.push(Fold {
                active,
                weights: w,
                held,
            });
        }
        sel
    }

    /// The number of folds (0: too few examples to cross-validate).
    pub fn folds(&self) -> usize {
        self.folds.len()
    }

    /// The held-out log-likelihood of `alpha` with the default rule's examples priced
    /// by `cost`, summed over the folds.
    pub fn held_out(&mut self, alpha: f64, cost: DefaultCost) -> f64 {
        let n = self.fits.ws.n();
        self.fits.ws.params.default_cost = cost;
        let mut total = 0.0;
        for fold in &self.folds {
            self.fits
                .ws
                .restart(fold.active.clone(), fold.weights.clone(), alpha);
            let found = search::run(&mut self.fits, &mut self.explained, &self.params);
            let mut covered = Bits::zeros(n);
            for c in &found.rules {
                covered.or_with(&c.cov);
            }
            let (default, _) = self.fits.ws.default_fit(&covered);
            let held = &fold.held;
            total += held_out_ll(
                &mut self.fits.ws,
                &found.rules,
                default,
                held,
                &self.w_all,
                self.action,
            );
        }
        total
    }

    /// The rule set learned from all examples with `alpha` and `cost`.
    pub fn learn(mut self, alpha: f64, cost: DefaultCost) -> LearnReport {
        self.fits.ws.params.default_cost = cost;
        self.fits
            .ws
            .restart(positive(&self.w_all), self.w_all, alpha);
        search::learn(
            &mut self.fits,
            &mut self.explained,
            self.action,
            &self.params,
        )
    }
}

/// The weighted log-likelihood of the `held` examples under the candidates (unique
/// coverage, else the default rule), each probability at least `p_min^2`.
fn held_out_ll(
    ws: &mut Workspace<'_>,
    rules: &[Cand],
    default: DefaultRule,
    held: &[usize],
    w: &[f64],
    action: ActionId,
) -> f64 {
    let p_min = ws.params.p_min;
    let covs: Vec<Bits> = rules
        .iter()
        .map(|c| ws.coverage_all(c.t, &c.context))
        .collect();
    let built: Vec<_> = rules.iter().map(|c| c.to_rule(action, ws.arity)).collect();
    let mut ll = 0.0;
    for &i in held {
        if w[i] <= 0.0 {
            continue;
        }
        let mut hit = None;
        let mut count = 0;
        for (j, cov) in covs.iter().enumerate() {
            if cov.get(i) {
                count += 1;
                hit = Some(j);
            }
        }
        let ex = ws.exs[i];
        let lik = match (count, hit) {
            (1, Some(j)) => {
                let sub = ws.table(rules[j].t).sub(i);
                built[j].likelihood(ex, sub, p_min, ws.params.semantics)
            }
            _ => default.likelihood(ex, p_min),
        };
        ll += w[i] * lik.max(p_min * p_min).ln();
    }
    ll
}
