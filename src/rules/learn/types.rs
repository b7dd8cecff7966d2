//! The learner's shared vocabulary, below every other step: a rule's key, its fitted
//! outcomes ([`Fit`]), a candidate rule ([`Cand`]), the hash map of the caches, and the
//! lifting of an example's change and of variable tuples.

use std::rc::Rc;

use crate::logic::{ActionId, Example, Lit, ObjId};
use crate::rules::outcome::Outcome;
use crate::rules::rule::Rule;

use super::bits::Bits;

pub(crate) use crate::fx::FxMap;

/// A rule's deictic restrictions and context: what tells rules of one action apart.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct RuleKey {
    /// The deictic references' restrictions.
    pub refs: Vec<Vec<Lit>>,
    /// The context literals, sorted.
    pub context: Vec<Lit>,
}

/// The outcomes of one candidate rule, fitted to the examples it covers.
#[derive(Clone, Debug)]
pub(crate) struct Fit {
    /// The outcomes with positive probability, sorted by their changes.
    pub outcomes: Vec<Outcome>,
    /// The noise probability.
    pub noise: f64,
    /// The weighted log-likelihood of the covered examples.
    pub ll: f64,
    /// Weight of the covered examples without a change.
    pub void: f64,
    /// Weight of the covered examples with a change.
    pub changed: f64,
    /// The penalties `alpha` for which outcome induction returns this same fit.
    pub alpha_range: (f64, f64),
}

impl Fit {
    /// Literals in the outcomes (charged by the rule-set score).
    pub fn literal_count(&self) -> usize {
        self.outcomes.iter().map(|o| o.changes.len()).sum()
    }
}

/// A candidate rule: references, context, what it covers and its fitted outcomes.
#[derive(Clone, Debug)]
pub(crate) struct Cand {
    /// The binding table of `refs` in the workspace.
    pub t: usize,
    /// The deictic references' restrictions.
    pub refs: Vec<Vec<Lit>>,
    /// The context literals, sorted.
    pub context: Vec<Lit>,
    /// The active examples the rule covers.
    pub cov: Bits,
    /// The outcomes fitted to `cov`.
    pub fit: Rc<Fit>,
}

impl Cand {
    /// Context, restriction and outcome literals: what the penalty charges.
    pub fn literal_count(&self) -> usize {
        self.context.len()
            + self.refs.iter().map(Vec::len).sum::<usize>()
            + self.fit.literal_count()
    }

    /// The candidate as a rule of `action`.
    pub fn to_rule(&self, action: ActionId, arity: usize) -> Rule {
        let mut rule = Rule::new(action, arity, self.refs.clone(), self.context.clone());
        rule.outcomes = self.fit.outcomes.clone();
        rule.noise = self.fit.noise;
        rule
    }

    /// The number of variables: the action's `arity` arguments and one per reference.
    pub fn nvars(&self, arity: usize) -> usize {
        arity + self.refs.len()
    }

    /// The rule's references and context.
    pub fn key(&self) -> RuleKey {
        RuleKey {
            refs: self.refs.clone(),
            context: self.context.clone(),
        }
    }
}

/// Class per example: examples with equal before-states, arguments and objects share
/// one (numbered in order of first appearance), and every rule binds and covers them
/// alike.
pub fn before_classes<'e>(examples: impl IntoIterator<Item = &'e Example>) -> Vec<usize> {
    first_appearance(examples, |ex| (&ex.before, &ex.args, &ex.objects))
}

/// Examples with equal before-state, arguments and after-state share a number, in order
/// of first appearance: equal examples, which every rule set explains alike.
pub fn distinct_examples<'e>(examples: impl IntoIterator<Item = &'e Example>) -> Vec<usize> {
    first_appearance(examples, |ex| (&ex.before, &ex.after, &ex.args))
}

/// A number per item: items of equal `key` share one, numbered in order of first
/// appearance.
fn first_appearance<T, K: std::hash::Hash + Eq>(
    items: impl IntoIterator<Item = T>,
    key: impl Fn(T) -> K,
) -> Vec<usize> {
    let mut index: FxMap<K, usize> = FxMap::default();
    items
        .into_iter()
        .map(|item| {
            let next = index.len();
            *index.entry(key(item)).or_insert(next)
        })
        .collect()
}

/// The change of `ex` in terms of `sub`'s variables, sorted; `None` when it touches an
/// object `sub` does not bind (then only noise explains it).
pub fn lifted_change(ex: &Example, sub: &[ObjId]) -> Option<Vec<Lit>> {
    let mut out = Vec::with_capacity(ex.added.len() + ex.removed.len());
    for &a in &ex.added {
        out.push(Lit::lift(a, true, sub)?);
    }
    for &a in &ex.removed {
        out.push(Lit::lift(a, false, sub)?);
    }
    out.sort_unstable();
    Some(out)
}

/// The examples with positive weight: the only ones rules are learned from (a weight-0
/// example takes no part in coverage and overlap either).
pub(crate) fn positive(w: &[f64]) -> Bits {
    let mut b = Bits::zeros(w.len());
    for (i, &x) in w.iter().enumerate() {
        if x > 0.0 {
            b.set(i);
        }
    }
    b
}

/// All `arity`-tuples of distinct variables below `nvars`.
pub(crate) fn tuples(nvars: usize, arity: usize) -> Vec<Vec<u8>> {
    let mut out = vec![Vec::new()];
    for _ in 0..arity {
        let mut next = Vec::new();
        for t in &out {
            for v in 0..nvars as u8 {
                if !t.contains(&v) {
                    let mut t2 = t.clone();
                    t2.push(v);
                    next.push(t2);
                }
            }
        }
        out = next;
    }
    out
}
