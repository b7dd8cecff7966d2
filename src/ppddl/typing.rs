//! Typing combinatorics: the types a rule's literals leave each variable, and every
//! typing of a rule's variables, for the forms that declare variables with a type.

use std::collections::BTreeSet;

use crate::syntax::ast::{Literal, Term};

/// The type choices of one variable: `[Some(t)]` for a positive type literal, the
/// types a negative literal leaves, `[None]` (any object) without type literals;
/// `None` when the literals contradict each other.
pub(super) fn type_choices(
    var: &str,
    lits: &[&Literal],
    types: &[&str],
) -> Option<Vec<Option<String>>> {
    let on_var = |l: &&&Literal| {
        types.contains(&l.atom.predicate.node.as_str())
            && matches!(l.atom.args.as_slice(), [Term::Var(v)] if v.node == var)
    };
    let pos: BTreeSet<&str> = lits
        .iter()
        .filter(on_var)
        .filter(|l| l.positive)
        .map(|l| l.atom.predicate.node.as_str())
        .collect();
    let neg: BTreeSet<&str> = lits
        .iter()
        .filter(on_var)
        .filter(|l| !l.positive)
        .map(|l| l.atom.predicate.node.as_str())
        .collect();
    match pos.len() {
        0 if neg.is_empty() => Some(vec![None]),
        0 => {
            let left: Vec<Option<String>> = types
                .iter()
                .filter(|t| !neg.contains(*t))
                .map(|t| Some((*t).to_string()))
                .collect();
            (!left.is_empty()).then_some(left)
        }
        1 => {
            let t = pos.iter().next().copied().unwrap_or_default();
            (!neg.contains(t)).then(|| vec![Some(t.to_string())])
        }
        _ => None,
    }
}

/// The choices with "any object" spelled out as every type: the export types every
/// variable (pddlgym evaluates quantified preconditions only over flat types).
pub(super) fn concrete(choices: Vec<Option<String>>, types: &[&str]) -> Vec<Option<String>> {
    if choices.iter().any(Option::is_none) {
        types.iter().map(|t| Some((*t).to_string())).collect()
    } else {
        choices
    }
}

/// Every combination of one choice per variable.
pub(super) fn product(choices: &[Vec<Option<String>>]) -> Vec<Vec<Option<String>>> {
    let mut out: Vec<Vec<Option<String>>> = vec![Vec::new()];
    for c in choices {
        let mut next = Vec::new();
        for prefix in &out {
            for t in c {
                let mut v = prefix.clone();
                v.push(t.clone());
                next.push(v);
            }
        }
        out = next;
    }
    out
}
