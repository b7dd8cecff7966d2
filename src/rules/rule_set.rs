//! A rule set for one action symbol: its rules and the default rule, which takes every
//! example that no rule, or more than one, covers (unique coverage).

use crate::logic::{ActionId, Binding, Example, ObjId, Semantics, Substitution};

use super::rule::Rule;
use super::score::{DefaultCost, NOISE_FLOOR, Score, ScoreParams};

/// The default rule predicts no change (`no_change`) or noise (`noise`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultRule {
    /// The probability of no change.
    pub no_change: f64,
    /// The probability of noise.
    pub noise: f64,
}

impl Default for DefaultRule {
    fn default() -> Self {
        DefaultRule {
            no_change: 1.0,
            noise: 0.0,
        }
    }
}

impl DefaultRule {
    /// The probability of `ex`'s successor state, noise giving `p_min`.
    pub fn likelihood(&self, ex: &Example, p_min: f64) -> f64 {
        let no_change = if ex.is_void() { self.no_change } else { 0.0 };
        no_change + self.noise * p_min
    }

    /// The maximum-likelihood fit to `void` weight of unchanged examples and `changed`
    /// weight of the others with noise at least [`NOISE_FLOOR`].
    pub fn fit(void: f64, changed: f64, p_min: f64) -> Self {
        Self::fit_floor(void, changed, p_min, NOISE_FLOOR)
    }

    /// The maximum-likelihood fit with noise at least `floor`:
    /// `p = (W_v (1 - m) - W_c m) / ((1 - m) W)`, clamped to `[0, 1 - floor]` (the
    /// log-likelihood is concave in `p`, so the clamped value is the constrained optimum).
    pub fn fit_floor(void: f64, changed: f64, p_min: f64, floor: f64) -> Self {
        let total = void + changed;
        let cap = (1.0 - floor).clamp(0.0, 1.0);
        if total <= 0.0 || p_min >= 1.0 {
            return DefaultRule {
                no_change: cap,
                noise: 1.0 - cap,
            };
        }
        let p =
            ((void * (1.0 - p_min) - changed * p_min) / ((1.0 - p_min) * total)).clamp(0.0, cap);
        DefaultRule {
            no_change: p,
            noise: 1.0 - p,
        }
    }

    /// The default rule the learner fits to `void` and `changed` weight, and what its
    /// examples cost in the learner's score (see [`DefaultCost`]).
    pub fn fit_priced(void: f64, changed: f64, params: &ScoreParams) -> (Self, f64) {
        let p_min = params.p_min;
        match params.default_cost {
            DefaultCost::Fitted => {
                let d = Self::fit_floor(void, changed, p_min, params.noise_floor);
                (d, d.log_likelihood(void, changed, p_min))
            }
            DefaultCost::Prada => {
                let total = void + changed;
                let cap = (1.0 - params.noise_floor).clamp(0.0, 1.0);
                let p = if total > 0.0 {
                    (void / total).clamp(0.0, cap)
                } else {
                    cap
                };
                let m = p_min / 10.0;
                let mut ll = 0.0;
                if void > 0.0 {
                    ll += void * (p * 100.0 * m).ln();
                }
                if changed > 0.0 {
                    ll += changed * ((1.0 - p) * m).ln();
                }
                (
                    DefaultRule {
                        no_change: p,
                        noise: 1.0 - p,
                    },
                    ll,
                )
            }
        }
    }

    /// The weighted log-likelihood of a fit to `void` and `changed` weights.
    pub fn log_likelihood(&self, void: f64, changed: f64, p_min: f64) -> f64 {
        let mut ll = 0.0;
        if void > 0.0 {
            ll += void * (self.no_change + self.noise * p_min).ln();
        }
        if changed > 0.0 {
            ll += changed * (self.noise * p_min).ln();
        }
        ll
    }
}

/// How many of the experiences a rule set was learned from each outcome explains.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Support {
    /// Per rule: per outcome (in the rule's order), then the noise outcome (the covered
    /// experiences no outcome explains).
    pub rules: Vec<Vec<u64>>,
    /// The default rule: its unchanged experiences, then its changed ones.
    pub default: [u64; 2],
}

