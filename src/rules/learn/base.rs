//! The current rule set, summarised for pricing edits ([`Base`]): the score after
//! removing some rules and adding some costs the size of the added coverage, not a pass
//! over all examples. ExplainExamples' trimming and every search operator price here.

use crate::rules::rule_set::DefaultRule;
use crate::rules::score::ScoreParams;

use super::bits::Bits;
use super::types::{Cand, Fit};
use super::workspace::Workspace;

/// The score of a rule set given as candidates with disjoint coverage.
pub(crate) fn score_of(ws: &Workspace<'_>, rules: &[&Cand]) -> f64 {
    let mut covered = Bits::zeros(ws.n());
    let mut ll = 0.0;
    let mut lits = 0;
    for r in rules {
        covered.or_with(&r.cov);
        ll += r.fit.ll;
        lits += r.literal_count();
    }
    let (_, dll) = ws.default_fit(&covered);
    ll + dll - ws.params.alpha * lits as f64
}

const NO_RULE: u32 = u32::MAX;

/// What one rule of the base contributes to the score.
struct Summary {
    /// The weighted log-likelihood of its examples.
    ll: f64,
    /// Its literals.
    lits: usize,
    /// The weight of its examples without, and with, a change.
    void: f64,
    changed: f64,
}

/// A rule added by an edit, as [`Base::score_with_parts`] prices it.
pub(crate) struct Added<'c> {
    /// What it covers.
    pub cov: &'c Bits,
    /// Its outcomes.
    pub fit: &'c Fit,
    /// Its literals.
    pub lits: usize,
}

/// The current rule set, summarised so that the score of an edit (remove some rules,
/// add some) costs the size of the added coverage instead of a pass over all examples.
pub(crate) struct Base {
    /// The rule covering each example, or [`NO_RULE`].
    owner: Vec<u32>,
    /// Each rule's coverage (a large added coverage meets the rules faster this way).
    covs: Vec<Bits>,
    rules: Vec<Summary>,
    sum_ll: f64,
    sum_lits: usize,
    sum_void: f64,
    sum_changed: f64,
    total_void: f64,
    total_changed: f64,
    params: ScoreParams,
}

impl Base {
    /// The summary of `rules` (disjoint coverages) over the examples of `ws`.
    pub fn new(ws: &Workspace<'_>, rules: &[Cand]) -> Self {
        let mut owner = vec![NO_RULE; ws.n()];
        let mut summary = Vec::with_capacity(rules.len());
        let (mut sum_ll, mut sum_lits, mut sum_void, mut sum_changed) = (0.0, 0, 0.0, 0.0);
        for (j, r) in rules.iter().enumerate() {
            for i in r.cov.iter() {
                owner[i] = j as u32;
            }
            summary.push(Summary {
                ll: r.fit.ll,
                lits: r.literal_count(),
                void: r.fit.void,
                changed: r.fit.changed,
            });
            sum_ll += r.fit.ll;
            sum_lits += r.literal_count();
            sum_void += r.fit.void;
            sum_changed += r.fit.changed;
        }
        let (mut total_void, mut total_changed) = (0.0, 0.0);
        for i in 0..ws.n() {
            if ws.void.get(i) {
                total_void += ws.w[i];
            } else {
                total_changed += ws.w[i];
            }
        }
        Base {
            owner,
            covs: rules.iter().map(|r| r.cov.clone()).collect(),
            rules: summary,
            sum_ll,
            sum_lits,
            sum_void,
            sum_changed,
            total_void,
            total_changed,
            params: ws.params,
        }
    }

    /// The score after removing the rules `remove` and every rule that overlaps an
    /// added one, then adding `add` (whose coverages must be disjoint).
    pub fn score_with(&self, remove: &[usize], add: &[&Cand]) -> f64 {
        let parts: Vec<Added<'_>> = add
            .iter()
            .map(|a| Added {
                cov: &a.cov,
                fit: &a.fit,
                lits: a.literal_count(),
            })
            .collect();
        self.score_with_parts(remove, &parts)
    }

    /// [`Base::score_with`] for added rules given by their parts.
    pub fn score_with_parts(&self, remove: &[usize], add: &[Added<'_>]) -> f64 {
        let mut gone = Marks::new(self.rules.len());
        for &j in remove {
            gone.set(j);
        }
        let (mut ll, mut lits, mut void, mut changed) = (
            self.sum_ll,
            self.sum_lits as f64,
            self.sum_void,
            self.sum_changed,
        );
        for a in add {
            self.mark_overlapped(a.cov, &mut gone);
            ll += a.fit.ll;
            lits += a.lits as f64;
            void += a.fit.void;
            changed += a.fit.changed;
        }
        for (j, r) in self.rules.iter().enumerate() {
            if gone.get(j) {
                ll -= r.ll;
                lits -= r.lits as f64;
                void -= r.void;
                changed -= r.changed;
            }
        }
        let dv = (self.total_void - void).max(0.0);
        let dc = (self.total_changed - changed).max(0.0);
        let (_, dll) = DefaultRule::fit_priced(dv, dc, &self.params);
        ll + dll - self.params.alpha * lits
    }

    /// Marks in `gone` the rules that `cov` overlaps.
    fn mark_overlapped(&self, cov: &Bits, gone: &mut Marks) {
        let words = self.owner.len().div_ceil(64);
        if self.covs.len() * words < cov.count() {
            for (j, c) in self.covs.iter().enumerate() {
                if !gone.get(j) && cov.intersects(c) {
                    gone.set(j);
                }
            }
        } else {
            for i in cov.iter() {
                let o = self.owner[i];
                if o != NO_RULE {
                    gone.set(o as usize);
                }
            }
        }
    }

    /// Which rules `remove` plus the overlap with `add` takes away, as a keep mask.
    pub fn kept(&self, remove: &[usize], add: &[Cand]) -> Vec<bool> {
        let mut keep = vec![true; self.rules.len()];
        for &j in remove {
            keep[j] = false;
        }
        for a in add {
            for i in a.cov.iter() {
                let o = self.owner[i];
                if o != NO_RULE {
                    keep[o as usize] = false;
                }
            }
        }
        keep
    }
}

/// A set of rule numbers: a word for up to 128 rules (no allocation in the search's
/// innermost pricing), a vector beyond.
struct Marks {
    small: u128,
    big: Vec<bool>,
}

impl Marks {
    fn new(n: usize) -> Self {
        Marks {
            small: 0,
            big: if n > 128 { vec![false; n] } else { Vec::new() },
        }
    }

    fn set(&mut self, j: usize) {
        match self.big.get_mut(j) {
            Some(b) => *b = true,
            None => self.small |= 1 << j,
        }
    }

    fn get(&self, j: usize) -> bool {
        match self.big.get(j) {
            Some(&b) => b,
            None => self.small >> j & 1 == 1,
        }
    }
}
