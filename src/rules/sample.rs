//! Drawing successor states from a rule set: the covering rule (or the default rule)
//! picks an outcome by its probability in the before-state ([`Rule::options`]: under
//! change semantics only the outcomes that can change something, renormalised); the
//! noise outcome changes nothing.

use rand::Rng;

use crate::logic::{Example, GroundAtom, State};

use super::rule::Rule;
use super::rule_set::{Coverage, RuleSet};

impl RuleSet {
    /// A successor of `ex.before` under `ex`'s action (its `after` is ignored). Draws
    /// exactly one random number per call, so a sequence of draws stays aligned.
    pub fn sample_successor(&self, ex: &Example, rng: &mut impl Rng) -> State {
        self.sample_outcome(ex, rng).0
    }

    /// [`RuleSet::sample_successor`], with the probability of what was drawn: the
    /// outcome's probability in the before-state, or the noise outcome's (also for the
    /// default rule's draws: its no-change probability or its noise).
    pub fn sample_outcome(&self, ex: &Example, rng: &mut impl Rng) -> (State, f64) {
        let u: f64 = rng.random();
        let Coverage::Rule { index, sub } = self.coverage(ex) else {
            let p = if u < self.default.no_change {
                self.default.no_change
            } else {
                self.default.noise
            };
            return (ex.before.clone(), p);
        };
        let rule: &Rule = &self.rules[index];
        let (probs, noise) = rule.options(&ex.before, sub.objects(), self.semantics);
        let mut acc = 0.0;
        for (o, &p) in rule.outcomes.iter().zip(&probs) {
            acc += p;
            if u < acc {
                let mut add: Vec<GroundAtom> = Vec::new();
                let mut del: Vec<GroundAtom> = Vec::new();
                for l in &o.changes {
                    if let Some(a) = l.ground(sub.objects()) {
                        if l.positive() {
                            add.push(a);
                        } else {
                            del.push(a);
                        }
                    }
                }
                return (ex.before.apply(&add, &del), p);
            }
        }
        (ex.before.clone(), noise)
    }
}
