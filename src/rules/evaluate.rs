//! Scoring a model on experiences (`capel score`), with Pasula et al.'s semantics:
//! `P(s' | s, a)` is the sum of the probabilities of the covering rule's outcomes that
//! turn `s` into `s'`, plus `p_noise * p_min`; an experience covered by no rule or by
//! several falls to the default rule. Reported per action: the total and mean
//! log-likelihood, the penalty `alpha * (context + restriction + outcome literals)`
//! (libPRADA's count), how many experiences get a probability below `p_min` or 0, and
//! the share the default rule takes. The numbers are those of the independent scorer
//! `nid_score.py` (peer-push), option for option.

use serde::Serialize;

use crate::logic::{ActionId, Binding, Example, Symbols};

use super::rule_set::{Coverage, RuleSet};

/// How experiences left to the default rule are priced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DefaultPricing {
    /// By the default rule's own outcomes: `p_no_change` (if nothing changed) plus
    /// `p_noise * p_min` (Pasula et al.'s semantics, and capel's).
    #[default]
    Model,
    /// As libPRADA's learner does: `p_no_change * 100 * p_min_default` when nothing
    /// changed, else `p_noise * p_min_default`.
    Prada,
}

impl DefaultPricing {
    /// The pricing named `s` (`model` or `pasula`, `prada`).
    pub fn parse(s: &str) -> Option<DefaultPricing> {
        match s {
            "model" | "pasula" => Some(DefaultPricing::Model),
            "prada" => Some(DefaultPricing::Prada),
            _ => None,
        }
    }
}

/// Scoring options (`nid_score.py`'s defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalOptions {
    /// Penalty per literal (context, restrictions and outcomes).
    pub alpha: f64,
    /// The probability the noise outcome gives any successor state.
    pub p_min: f64,
    /// How deictic references bind.
    pub binding: Binding,
    /// How the default rule's experiences are priced.
    pub default: DefaultPricing,
    /// `p_min` of the default rule under [`DefaultPricing::Prada`].
    pub p_min_default: f64,
    /// A probability-0 experience counts as this (`None`: `p_min^2`, as if its rule's
    /// noise probability were `p_min`; `Some(0.0)`: minus infinity).
    pub floor: Option<f64>,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            alpha: 0.5,
            p_min: 1e-10,
            binding: Binding::Ordered,
            default: DefaultPricing::Model,
            p_min_default: 1e-11,
            floor: None,
        }
    }
}

/// The score of one action's rule set (or of all together).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ActionScore {
    /// The action's name (`all` for the sums).
    pub action: String,
    /// The experiences scored.
    pub experiences: usize,
    /// `sum_e log max(P(s'_e | s_e, a_e), floor)`.
    pub total_ll: f64,
    /// `total_ll / experiences`.
    pub mean_ll: f64,
    /// The number of rules, the default rule not counted.
    pub rules: usize,
    /// Literals in contexts and deictic restrictions.
    pub context_literals: usize,
    /// Literals in outcomes.
    pub outcome_literals: usize,
    /// `alpha * (context_literals + outcome_literals)`.
    pub penalty: f64,
    /// `total_ll - penalty`.
    pub score: f64,
    /// Experiences given a probability below `p_min` (only noise of a rule whose noise
    /// probability is below 1, or nothing, explains them).
    pub below_p_min: usize,
    /// Experiences given probability 0.
    pub zero: usize,
    /// The fraction of experiences no outcome but noise explains.
    pub noise_only: f64,
    /// The fraction falling to the default rule.
    pub default_share: f64,
}

/// Per action in model order (actions of the experiences the model lacks after them),
/// and the sums over all.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelScore {
    /// The penalty per literal used.
    pub alpha: f64,
    /// The noise probability scale used.
    pub p_min: f64,
    /// One score per action.
    pub actions: Vec<ActionScore>,
    /// The sums over all actions.
    pub total: ActionScore,
}

#[derive(Default)]
struct Acc {
    n: usize,
    ll: f64,
    below: usize,
    zero: usize,
    noise_only: usize,
    default: usize,
}

