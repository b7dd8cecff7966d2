//! An outcome: the literals a rule's action makes true (or false), with its probability.

use crate::logic::{Example, Lit, ObjId, Semantics, State};

/// One outcome of a rule: the literals its action makes true (or false).
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Sorted, distinct, non-contradictory literals; empty for "no change".
    pub changes: Vec<Lit>,
    /// Its probability.
    pub probability: f64,
}

impl Outcome {
    /// The outcome with `changes` (sorted and deduplicated here) and `probability`.
    pub fn new(mut changes: Vec<Lit>, probability: f64) -> Self {
        changes.sort_unstable();
        changes.dedup();
        Outcome {
            changes,
            probability,
        }
    }

    /// Whether this outcome turns the example's before-state into its after-state.
    pub fn explains(&self, ex: &Example, sub: &[ObjId], sem: Semantics) -> bool {
        sem.explains(&self.changes, ex, sub)
    }

    /// Whether this outcome is an option in `before` (always, under Pasula semantics).
    pub fn applicable(&self, before: &State, sub: &[ObjId], sem: Semantics) -> bool {
        sem.applicable(&self.changes, before, sub)
    }

    /// No literal appears with both signs in the union of two outcomes.
    pub fn compatible(a: &[Lit], b: &[Lit]) -> bool {
        a.iter().all(|l| !b.contains(&l.negated()))
    }
}