/// Which rule predicts an example.
#[derive(Clone, Debug, PartialEq)]
pub enum Coverage {
    /// Exactly one rule covers it, under this substitution.
    Rule {
        /// The rule's number.
        index: usize,
        /// The substitution it covers the example under.
        sub: Substitution,
    },
    /// The default rule: no rule covers it, or several do (`ambiguous`).
    Default {
        /// Whether several rules cover it.
        ambiguous: bool,
    },
}

/// One action's rules and default rule (Pasula et al.'s NID rule set).
#[derive(Clone, Debug, PartialEq)]
pub struct RuleSet {
    /// The action.
    pub action: ActionId,
    /// The rules; an example several cover falls to the default rule.
    pub rules: Vec<Rule>,
    /// What predicts the examples no rule, or several, cover.
    pub default: DefaultRule,
    /// What the outcomes mean: the model's `:coverage`.
    pub semantics: Semantics,
}

impl RuleSet {
    /// Only the default rule.
    pub fn new(action: ActionId) -> Self {
        RuleSet {
            action,
            rules: Vec::new(),
            default: DefaultRule::default(),
            semantics: Semantics::default(),
        }
    }

    /// The rule that uniquely covers `ex`, or the default rule.
    pub fn coverage(&self, ex: &Example) -> Coverage {
        self.coverage_with(ex, Binding::Ordered)
    }

    /// [`RuleSet::coverage`] under either semantics of deictic references.
    pub fn coverage_with(&self, ex: &Example, binding: Binding) -> Coverage {
        let mut found = None;
        for (index, rule) in self.rules.iter().enumerate() {
            if let Some(sub) = rule.bind_with(ex, binding) {
                if found.is_some() {
                    return Coverage::Default { ambiguous: true };
                }
                found = Some(Coverage::Rule { index, sub });
            }
        }
        found.unwrap_or(Coverage::Default { ambiguous: false })
    }

    /// `P(s' | s, a)` under the covering rule (or the default rule).
    pub fn likelihood(&self, ex: &Example, p_min: f64) -> f64 {
        self.likelihood_covered(ex, &self.coverage(ex), p_min)
    }

    /// [`RuleSet::likelihood`] of `ex`, whose [`RuleSet::coverage`] is `coverage` (it
    /// depends on the before-state, arguments and objects alone: examples that share
    /// them can share it).
    pub fn likelihood_covered(&self, ex: &Example, coverage: &Coverage, p_min: f64) -> f64 {
        match coverage {
            Coverage::Rule { index, sub } => {
                self.rules[*index].likelihood(ex, sub.objects(), p_min, self.semantics)
            }
            Coverage::Default { .. } => self.default.likelihood(ex, p_min),
        }
    }

    /// One example's (unweighted) contribution to the log-likelihood.
    pub fn log_likelihood(&self, ex: &Example, p_min: f64) -> f64 {
        self.likelihood(ex, p_min).ln()
    }

    /// The support of every outcome on `examples` with positive `weights` (examples of
    /// other actions skipped): how many experiences each explains.
    pub fn support(&self, examples: &[&Example], weights: &[f64]) -> Support {
        self.support_covered(examples, weights, |i| self.coverage(examples[i]))
    }

    /// [`RuleSet::support`] with `coverage(i)` the [`RuleSet::coverage`] of
    /// `examples[i]`, asked only for the examples counted.
    pub fn support_covered(
        &self,
        examples: &[&Example],
        weights: &[f64],
        mut coverage: impl FnMut(usize) -> Coverage,
    ) -> Support {
        let mut out = Support {
            rules: self
                .rules
                .iter()
                .map(|r| vec![0; r.outcomes.len() + 1])
                .collect(),
            default: [0; 2],
        };
        for (i, (ex, &w)) in examples.iter().zip(weights).enumerate() {
            if ex.action != self.action || w <= 0.0 {
                continue;
            }
            match coverage(i) {
                Coverage::Rule { index, sub } => {
                    let rule = &self.rules[index];
                    let counts = &mut out.rules[index];
                    let mut any = false;
                    for (j, o) in rule.outcomes.iter().enumerate() {
                        if o.explains(ex, sub.objects(), self.semantics) {
                            counts[j] += 1;
                            any = true;
                        }
                    }
                    if !any {
                        counts[rule.outcomes.len()] += 1;
                    }
                }
                Coverage::Default { .. } => out.default[usize::from(!ex.is_void())] += 1,
            }
        }
        out
    }

