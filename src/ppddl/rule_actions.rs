//! The `rules` domain form: one PPDDL action per rule and typing of its variables,
//! capel's grounding semantics as its precondition.

use std::fmt::Write as _;

use super::effects::{MAX_UNDECIDED, effect_branches};
use super::rule_view::{RuleView, rule_names};
use super::sexpr::{GRASPABLE, and, ppddl_name, probabilistic};
use super::typing::{concrete, product, type_choices};
use super::writer::Writer;
use crate::syntax::ast::Model;

/// [`PpddlForm::Rules`]: one action per rule and typing of its variables.
pub(super) fn rule_actions(model: &Model, w: &Writer<'_>, s: &mut String) {
    let types = w.types;
    let typed = w.typed;
    let sem = model.header.semantics();
    for a in &model.actions {
        let views: Vec<RuleView<'_>> = a.rules.iter().map(RuleView::new).collect();
        for (ri, r) in a.rules.iter().enumerate() {
            let view = &views[ri];
            let rule_name = format!("{}-r{}", ppddl_name(&a.name.node), ri + 1);
            let (map, names) = rule_names(view);
            let Some(branches) = effect_branches(r, view, &map, &names, w, sem) else {
                let _ = writeln!(
                    s,
                    "  ; {rule_name}: more than {MAX_UNDECIDED} outcomes its context leaves open, not exported"
                );
                continue;
            };
            if branches.is_empty() {
                let _ = writeln!(s, "  ; {rule_name}: predicts no change, not exported");
                continue;
            }
            let choices: Option<Vec<Vec<Option<String>>>> = if typed {
                (0..view.vars.len())
                    .map(|v| {
                        type_choices(&view.vars[v], &view.pre, types).map(|c| concrete(c, types))
                    })
                    .collect()
            } else {
                Some(vec![vec![None]; view.vars.len()])
            };
            let Some(choices) = choices else {
                let _ = writeln!(
                    s,
                    "  ; {rule_name}: its type literals contradict each other, not exported"
                );
                continue;
            };
            let variants = product(&choices);
            let mut written = 0;
            for variant in &variants {
                let typed_vars: Vec<(String, Option<String>)> =
                    map.iter().cloned().zip(variant.iter().cloned()).collect();
                let mut conds: Vec<String> = (0..view.arity)
                    .map(|i| format!("({GRASPABLE} {})", map[i]))
                    .collect();
                w.distinct(&typed_vars, &mut conds);
                conds.extend(
                    view.pre
                        .iter()
                        .filter(|l| !w.is_type(l))
                        .map(|l| w.lit(l, view, &map)),
                );
                w.unique(view, &map, "u", &mut conds);
                let args = &typed_vars[..view.arity];
                let mut possible = true;
                for (oi, other) in views.iter().enumerate() {
                    if oi != ri && w.excludes(other, args, &[], &mut conds).is_none() {
                        possible = false;
                    }
                }
                if !possible {
                    continue; // another rule always covers these states too
                }
                written += 1;
                let name = if variants.len() == 1 {
                    rule_name.clone()
                } else {
                    format!("{rule_name}-t{written}")
                };
                let params: Vec<String> =
                    typed_vars.iter().map(|(n, t)| w.typed_var(n, t)).collect();
                // Change semantics: one action per pattern of options the context leaves
                // open, its condition in the precondition.
                for (bi, (options, effects)) in branches.iter().enumerate() {
                    let name = if branches.len() == 1 {
                        name.clone()
                    } else {
                        format!("{name}-o{}", bi + 1)
                    };
                    let pre: Vec<String> = conds.iter().chain(options).cloned().collect();
                    let _ = writeln!(s, "  (:action {name}");
                    let _ = writeln!(s, "    :parameters ({})", params.join(" "));
                    let _ = writeln!(s, "    :precondition {}", and(&pre));
                    let _ = writeln!(s, "    :effect (and {}))", probabilistic(effects));
                }
            }
            if written == 0 {
                let _ = writeln!(
                    s,
                    "  ; {rule_name}: another rule of `{}` covers every state it does, not exported",
                    a.name.node
                );
            }
        }
    }
}
