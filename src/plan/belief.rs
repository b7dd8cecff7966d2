//! The factored frontier: a belief is one marginal probability per ground atom, and an
//! action moves it forward through the ground rules (Lang & Toussaint 2010).
//!
//! Literals are taken as independent. An instance applies with the probability that its
//! context and restrictions hold and no other candidate satisfies a deictic restriction;
//! a rule applies uniquely when no other rule of the action does (unique coverage); the
//! default rule and the noise outcome leave the state as it is. Under change semantics
//! an outcome is an option with the probability that all its changes are false (given
//! the instance's context, literals independent), and the options renormalise by their
//! expected mass (exact in a known state, where every marginal is 0 or 1).

use super::ground::{GLit, GroundAction, Instance};

/// The atom after an outcome with changes `ch`: what the outcome sets, else `given`.
fn changed_to(ch: &[GLit], atom: usize, given: f64) -> f64 {
    match ch.iter().find(|l| l.0 == atom) {
        Some(&(_, positive)) => f64::from(u8::from(positive)),
        None => given,
    }
}

thread_local! {
    /// [`Belief::applies`]' buffers: the instances' probabilities and the rules' sums.
    static SCRATCH: std::cell::RefCell<(Vec<f64>, Vec<f64>)> =
        const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
}

/// The factored belief: the probability of each atom of the [`Grounding`](super::Grounding), by atom
/// index, atoms taken as independent.
#[derive(Clone, Debug, PartialEq)]
pub struct Belief(pub Vec<f64>);

impl Belief {
    fn p(&self, (atom, positive): GLit) -> f64 {
        let q = self.0.get(atom).copied().unwrap_or(0.0);
        if positive { q } else { 1.0 - q }
    }

    /// The probability that every literal holds.
    pub fn all(&self, lits: &[GLit]) -> f64 {
        lits.iter().map(|&l| self.p(l)).product()
    }

    fn instance_probability(&self, inst: &Instance) -> f64 {
        let mut q = self.all(&inst.pre);
        for ex in &inst.exclusive {
            if q == 0.0 {
                break;
            }
            q *= 1.0 - self.all(ex);
        }
        q
    }

    /// Each instance's probability of being the rule that uniquely applies.
    pub fn unique_probabilities(&self, action: &GroundAction) -> Vec<f64> {
        let mut q = Vec::new();
        self.unique_into(action, &mut q, &mut Vec::new());
        q
    }

    /// [`Belief::unique_probabilities`] into `q`, with `per_rule` as a buffer for the
    /// rules' sums.
    fn unique_into(&self, action: &GroundAction, q: &mut Vec<f64>, per_rule: &mut Vec<f64>) {
        q.clear();
        q.extend(
            action
                .instances
                .iter()
                .map(|i| self.instance_probability(i)),
        );
        per_rule.clear();
        per_rule.resize(action.rules, 0.0);
        for (inst, &qi) in action.instances.iter().zip(q.iter()) {
            per_rule[inst.rule] = (per_rule[inst.rule] + qi).min(1.0);
        }
        for (inst, qi) in action.instances.iter().zip(q.iter_mut()) {
            let others: f64 = per_rule
                .iter()
                .enumerate()
                .filter(|(r, _)| *r != inst.rule)
                .map(|(_, p)| 1.0 - p)
                .product();
            *qi *= others;
        }
    }

    /// The probability that some rule of the action applies (PRADA's sampling weight).
    /// Sums from +0.0 (`Iterator::sum` starts at -0.0), so an action with no instance
    /// that can apply weighs +0.0 like one whose instances all apply with 0. The unique
    /// probabilities go into buffers kept per thread: PRADA weighs actions after every
    /// sampled step.
    pub fn applies(&self, action: &GroundAction) -> f64 {
        SCRATCH.with(|scratch| {
            let mut scratch = scratch.borrow_mut();
            let (q, per_rule) = &mut *scratch;
            self.unique_into(action, q, per_rule);
            q.iter().fold(0.0, |a, b| a + b).min(1.0)
        })
    }

    /// The marginal of `atom` given that `inst`'s context holds.
    fn given(&self, inst: &Instance, atom: usize) -> f64 {
        match inst.pre.iter().find(|l| l.0 == atom) {
            Some(&(_, positive)) => f64::from(u8::from(positive)),
            None => self.0.get(atom).copied().unwrap_or(0.0),
        }
    }

    /// Under change semantics, each outcome's probability of happening given that the
    /// instance applies (its probability times the chance that all its changes are
    /// false, renormalised by the expected mass of the options and noise), and noise's;
    /// with no mass at all, noise takes everything (the state stays).
    pub fn options(&self, inst: &Instance) -> (Vec<f64>, f64) {
        let mut q: Vec<f64> = inst
            .outcomes
            .iter()
            .map(|(p, ch)| {
                p * ch
                    .iter()
                    .map(|&(atom, positive)| {
                        let g = self.given(inst, atom);
                        if positive { 1.0 - g } else { g }
                    })
                    .product::<f64>()
            })
            .collect();
        let mass = q.iter().sum::<f64>() + inst.noise;
        if mass <= 0.0 {
            return (vec![0.0; q.len()], 1.0);
        }
        q.iter_mut().for_each(|x| *x /= mass);
        (q, inst.noise / mass)
    }

    /// The belief after `action`.
    pub fn step(&self, action: &GroundAction) -> Belief {
        let u = self.unique_probabilities(action);
        let total: f64 = u.iter().sum::<f64>().min(1.0);
        let mut next = self.clone();
        if total <= 0.0 {
            return next;
        }
        // Atoms some instance reads or writes; every other atom keeps its marginal.
        let mut touched: Vec<usize> = Vec::new();
        for (inst, &ui) in action.instances.iter().zip(&u) {
            if ui <= 0.0 {
                continue;
            }
            touched.extend(inst.pre.iter().map(|l| l.0));
            for (_, ch) in &inst.outcomes {
                touched.extend(ch.iter().map(|l| l.0));
            }
        }
        touched.sort_unstable();
        touched.dedup();
        for &atom in &touched {
            let prior = self.0.get(atom).copied().unwrap_or(0.0);
            let mut p = (1.0 - total) * prior;
            for (inst, &ui) in action.instances.iter().zip(&u) {
                if ui <= 0.0 {
                    continue;
                }
                let given = self.given(inst, atom);
                let after = match inst.renormalise {
                    false => {
                        let mut after = inst.noise * given;
                        for (po, ch) in &inst.outcomes {
                            after += po * changed_to(ch, atom, given);
                        }
                        // Outcomes that do not sum to one (rounding) leave the rest unchanged.
                        let mass: f64 =
                            inst.noise + inst.outcomes.iter().map(|(p, _)| p).sum::<f64>();
                        after + (1.0 - mass).max(0.0) * given
                    }
                    true => {
                        let (options, noise) = self.options(inst);
                        let mut after = noise * given;
                        for (q, (_, ch)) in options.iter().zip(&inst.outcomes) {
                            after += q * changed_to(ch, atom, given);
                        }
                        after
                    }
                };
                p += ui * after;
            }
            if let Some(slot) = next.0.get_mut(atom) {
                *slot = p.clamp(0.0, 1.0);
            }
        }
        next
    }
}
