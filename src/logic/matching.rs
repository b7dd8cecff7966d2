//! Matching: binding a rule's variables in an example (action arguments, then each
//! deictic reference to the one object its restriction picks out), testing conjunctions,
//! and testing whether an outcome explains the successor state.

use super::example::Example;
use super::literal::Lit;
use super::state::State;
use super::symbols::ObjId;

/// Whether every literal holds in `state` under `sub`.
#[inline]
pub fn holds_all(lits: &[Lit], state: &State, sub: &[ObjId]) -> bool {
    lits.iter().all(|l| l.holds(state, sub))
}

/// The unique object, among `ex`'s objects not yet bound in `sub`, for which
/// `restriction` holds in the before-state with the new variable (index `sub.len()`)
/// bound to it. `None` when no object or several qualify.
pub fn resolve_reference(restriction: &[Lit], ex: &Example, sub: &mut Vec<ObjId>) -> Option<ObjId> {
    let mut found = None;
    for &o in &ex.objects {
        if sub.contains(&o) {
            continue;
        }
        sub.push(o);
        let ok = holds_all(restriction, &ex.before, sub);
        sub.pop();
        if ok {
            if found.is_some() {
                return None;
            }
            found = Some(o);
        }
    }
    found
}

/// Binds a rule's variables in `ex`: the action arguments (the rule's action symbol must
/// match), then every deictic reference in order. Returns `false` when a reference does
/// not pick out exactly one object; `sub` then holds a partial binding.
pub fn bind(refs: &[Vec<Lit>], ex: &Example, sub: &mut Vec<ObjId>) -> bool {
    sub.clear();
    sub.extend_from_slice(&ex.args);
    for r in refs {
        match resolve_reference(r, ex, sub) {
            Some(o) => sub.push(o),
            None => return false,
        }
    }
    true
}

/// Whether the outcome whose changes are `changes` turns `ex.before` into `ex.after`
/// under `sub`: every change holds afterwards and every atom that changed is one of them.
pub fn outcome_explains(changes: &[Lit], ex: &Example, sub: &[ObjId]) -> bool {
    let mut explained = 0;
    for &l in changes {
        let Some(atom) = l.ground(sub) else {
            return false;
        };
        let after = ex.after.holds(atom);
        if after != l.positive() {
            return false;
        }
        if after != ex.before.holds(atom) {
            explained += 1;
        }
    }
    // Literals in one outcome name distinct atoms, so counting suffices.
    explained == ex.added.len() + ex.removed.len()
}