    /// The PEN term: literals in every context and deictic restriction.
    pub fn literal_count(&self) -> usize {
        self.rules.iter().map(Rule::literal_count).sum()
    }

    /// Literals in every outcome (noise excluded).
    pub fn outcome_literal_count(&self) -> usize {
        self.rules.iter().map(Rule::outcome_literal_count).sum()
    }

    /// The learner's score on weighted examples (`weights[i]` for `examples[i]`;
    /// examples of other actions are skipped): the default rule's examples priced as
    /// `params.default_cost` says, every context, restriction and outcome literal
    /// charged `alpha`.
    pub fn score(&self, examples: &[&Example], weights: &[f64], params: &ScoreParams) -> Score {
        let mut ll = 0.0;
        let (mut void, mut changed) = (0.0, 0.0);
        for (ex, &w) in examples.iter().zip(weights) {
            if ex.action != self.action || w <= 0.0 {
                continue;
            }
            match self.coverage(ex) {
                Coverage::Rule { index, sub } => {
                    ll += w * self.rules[index]
                        .likelihood(ex, sub.objects(), params.p_min, self.semantics)
                        .ln();
                }
                Coverage::Default { .. } if ex.is_void() => void += w,
                Coverage::Default { .. } => changed += w,
            }
        }
        ll += match params.default_cost {
            DefaultCost::Fitted => self.default.log_likelihood(void, changed, params.p_min),
            DefaultCost::Prada => {
                let m = params.p_min / 10.0;
                let mut d = 0.0;
                if void > 0.0 {
                    d += void * (self.default.no_change * 100.0 * m).ln();
                }
                if changed > 0.0 {
                    d += changed * (self.default.noise * m).ln();
                }
                d
            }
        };
        Score::new(
            ll,
            self.literal_count() + self.outcome_literal_count(),
            params.alpha,
        )
    }

    /// Refits every probability (rules and default) to weighted examples under unique
    /// coverage, keeping the outcomes.
    pub fn refit(&mut self, examples: &[&Example], weights: &[f64], p_min: f64) {
        self.refit_with_prior(examples, weights, p_min, 0.0);
    }

    /// [`RuleSet::refit`] with `prior` pseudo-experiences for every outcome, every
    /// rule's noise and both of the default rule's outcomes
    /// ([`Rule::refit_with_prior`]).
    pub fn refit_with_prior(
        &mut self,
        examples: &[&Example],
        weights: &[f64],
        p_min: f64,
        prior: f64,
    ) {
        let coverages: Vec<Option<Coverage>> = examples
            .iter()
            .map(|ex| (ex.action == self.action).then(|| self.coverage(ex)))
            .collect();
        self.refit_with_prior_covered(
            examples,
            weights,
            |i| {
                coverages[i]
                    .clone()
                    .unwrap_or(Coverage::Default { ambiguous: false })
            },
            p_min,
            prior,
        );
    }

