//! One NID rule: an action with variables, deictic references, a context and outcomes
//! plus the noise outcome.

use crate::logic::{
    ActionId, Binding, Example, Lit, ObjId, Semantics, State, Substitution, bind, bind_joint,
    holds_all,
};

use super::fit::{MAX_OUTCOMES, Pattern, fit_mixture};
use super::outcome::Outcome;

/// Variables are numbered in binding order: the action's arguments `0..arity`, then one
/// per deictic reference. A reference's variable ranges over objects not yet bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// The action the rule is of.
    pub action: ActionId,
    /// The number of action arguments.
    pub arity: usize,
    /// Deictic reference `i` binds variable `arity + i`; its restriction may mention
    /// it and earlier variables and is tested in the before-state.
    pub deictic: Vec<Vec<Lit>>,
    /// Sorted literals over all bound variables.
    pub context: Vec<Lit>,
    /// The outcomes other than noise.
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

    /// Whether the rule covers `ex` (see [`Rule::bind`]).
    pub fn covers(&self, ex: &Example) -> bool {
        self.bind(ex).is_some()
    }

    /// `P(s' | s, a)` for a covered example: the probabilities of every outcome that
    /// explains it, plus `noise * p_min`; under change semantics divided by the mass of
    /// the outcomes that are options in `s` (and noise), see [`Semantics`].
    pub fn likelihood(&self, ex: &Example, sub: &[ObjId], p_min: f64, sem: Semantics) -> f64 {
        let mut explained = 0.0;
        let mut options = self.noise;
        for o in &self.outcomes {
            if sem == Semantics::Changes {
                if !o.applicable(&ex.before, sub, sem) {
                    continue;
                }
                options += o.probability;
            }
            if o.explains(ex, sub, sem) {
                explained += o.probability;
            }
        }
        let p = explained + self.noise * p_min;
        match sem {
            Semantics::Pasula => p,
            Semantics::Changes if options > 0.0 => p / options,
            // No outcome can happen and noise has no mass: the state stays as it is.
            Semantics::Changes => f64::from(u8::from(ex.is_void())),
        }
    }

    /// Each outcome's probability in `before`, and the noise outcome's: under change
    /// semantics the options renormalised (0 for an outcome that is no option); when
    /// nothing is an option, all mass on noise, which leaves the state as it is.
    pub fn options(&self, before: &State, sub: &[ObjId], sem: Semantics) -> (Vec<f64>, f64) {
        let mut probs: Vec<f64> = self.outcomes.iter().map(|o| o.probability).collect();
        if sem == Semantics::Pasula {
            return (probs, self.noise);
        }
        for (p, o) in probs.iter_mut().zip(&self.outcomes) {
            if !o.applicable(before, sub, sem) {
                *p = 0.0;
            }
        }
        let mass = probs.iter().sum::<f64>() + self.noise;
        if mass <= 0.0 {
            return (probs, 1.0);
        }
        probs.iter_mut().for_each(|p| *p /= mass);
        (probs, self.noise / mass)
    }

    /// Which outcomes explain the example, as a bit mask.
    pub fn outcome_mask(&self, ex: &Example, sub: &[ObjId], sem: Semantics) -> u64 {
        self.outcomes
            .iter()
            .take(MAX_OUTCOMES)
            .enumerate()
            .filter(|(_, o)| o.explains(ex, sub, sem))
            .fold(0, |m, (j, _)| m | 1 << j)
    }

    /// Which outcomes are options in `before`, as a bit mask (all under Pasula).
    pub fn applicable_mask(&self, before: &State, sub: &[ObjId], sem: Semantics) -> u64 {
        if sem == Semantics::Pasula {
            return !0;
        }
        self.outcomes
            .iter()
            .take(MAX_OUTCOMES)
            .enumerate()
            .filter(|(_, o)| o.applicable(before, sub, sem))
            .fold(0, |m, (j, _)| m | 1 << j)
    }

    /// The examples' patterns (which outcomes explain, which are options).
    pub fn patterns(&self, covered: &[(&Example, &[ObjId], f64)], sem: Semantics) -> Vec<Pattern> {
        let mut patterns: Vec<Pattern> = Vec::new();
        for &(ex, sub, w) in covered {
            let mask = self.outcome_mask(ex, sub, sem);
            let applicable = self.applicable_mask(&ex.before, sub, sem);
            Pattern::accumulate(&mut patterns, mask, applicable, w);
        }
        patterns
    }

    /// Refits the outcome probabilities (outcomes unchanged) to the weighted examples,
    /// each with the substitution under which this rule covers it.
    pub fn refit(&mut self, covered: &[(&Example, &[ObjId], f64)], p_min: f64, sem: Semantics) {
        self.refit_with_prior(covered, p_min, sem, 0.0);
    }

    /// [`Rule::refit`] with `prior` pseudo-experiences for every outcome and for noise,
    /// each explained by its outcome alone with every outcome an option: the maximum a
    /// posteriori fit under a symmetric Dirichlet(1 + prior) prior, which for disjoint
    /// outcomes is the posterior mean `(n_j + prior) / (n + (k + 1) prior)` under
    /// Dirichlet(prior). An outcome that rests on few experiences then gives way.
    pub fn refit_with_prior(
        &mut self,
        covered: &[(&Example, &[ObjId], f64)],
        p_min: f64,
        sem: Semantics,
        prior: f64,
    ) {
        let mut patterns = self.patterns(covered, sem);
        if prior > 0.0 {
            let k = self.outcomes.len().min(MAX_OUTCOMES);
            patterns.extend((0..=k).map(|j| Pattern {
                mask: if j < k { 1 << j } else { 0 },
                applicable: !0,
                weight: prior,
            }));
        }
        let (probs, noise) = fit_mixture(&patterns, self.outcomes.len(), p_min);
        for (o, p) in self.outcomes.iter_mut().zip(probs) {
            o.probability = p;
        }
        self.noise = noise;
    }
}
