//! The factored frontier: a belief is one marginal probability per ground atom, and an
//! action moves it forward through the ground rules (Lang & Toussaint 2010).
//!
//! Literals are taken as independent. An instance applies with the probability that its
//! context and restrictions hold and no other candidate satisfies a deictic restriction;
//! a rule applies uniquely when no other rule of the action does (unique coverage); the
//! default rule and the noise outcome leave the state as it is.

use super::ground::{GLit, GroundAction, Instance};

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
        let q: Vec<f64> = action
            .instances
            .iter()
            .map(|i| self.instance_probability(i))
            .collect();
        let mut per_rule = vec![0.0; action.rules];
        for (inst, &qi) in action.instances.iter().zip(&q) {
            per_rule[inst.rule] = (per_rule[inst.rule] + qi).min(1.0);
        }
        action
            .instances
            .iter()
            .zip(&q)
            .map(|(inst, &qi)| {
                let others: f64 = per_rule
                    .iter()
                    .enumerate()
                    .filter(|(r, _)| *r != inst.rule)
                    .map(|(_, p)| 1.0 - p)
                    .product();
                qi * others
            })
            .collect()
    }

    /// The probability that some rule of the action applies (PRADA's sampling weight).
    /// Sums from +0.0 (`Iterator::sum` starts at -0.0), so an action with no instance
    /// that can apply weighs +0.0 like one whose instances all apply with 0.
    pub fn applies(&self, action: &GroundAction) -> f64 {
        self.unique_probabilities(action)
            .iter()
            .fold(0.0, |a, b| a + b)
            .min(1.0)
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
                // The atom given that the instance's context holds.
                let given = match inst.pre.iter().find(|l| l.0 == atom) {
                    Some(&(_, positive)) => f64::from(u8::from(positive)),
                    None => prior,
                };
                let mut after = inst.noise * given;
                for (po, ch) in &inst.outcomes {
                    let v = match ch.iter().find(|l| l.0 == atom) {
                        Some(&(_, positive)) => f64::from(u8::from(positive)),
                        None => given,
                    };
                    after += po * v;
                }
                // Outcomes that do not sum to one (rounding) leave the rest unchanged.
                let mass: f64 = inst.noise + inst.outcomes.iter().map(|(p, _)| p).sum::<f64>();
                after += (1.0 - mass).max(0.0) * given;
                p += ui * after;
            }
            if let Some(slot) = next.0.get_mut(atom) {
                *slot = p.clamp(0.0, 1.0);
            }
        }
        next
    }
}
