//! One NID rule: an action with variables, deictic references, a context and outcomes
//! plus the noise outcome.

use crate::logic::{
    ActionId, Binding, Example, Lit, ObjId, Substitution, bind, bind_joint, holds_all,
};

use super::fit::{MAX_OUTCOMES, Pattern, fit_mixture};
use super::outcome::Outcome;

/// Variables are numbered in binding order: the action's arguments `0..arity`, then one
/// per deictic reference. A reference's variable ranges over objects not yet bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    pub action: ActionId,
    /// The number of action arguments.
    pub arity: usize,
    /// Deictic reference `i` binds variable `arity + i`; its restriction may mention
    /// it and earlier variables and is tested in the before-state.
    pub deictic: Vec<Vec<Lit>>,
    /// Sorted literals over all bound variables.
    pub context: Vec<Lit>,
    pub outcomes: Vec<Outcome>,
    /// The probability of the noise outcome.
    pub noise: f64,
}

impl Rule {
    /// A rule with no outcome yet (all noise).
    pub fn new(
        action: ActionId,
        arity: usize,
        deictic: Vec<Vec<Lit>>,
        mut context: Vec<Lit>,
    ) -> Self {
        context.sort_unstable();
        context.dedup();
        let deictic = deictic
            .into_iter()
            .map(|mut r| {
                r.sort_unstable();
                r.dedup();
                r
            })
            .collect();
        Rule {
            action,
            arity,
            deictic,
            context,
            outcomes: Vec::new(),
            noise: 1.0,
        }
    }

    /// Variables the rule binds.
    pub fn var_count(&self) -> usize {
        self.arity + self.deictic.len()
    }

    /// Literals in context and restrictions: the rule's share of the PEN term.
    pub fn literal_count(&self) -> usize {
        self.context.len() + self.deictic.iter().map(Vec::len).sum::<usize>()
    }

    /// The substitution under which the rule covers `(s, a)`: the action symbol matches,
    /// every deictic reference picks out exactly one object and the context holds.
    pub fn bind(&self, ex: &Example) -> Option<Substitution> {
        if ex.action != self.action || ex.args.len() != self.arity {
            return None;
        }
        let mut sub = Vec::with_capacity(self.var_count());
        if !bind(&self.deictic, ex, &mut sub) {
            return None;
        }
        holds_all(&self.context, &ex.before, &sub).then_some(Substitution(sub))
    }

    /// [`Rule::bind`] under either semantics of deictic references.
    pub fn bind_with(&self, ex: &Example, binding: Binding) -> Option<Substitution> {
        match binding {
            Binding::Ordered => self.bind(ex),
            Binding::Joint => {
                if ex.action != self.action || ex.args.len() != self.arity {
                    return None;
                }
                let mut sub = Vec::with_capacity(self.var_count());
                bind_joint(&self.deictic, &self.context, ex, &mut sub).then_some(Substitution(sub))
            }
        }
    }

    /// Literals in the outcomes (noise excluded): with [`Rule::literal_count`], the
    /// rule's complexity as Pasula et al. and libPRADA count it.
    pub fn outcome_literal_count(&self) -> usize {
        self.outcomes.iter().map(|o| o.changes.len()).sum()
    }

    pub fn covers(&self, ex: &Example) -> bool {
        self.bind(ex).is_some()
    }

    /// `P(s' | s, a)` for a covered example: the probabilities of every outcome that
    /// explains it, plus `noise * p_min`.
    pub fn likelihood(&self, ex: &Example, sub: &[ObjId], p_min: f64) -> f64 {
        let explained: f64 = self
            .outcomes
            .iter()
            .filter(|o| o.explains(ex, sub))
            .map(|o| o.probability)
            .sum();
        explained + self.noise * p_min
    }

    /// Which outcomes explain the example, as a bit mask.
    pub fn outcome_mask(&self, ex: &Example, sub: &[ObjId]) -> u64 {
        self.outcomes
            .iter()
            .take(MAX_OUTCOMES)
            .enumerate()
            .filter(|(_, o)| o.explains(ex, sub))
            .fold(0, |m, (j, _)| m | 1 << j)
    }

    /// Refits the outcome probabilities (outcomes unchanged) to the weighted examples,
    /// each with the substitution under which this rule covers it.
    pub fn refit(&mut self, covered: &[(&Example, &[ObjId], f64)], p_min: f64) {
        let mut patterns: Vec<Pattern> = Vec::new();
        for &(ex, sub, w) in covered {
            let mask = self.outcome_mask(ex, sub);
            match patterns.iter_mut().find(|p| p.mask == mask) {
                Some(p) => p.weight += w,
                None => patterns.push(Pattern { mask, weight: w }),
            }
        }
        let (probs, noise) = fit_mixture(&patterns, self.outcomes.len(), p_min);
        for (o, p) in self.outcomes.iter_mut().zip(probs) {
            o.probability = p;
        }
        self.noise = noise;
    }
}
