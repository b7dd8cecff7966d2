//! Pricing one added or removed example without relearning (CAPEL's assignment step,
//! paper Eq. 7): a learned rule set indexed by which rule covers which example, and the
//! best of a few local edits: keep the rules and refit, re-induce the covering rule's
//! outcomes (new or dropped outcome), add a most specific rule for the example, or drop
//! one context literal of a rule so that it covers the example.

use crate::logic::{Example, ObjId, Substitution, Symbols};
use crate::rules::rule::Rule;
use crate::rules::rule_set::{Coverage, DefaultRule, RuleSet};

use super::outcomes::induce_rows;
use super::{LearnParams, explain_example};

/// The edit that gives the best score.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Rules and outcomes unchanged, probabilities refitted.
    Refit,
    /// The covering rule's outcomes re-induced (an outcome added or dropped).
    Outcomes { rule: usize },
    /// A new, most specific rule for the added example.
    NewRule(Box<Rule>),
    /// Rule `rule` without context literal `literal` (which then covers the example).
    DropLiteral { rule: usize, literal: usize },
    /// The removed example was the only one rule `rule` covered: the rule goes.
    DropRule { rule: usize },
}

/// A rule set together with the weighted examples it explains.
pub struct Fitted<'a> {
    pub rule_set: RuleSet,
    examples: Vec<&'a Example>,
    weights: Vec<f64>,
    /// Per rule: the examples it uniquely covers, with their substitutions.
    covered: Vec<Vec<(usize, Substitution)>>,
    rule_ll: Vec<f64>,
    default_void: f64,
    default_changed: f64,
    symbols: &'a Symbols,
    params: LearnParams,
}

fn rows<'e>(
    examples: &[&'e Example],
    weights: &[f64],
    cov: &'e [(usize, Substitution)],
) -> Vec<(&'e Example, &'e [ObjId], f64)> {
    cov.iter()
        .map(|(i, s)| (examples[*i], s.objects(), weights[*i]))
        .collect()
}

fn ll_of(rule: &Rule, rows: &[(&Example, &[ObjId], f64)], p_min: f64) -> f64 {
    rows.iter()
        .filter(|r| r.2 > 0.0)
        .map(|(e, s, w)| w * rule.likelihood(e, s, p_min).ln())
        .sum()
}

impl<'a> Fitted<'a> {
    /// Indexes `rule_set` on weighted examples (of its action; others are ignored).
    pub fn new(
        rule_set: RuleSet,
        examples: &[&'a Example],
        weights: &[f64],
        symbols: &'a Symbols,
        params: LearnParams,
    ) -> Self {
        let mut f = Fitted {
            covered: vec![Vec::new(); rule_set.rules.len()],
            rule_ll: vec![0.0; rule_set.rules.len()],
            rule_set,
            examples: Vec::new(),
            weights: Vec::new(),
            default_void: 0.0,
            default_changed: 0.0,
            symbols,
            params,
        };
        for (i, ex) in examples.iter().enumerate() {
            if ex.action != f.rule_set.action {
                continue;
            }
            let w = weights.get(i).copied().unwrap_or(1.0).max(0.0);
            let k = f.examples.len();
            f.examples.push(ex);
            f.weights.push(w);
            match f.rule_set.coverage(ex) {
                Coverage::Rule { index, sub } => f.covered[index].push((k, sub)),
                Coverage::Default if ex.is_void() => f.default_void += w,
                Coverage::Default => f.default_changed += w,
            }
        }
        for j in 0..f.rule_set.rules.len() {
            let r = rows(&f.examples, &f.weights, &f.covered[j]);
            f.rule_ll[j] = ll_of(&f.rule_set.rules[j], &r, f.params.p_min);
        }
        f
    }

    fn default_ll(&self, void: f64, changed: f64) -> f64 {
        let p = self.params.p_min;
        DefaultRule::fit(void, changed, p).log_likelihood(void, changed, p)
    }

    fn penalty(&self, literals: usize) -> f64 {
        self.params.alpha * literals as f64
    }

    /// The score of the rule set as it stands (probabilities as given).
    pub fn score(&self) -> f64 {
        let p = self.params.p_min;
        let d = &self.rule_set.default;
        let dll = if self.default_void > 0.0 {
            self.default_void * (d.no_change + d.noise * p).ln()
        } else {
            0.0
        } + if self.default_changed > 0.0 {
            self.default_changed * (d.noise * p).ln()
        } else {
            0.0
        };
        self.rule_ll.iter().sum::<f64>() + dll - self.penalty(self.rule_set.literal_count())
    }

    fn rest_ll(&self, except: usize) -> f64 {
        self.rule_ll
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != except)
            .map(|(_, l)| l)
            .sum()
    }

    /// The best score after adding `ex` with weight `w`, and the edit reaching it.
    pub fn score_with(&self, ex: &Example, w: f64) -> (f64, Edit) {
        let p = self.params.p_min;
        let lits = self.rule_set.literal_count();
        let all_rules: f64 = self.rule_ll.iter().sum();
        let base_default = self.default_ll(self.default_void, self.default_changed);
        let mut best: (f64, Edit);
        match self.rule_set.coverage(ex) {
            Coverage::Rule { index, sub } => {
                let mut r = rows(&self.examples, &self.weights, &self.covered[index]);
                r.push((ex, sub.objects(), w));
                let mut refit = self.rule_set.rules[index].clone();
                refit.refit(&r, p);
                let rest = self.rest_ll(index) + base_default - self.penalty(lits);
                best = (rest + ll_of(&refit, &r, p), Edit::Refit);
                let induced = induce_rows(&r, &self.params.score_params()).ll;
                if rest + induced > best.0 {
                    best = (rest + induced, Edit::Outcomes { rule: index });
                }
            }
            Coverage::Default => {
                let (v, c) = if ex.is_void() { (w, 0.0) } else { (0.0, w) };
                let d = self.default_ll(self.default_void + v, self.default_changed + c);
                best = (all_rules + d - self.penalty(lits), Edit::Refit);
                if let Some(s) = self.new_rule(ex, w)
                    && s.0 > best.0
                {
                    best = s;
                }
                if let Some(s) = self.drop_literal(ex, w)
                    && s.0 > best.0
                {
                    best = s;
                }
            }
        }
        best
    }

