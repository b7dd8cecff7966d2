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
    /// [`Belief::applies`]' buffers: the instances' probabilities and the rules' chances
    /// that no other rule applies.
    static SCRATCH: std::cell::RefCell<(Vec<f64>, Vec<f64>)> =
        const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
    /// [`Belief::step`]'s buffers: the applying instances' outcome probabilities, the
    /// instances and the atoms they touch.
    static STEP_SCRATCH: std::cell::RefCell<(Vec<f64>, Vec<Applying>, Vec<usize>)> =
        const { std::cell::RefCell::new((Vec::new(), Vec::new(), Vec::new())) };
    /// [`no_other_rule`]'s buffer: the rules that may apply, with `1 - p`.
    static FACTORS: std::cell::RefCell<Vec<(usize, f64)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// An instance that may apply, as [`Belief::step`] moves the belief through it.
struct Applying {
    /// Its index in the action.
    index: usize,
    /// Its probability of being the rule that uniquely applies.
    unique: f64,
    /// Where its outcomes' probabilities start in the step's buffer.
    start: usize,
    /// Noise's probability.
    noise: f64,
    /// Without change semantics, the mass its outcomes and noise leave unassigned
    /// (rounding), which leaves the state as it is.
    rest: f64,
}

/// For each rule of `action` that some instance may apply by (`q`: the instances'
/// [`Belief::instance_probability`]), the chance that no other rule applies, into
/// `others`, indexed by rule: the product, in rule order, of `1 - p` over the other
/// rules whose instances' sum `p` is not 0 (the rest are factors of exactly 1). Rules no
/// instance applies by are left at 0.
fn no_other_rule(action: &GroundAction, q: &[f64], others: &mut Vec<f64>) {
    let rules = action.rules;
    others.clear();
    others.resize(rules, 0.0);
    for (inst, &qi) in action.instances.iter().zip(q) {
        others[inst.rule] = (others[inst.rule] + qi).min(1.0);
    }
    FACTORS.with(|factors| {
        let mut factors = factors.borrow_mut();
        factors.clear();
        factors.extend(
            others
                .iter()
                .enumerate()
                .filter(|&(_, p)| *p != 0.0)
                .map(|(r, p)| (r, 1.0 - p)),
        );
        // The left fold that skips factor k: the product of the factors before k, then
        // the ones after it, one at a time.
        let mut before = 1.0;
        for (k, &(r, f)) in factors.iter().enumerate() {
            others[r] = factors[k + 1..].iter().fold(before, |x, &(_, g)| x * g);
            before *= f;
        }
    });
}

/// The probability that some rule of `action` applies, given its instances'
/// [`Belief::instance_probability`] `q`: each instance's times the chance that no other
/// rule applies, summed from +0.0 (`Iterator::sum` starts at -0.0, so an action with no
/// instance that can apply weighs +0.0 like one whose instances all apply with 0).
/// `others` is a buffer.
pub(super) fn applies_given(action: &GroundAction, q: &[f64], others: &mut Vec<f64>) -> f64 {
    no_other_rule(action, q, others);
    action
        .instances
        .iter()
        .zip(q)
        .fold(0.0, |a, (inst, &qi)| {
            a + if qi != 0.0 {
                qi * others[inst.rule]
            } else {
                qi
            }
        })
        .min(1.0)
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

    /// The probability that the instance's context and restrictions hold and no other
    /// candidate satisfies a deictic restriction.
    pub(super) fn instance_probability(&self, inst: &Instance) -> f64 {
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
        let mut q: Vec<f64> = action
            .instances
            .iter()
            .map(|i| self.instance_probability(i))
            .collect();
        let mut others = Vec::new();
        no_other_rule(action, &q, &mut others);
        for (inst, qi) in action.instances.iter().zip(q.iter_mut()) {
            if *qi != 0.0 {
                *qi *= others[inst.rule];
            }
        }
        q
    }

    /// The probability that some rule of the action applies (PRADA's sampling weight).
    /// The instances' probabilities go into a buffer kept per thread: PRADA weighs
    /// actions after every sampled step.
    pub fn applies(&self, action: &GroundAction) -> f64 {
        SCRATCH.with(|scratch| {
            let mut scratch = scratch.borrow_mut();
            let (q, others) = &mut *scratch;
            q.clear();
            q.extend(
                action
                    .instances
                    .iter()
                    .map(|i| self.instance_probability(i)),
            );
            applies_given(action, q, others)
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
        STEP_SCRATCH.with(|scratch| {
            let mut scratch = scratch.borrow_mut();
            let (probs, applying, touched) = &mut *scratch;
            // The instances that may apply, each with its outcomes' probabilities (from
            // `probs[start..]`) and noise's: under change semantics, the options given the
            // instance's context.
            probs.clear();
            applying.clear();
            for (index, (inst, &unique)) in action.instances.iter().zip(&u).enumerate() {
                if unique <= 0.0 {
                    continue;
                }
                let start = probs.len();
                let (noise, rest) = match inst.renormalise {
                    false => {
                        probs.extend(inst.outcomes.iter().map(|(p, _)| *p));
                        let mass: f64 =
                            inst.noise + inst.outcomes.iter().map(|(p, _)| p).sum::<f64>();
                        (inst.noise, (1.0 - mass).max(0.0))
                    }
                    true => {
                        let (options, noise) = self.options(inst);
                        probs.extend(options);
                        (noise, 0.0)
                    }
                };
                applying.push(Applying {
                    index,
                    unique,
                    start,
                    noise,
                    rest,
                });
            }
            // Atoms some instance reads or writes; every other atom keeps its marginal.
            touched.clear();
            for a in applying.iter() {
                let inst = &action.instances[a.index];
                touched.extend(inst.pre.iter().map(|l| l.0));
                for (_, ch) in &inst.outcomes {
                    touched.extend(ch.iter().map(|l| l.0));
                }
            }
            touched.sort_unstable();
            touched.dedup();
            for &atom in touched.iter() {
                let prior = self.0.get(atom).copied().unwrap_or(0.0);
                let mut p = (1.0 - total) * prior;
                for a in applying.iter() {
                    let inst = &action.instances[a.index];
                    let given = self.given(inst, atom);
                    let mut after = a.noise * given;
                    for (q, (_, ch)) in probs[a.start..].iter().zip(&inst.outcomes) {
                        after += q * changed_to(ch, atom, given);
                    }
                    if !inst.renormalise {
                        // Outcomes that do not sum to one (rounding) leave the rest unchanged.
                        after += a.rest * given;
                    }
                    p += a.unique * after;
                }
                if let Some(slot) = next.0.get_mut(atom) {
                    *slot = p.clamp(0.0, 1.0);
                }
            }
        });
        next
    }
}
