//! Rule-overlap analysis: which rules of an action cannot cover the same state, read
//! from the rules' text, so a rule's condition need not exclude them.

use super::rule_view::RuleView;
use crate::syntax::ast::{Literal, Term};

/// Literal `l` of `view` as a key over variable numbers (`map[i]` for the rule's
/// variable `i`); `None` when a variable has no number.
fn lit_key(l: &Literal, view: &RuleView<'_>, map: &[Option<usize>]) -> Option<(bool, String)> {
    let mut key = l.atom.predicate.node.clone();
    for t in &l.atom.args {
        match t {
            Term::Var(v) => {
                let i = view.vars.iter().position(|x| *x == v.node)?;
                key.push_str(&format!(" #{}", map.get(i).copied().flatten()?));
            }
            Term::Const(c) => {
                key.push(' ');
                key.push_str(&c.node);
            }
        }
    }
    Some((l.positive, key))
}

/// How many of `b`'s first deictic references equal `a`'s (the same restriction over
/// the action's arguments and the earlier equal references): where `a`'s references
/// pick out one object each, those of `b` pick out the same objects.
pub(super) fn shared_refs(a: &RuleView<'_>, b: &RuleView<'_>) -> usize {
    if a.arity != b.arity {
        return 0;
    }
    let ident: Vec<Option<usize>> = (0..a.vars.len()).map(Some).collect();
    let keys = |lits: &[&Literal], view: &RuleView<'_>, map: &[Option<usize>]| {
        let mut k: Vec<Option<(bool, String)>> =
            lits.iter().map(|l| lit_key(l, view, map)).collect();
        k.sort();
        k
    };
    let mut map: Vec<Option<usize>> = vec![None; b.vars.len()];
    for (i, m) in map.iter_mut().enumerate().take(b.arity) {
        *m = Some(i);
    }
    let mut shared = 0;
    for j in 0..a.refs.len().min(b.refs.len()) {
        map[b.arity + j] = Some(a.arity + j);
        let kb = keys(&b.refs[j], b, &map);
        if kb.iter().any(Option::is_none) || kb != keys(&a.refs[j], a, &ident) {
            break;
        }
        shared += 1;
    }
    shared
}

/// Whether rule `b` of an action covers no state that rule `a` covers, by the rules'
/// text: `b`'s first deictic references equal `a`'s (the same restriction over the
/// same earlier variables, so they pick out the same objects or none), and a literal of
/// `b` over the action's arguments and those references contradicts one of `a`'s (its
/// negation, or another type: the types are flat). Then the exclusion of `b` need not
/// be written in `a`'s condition.
pub(super) fn disjoint(a: &RuleView<'_>, b: &RuleView<'_>, types: &[&str]) -> bool {
    if a.arity != b.arity {
        return false;
    }
    let ident: Vec<Option<usize>> = (0..a.vars.len()).map(Some).collect();
    let shared = shared_refs(a, b);
    let map: Vec<Option<usize>> = (0..b.vars.len())
        .map(|i| (i < b.arity + shared).then_some(i))
        .collect();
    let own: Vec<(bool, String)> = a.pre.iter().filter_map(|l| lit_key(l, a, &ident)).collect();
    let type_of = |(pos, key): &(bool, String)| -> Option<(String, String)> {
        let (pred, arg) = key.split_once(' ')?;
        (*pos && types.contains(&pred) && !arg.contains(' '))
            .then(|| (pred.to_string(), arg.to_string()))
    };
    b.pre.iter().filter_map(|l| lit_key(l, b, &map)).any(|k| {
        let negated = (!k.0, k.1.clone());
        own.contains(&negated)
            || type_of(&k).is_some_and(|(t, v)| {
                own.iter()
                    .filter_map(type_of)
                    .any(|(t2, v2)| v2 == v && t2 != t)
            })
    })
}