    /// A most specific rule for `ex`, priced when it covers no example another rule
    /// covers (it then takes `ex` and the default examples it matches).
    fn new_rule(&self, ex: &Example, w: f64) -> Option<(f64, Edit)> {
        let mut rule = explain_example(ex, self.symbols, &self.params);
        let sub = rule.bind(ex)?;
        let mut taken: Vec<(usize, Substitution)> = Vec::new();
        for (i, e) in self.examples.iter().enumerate() {
            if let Some(s) = rule.bind(e) {
                if self.covered.iter().any(|c| c.iter().any(|(k, _)| *k == i)) {
                    return None;
                }
                taken.push((i, s));
            }
        }
        let mut r = rows(&self.examples, &self.weights, &taken);
        r.push((ex, sub.objects(), w));
        let fit = induce_rows(&r, &self.params.score_params());
        rule.outcomes = fit.outcomes;
        rule.noise = fit.noise;
        let (mut v, mut c) = (self.default_void, self.default_changed);
        for (i, _) in &taken {
            if self.examples[*i].is_void() {
                v -= self.weights[*i];
            } else {
                c -= self.weights[*i];
            }
        }
        let lits = self.rule_set.literal_count() + rule.literal_count();
        let s = self.rule_ll.iter().sum::<f64>() + fit.ll + self.default_ll(v.max(0.0), c.max(0.0))
            - self.penalty(lits);
        Some((s, Edit::NewRule(Box::new(rule))))
    }

    /// Each rule without one context literal, when that makes it cover `ex` and no
    /// example of another rule; the rule's outcomes are re-induced.
    fn drop_literal(&self, ex: &Example, w: f64) -> Option<(f64, Edit)> {
        let mut best: Option<(f64, Edit)> = None;
        let lits = self.rule_set.literal_count().saturating_sub(1);
        for (j, rule) in self.rule_set.rules.iter().enumerate() {
            'lits: for l in 0..rule.context.len() {
                let mut cand = rule.clone();
                cand.context.remove(l);
                let Some(sub) = cand.bind(ex) else { continue };
                let mut taken = self.covered[j].clone();
                let (mut v, mut c) = (self.default_void, self.default_changed);
                for (i, e) in self.examples.iter().enumerate() {
                    if taken.iter().any(|(k, _)| *k == i) {
                        continue;
                    }
                    if let Some(s) = cand.bind(e) {
                        if self
                            .covered
                            .iter()
                            .any(|cv| cv.iter().any(|(k, _)| *k == i))
                        {
                            continue 'lits;
                        }
                        if e.is_void() {
                            v -= self.weights[i];
                        } else {
                            c -= self.weights[i];
                        }
                        taken.push((i, s));
                    }
                }
                let mut r = rows(&self.examples, &self.weights, &taken);
                r.push((ex, sub.objects(), w));
                let fit = induce_rows(&r, &self.params.score_params());
                let s = self.rest_ll(j) + fit.ll + self.default_ll(v.max(0.0), c.max(0.0))
                    - self.penalty(lits);
                if best.as_ref().is_none_or(|b| s > b.0) {
                    best = Some((
                        s,
                        Edit::DropLiteral {
                            rule: j,
                            literal: l,
                        },
                    ));
                }
            }
        }
        best
    }

    /// The best score after removing the `i`-th indexed example, and the edit.
    pub fn score_without(&self, i: usize) -> (f64, Edit) {
        let p = self.params.p_min;
        let lits = self.rule_set.literal_count();
        let Some(ex) = self.examples.get(i) else {
            return (self.score(), Edit::Refit);
        };
        let w = self.weights[i];
        let base_default = self.default_ll(self.default_void, self.default_changed);
        for (j, cov) in self.covered.iter().enumerate() {
            if !cov.iter().any(|(k, _)| *k == i) {
                continue;
            }
            let kept: Vec<(usize, Substitution)> =
                cov.iter().filter(|(k, _)| *k != i).cloned().collect();
            let rest = self.rest_ll(j) + base_default;
            if kept.is_empty() {
                let s = rest - self.penalty(lits - self.rule_set.rules[j].literal_count());
                return (s, Edit::DropRule { rule: j });
            }
            let r = rows(&self.examples, &self.weights, &kept);
            let mut refit = self.rule_set.rules[j].clone();
            refit.refit(&r, p);
            let mut best = (
                rest + ll_of(&refit, &r, p) - self.penalty(lits),
                Edit::Refit,
            );
            let induced = induce_rows(&r, &self.params.score_params()).ll - self.penalty(lits);
            if rest + induced > best.0 {
                best = (rest + induced, Edit::Outcomes { rule: j });
            }
            return best;
        }
        let (v, c) = if ex.is_void() {
            (self.default_void - w, self.default_changed)
        } else {
            (self.default_void, self.default_changed - w)
        };
        let all: f64 = self.rule_ll.iter().sum();
        (
            all + self.default_ll(v.max(0.0), c.max(0.0)) - self.penalty(lits),
            Edit::Refit,
        )
    }
}
