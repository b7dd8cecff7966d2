//! Drawing successor states from a rule set: the covering rule (or the default rule)
//! picks an outcome by its probability; the noise outcome changes nothing.

use rand::Rng;

use crate::logic::{Example, GroundAtom, State};

use super::rule_set::{Coverage, RuleSet};

impl RuleSet {
    /// A successor of `ex.before` under `ex`'s action (its `after` is ignored). Draws
    /// exactly one random number per call, so a sequence of draws stays aligned.
    pub fn sample_successor(&self, ex: &Example, rng: &mut impl Rng) -> State {
        let u: f64 = rng.random();
        let Coverage::Rule { index, sub } = self.coverage(ex) else {
            return ex.before.clone();
        };
        let rule = &self.rules[index];
        let mut acc = 0.0;
        for o in &rule.outcomes {
            acc += o.probability;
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
                return ex.before.apply(&add, &del);
            }
        }
        ex.before.clone()
    }
}
