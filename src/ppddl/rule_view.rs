//! A rule's variables and literals as the writers read them, and the PPDDL names of its
//! variables.

use crate::rules::var_name;
use crate::syntax::ast::{Literal, RuleDecl};

/// A rule's literals and variables as the export needs them.
pub(super) struct RuleView<'a> {
    /// capel variable names in binding order.
    pub(super) vars: Vec<String>,
    pub(super) arity: usize,
    /// Deictic restrictions, by reference.
    pub(super) refs: Vec<Vec<&'a Literal>>,
    /// Restrictions and context.
    pub(super) pre: Vec<&'a Literal>,
}

impl<'a> RuleView<'a> {
    pub(super) fn new(r: &'a RuleDecl) -> Self {
        let vars: Vec<String> = r.bound_variables().iter().map(|v| v.to_string()).collect();
        let refs: Vec<Vec<&Literal>> = r
            .deictic
            .iter()
            .map(|d| d.restriction.literals.iter().collect())
            .collect();
        let mut pre: Vec<&Literal> = refs.iter().flatten().copied().collect();
        pre.extend(r.context.literals.iter());
        RuleView {
            vars,
            arity: r.action.args.len(),
            refs,
            pre,
        }
    }
}

/// The variables of `view` as PPDDL variables (`?x`, `?y`, ...) and the renaming from
/// the rule's names.
pub(super) fn rule_names(view: &RuleView<'_>) -> (Vec<String>, Vec<(String, String)>) {
    let map: Vec<String> = (0..view.vars.len())
        .map(|i| format!("?{}", var_name(i)))
        .collect();
    let names: Vec<(String, String)> = view
        .vars
        .iter()
        .cloned()
        .zip(map.iter().map(|m| m[1..].to_string()))
        .collect();
    (map, names)
}