impl Acc {
    fn finish(&self, action: String, rs: Option<&RuleSet>, alpha: f64) -> ActionScore {
        let rules = rs.map_or(0, |r| r.rules.len());
        let ctx = rs.map_or(0, RuleSet::literal_count);
        let out = rs.map_or(0, |r| {
            r.rules
                .iter()
                .map(super::rule::Rule::outcome_literal_count)
                .sum()
        });
        let penalty = alpha * (ctx + out) as f64;
        let frac = |k: usize| {
            if self.n == 0 {
                0.0
            } else {
                k as f64 / self.n as f64
            }
        };
        ActionScore {
            action,
            experiences: self.n,
            total_ll: self.ll,
            mean_ll: if self.n == 0 {
                0.0
            } else {
                self.ll / self.n as f64
            },
            rules,
            context_literals: ctx,
            outcome_literals: out,
            penalty,
            score: self.ll - penalty,
            below_p_min: self.below,
            zero: self.zero,
            noise_only: frac(self.noise_only),
            default_share: frac(self.default),
        }
    }
}

/// The probability `rs` (or, without a rule set, a default rule that predicts no
/// change with certainty) gives `ex`, and whether an outcome other than noise explains
/// it and whether the default rule took it.
pub fn experience_likelihood(
    rs: Option<&RuleSet>,
    ex: &Example,
    opts: &EvalOptions,
) -> (f64, bool, bool) {
    let covered = rs.map_or(Coverage::Default { ambiguous: false }, |r| {
        r.coverage_with(ex, opts.binding)
    });
    match (covered, rs) {
        (Coverage::Rule { index, sub }, Some(r)) => {
            let rule = &r.rules[index];
            let explained = rule
                .outcomes
                .iter()
                .any(|o| o.probability > 0.0 && o.explains(ex, sub.objects(), r.semantics));
            let lik = rule.likelihood(ex, sub.objects(), opts.p_min, r.semantics);
            (lik, explained, false)
        }
        _ => {
            let (no_change, noise) =
                rs.map_or((1.0, 0.0), |r| (r.default.no_change, r.default.noise));
            match opts.default {
                DefaultPricing::Prada => {
                    let lik = if ex.is_void() {
                        no_change * 100.0 * opts.p_min_default
                    } else {
                        noise * opts.p_min_default
                    };
                    (lik, false, true)
                }
                DefaultPricing::Model => {
                    let p = if ex.is_void() { no_change } else { 0.0 };
                    (p + noise * opts.p_min, p > 0.0, true)
                }
            }
        }
    }
}

/// Scores rule sets on experiences. Each experience is predicted by the rule set of its
/// action symbol; one the model has no rule set for counts as predicted by a default
/// rule that says "no change" with probability 1 (as `nid_score.py` does).
pub fn score_model(
    rule_sets: &[RuleSet],
    examples: &[&Example],
    symbols: &Symbols,
    opts: &EvalOptions,
) -> ModelScore {
    let floor = opts.floor.unwrap_or(opts.p_min * opts.p_min);
    let mut order: Vec<ActionId> = rule_sets.iter().map(|r| r.action).collect();
    for ex in examples {
        if !order.contains(&ex.action) {
            order.push(ex.action);
        }
    }
    let mut accs: Vec<Acc> = order.iter().map(|_| Acc::default()).collect();
    let mut all = Acc::default();
    for ex in examples {
        let Some(k) = order.iter().position(|&a| a == ex.action) else {
            continue;
        };
        let rs = rule_sets.iter().find(|r| r.action == ex.action);
        let (lik, explained, default) = experience_likelihood(rs, ex, opts);
        let ll = lik.max(floor).ln();
        for acc in [&mut accs[k], &mut all] {
            acc.n += 1;
            acc.ll += ll;
            acc.below += usize::from(lik < opts.p_min);
            acc.zero += usize::from(lik <= 0.0);
            acc.noise_only += usize::from(!explained);
            acc.default += usize::from(default);
        }
    }
    let actions: Vec<ActionScore> = order
        .iter()
        .zip(&accs)
        .map(|(&a, acc)| {
            let rs = rule_sets.iter().find(|r| r.action == a);
            acc.finish(symbols.action_name(a).to_string(), rs, opts.alpha)
        })
        .collect();
    let mut total = all.finish("all".to_string(), None, opts.alpha);
    total.rules = actions.iter().map(|a| a.rules).sum();
    total.context_literals = actions.iter().map(|a| a.context_literals).sum();
    total.outcome_literals = actions.iter().map(|a| a.outcome_literals).sum();
    total.penalty = opts.alpha * (total.context_literals + total.outcome_literals) as f64;
    total.score = total.total_ll - total.penalty;
    ModelScore {
        alpha: opts.alpha,
        p_min: opts.p_min,
        actions,
        total,
    }
}