    /// [`RuleSet::refit_with_prior`] with `coverage(i)` the [`RuleSet::coverage`] of
    /// `examples[i]` (of this rule set's rules; the probabilities do not matter), asked
    /// only for the examples of its action.
    pub fn refit_with_prior_covered(
        &mut self,
        examples: &[&Example],
        weights: &[f64],
        mut coverage: impl FnMut(usize) -> Coverage,
        p_min: f64,
        prior: f64,
    ) {
        let mut covered: Vec<Vec<(&Example, Substitution, f64)>> =
            vec![Vec::new(); self.rules.len()];
        let (mut void, mut changed) = (0.0, 0.0);
        for (i, (ex, &w)) in examples.iter().zip(weights).enumerate() {
            if ex.action != self.action {
                continue;
            }
            match coverage(i) {
                Coverage::Rule { index, sub } => covered[index].push((ex, sub, w)),
                Coverage::Default { .. } if ex.is_void() => void += w,
                Coverage::Default { .. } => changed += w,
            }
        }
        for (rule, cov) in self.rules.iter_mut().zip(&covered) {
            let items: Vec<(&Example, &[ObjId], f64)> =
                cov.iter().map(|(e, s, w)| (*e, s.objects(), *w)).collect();
            rule.refit_with_prior(&items, p_min, self.semantics, prior);
        }
        self.default = DefaultRule::fit(void + prior, changed + prior, p_min);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::{GroundAtom, Lit, ObjId, PredId, State};
    use crate::rules::outcome::Outcome;

    const HANDLE: PredId = PredId(0);
    const OPEN: PredId = PredId(1);

    fn example(before: &[PredId], after: &[PredId]) -> Example {
        let s = |ps: &[PredId]| {
            State::new(
                ps.iter()
                    .map(|&p| GroundAtom::new(p, &[ObjId(0)]))
                    .collect(),
            )
        };
        Example::new(ActionId(0), vec![ObjId(0)], s(before), s(after))
    }

    fn rule(context: Vec<Lit>, p_open: f64) -> Rule {
        let mut r = Rule::new(ActionId(0), 1, vec![], context);
        r.outcomes = vec![
            Outcome::new(vec![Lit::vars(OPEN, &[0])], p_open),
            Outcome::new(vec![], 0.9 - p_open),
        ];
        r.noise = 0.1;
        r
    }

    #[test]
    fn an_example_covered_twice_falls_to_the_default_rule() {
        let mut rs = RuleSet::new(ActionId(0));
        rs.rules.push(rule(vec![Lit::vars(HANDLE, &[0])], 0.6));
        rs.default = DefaultRule {
            no_change: 0.5,
            noise: 0.5,
        };
        let opened = example(&[HANDLE], &[HANDLE, OPEN]);
        assert!(matches!(
            rs.coverage(&opened),
            Coverage::Rule { index: 0, .. }
        ));
        assert!((rs.likelihood(&opened, 0.01) - (0.6 + 0.1 * 0.01)).abs() < 1e-12);
        rs.rules
            .push(rule(vec![Lit::vars(OPEN, &[0]).negated()], 0.3));
        assert_eq!(rs.coverage(&opened), Coverage::Default { ambiguous: true });
        // The default rule predicts no change, so the change is noise.
        assert!((rs.likelihood(&opened, 0.01) - 0.5 * 0.01).abs() < 1e-12);
    }

    #[test]
    fn the_score_subtracts_alpha_per_literal() {
        let mut rs = RuleSet::new(ActionId(0));
        rs.rules.push(rule(
            vec![Lit::vars(HANDLE, &[0]), Lit::vars(OPEN, &[0]).negated()],
            0.6,
        ));
        let e = example(&[HANDLE], &[HANDLE, OPEN]);
        let s = rs.score(
            &[&e, &e],
            &[1.0, 2.0],
            &ScoreParams {
                alpha: 0.5,
                p_min: 0.01,
                ..ScoreParams::default()
            },
        );
        // Two context literals and one outcome literal.
        assert_eq!(s.literals, 3);
        assert!((s.log_likelihood - 3.0 * (0.6f64 + 0.001).ln()).abs() < 1e-12);
        assert!((s.total - (s.log_likelihood - 1.5)).abs() < 1e-12);
    }

    #[test]
    fn the_default_fit_is_the_exact_maximum() {
        let d = DefaultRule::fit(8.0, 2.0, 0.01);
        let ll = |p: f64| 8.0 * (p + (1.0 - p) * 0.01).ln() + 2.0 * ((1.0 - p) * 0.01).ln();
        let best = d.log_likelihood(8.0, 2.0, 0.01);
        assert!((best - ll(d.no_change)).abs() < 1e-12);
        for p in [d.no_change - 1e-3, d.no_change + 1e-3] {
            assert!(ll(p) < best);
        }
    }
}
