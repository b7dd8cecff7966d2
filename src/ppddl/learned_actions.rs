//! The `actions` domain form: one PPDDL action per learned action, its rules as
//! conditional effects.

use std::fmt::Write as _;

use super::effects::{MAX_UNDECIDED, effect_branches};
use super::overlap::{disjoint, shared_refs};
use super::rule_view::{RuleView, rule_names};
use super::sexpr::{GRASPABLE, and, forall, ppddl_name, probabilistic};
use super::writer::Writer;
use crate::rules::var_name;
use crate::syntax::ast::Model;

/// [`PpddlForm::Actions`]: one action per learned action, its rules as conditional
/// effects.
pub(super) fn learned_actions(model: &Model, w: &Writer<'_>, s: &mut String) {
    let sem = model.header.semantics();
    for a in &model.actions {
        let name = ppddl_name(&a.name.node);
        let views: Vec<RuleView<'_>> = a.rules.iter().map(RuleView::new).collect();
        let Some(arity) = views.first().map(|v| v.arity) else {
            let _ = writeln!(
                s,
                "  ; {name}: no rule (only the default rule), not exported"
            );
            continue;
        };
        let args: Vec<(String, Option<String>)> = (0..arity)
            .map(|i| (format!("?{}", var_name(i)), None))
            .collect();
        let mut branches: Vec<String> = Vec::new();
        for (ri, r) in a.rules.iter().enumerate() {
            let view = &views[ri];
            let (map, names) = rule_names(view);
            let Some(effects) = effect_branches(r, view, &map, &names, w, sem) else {
                let _ = writeln!(
                    s,
                    "  ; {name} rule {}: more than {MAX_UNDECIDED} outcomes its context leaves open, not exported",
                    ri + 1
                );
                continue;
            };
            if effects.is_empty() {
                let _ = writeln!(
                    s,
                    "  ; {name} rule {}: predicts no change, no effect",
                    ri + 1
                );
                continue;
            }
            // Deictic variables name objects other than the ones bound before them (the
            // action's arguments are distinct in the precondition).
            let mut conds: Vec<String> = Vec::new();
            for j in arity..map.len() {
                conds.extend(w.other_than(&map[j], &map[..j]));
            }
            conds.extend(view.pre.iter().map(|l| w.lit(l, view, &map)));
            w.unique(view, &map, "u", &mut conds);
            let mut possible = true;
            for (oi, other) in views.iter().enumerate() {
                let shared = &map[arity..arity + shared_refs(view, other)];
                if oi != ri
                    && !disjoint(view, other, w.types)
                    && w.excludes(other, &args, shared, &mut conds).is_none()
                {
                    possible = false;
                }
            }
            if !possible {
                let _ = writeln!(
                    s,
                    "  ; {name} rule {}: another rule covers every state it does, no effect",
                    ri + 1
                );
                continue;
            }
            for (options, effects) in &effects {
                let when: Vec<String> = conds.iter().chain(options).cloned().collect();
                let body = format!("(when {} {})", and(&when), probabilistic(effects));
                if view.vars.len() > arity {
                    let params: Vec<String> =
                        map[arity..].iter().map(|m| w.typed_var(m, &None)).collect();
                    branches.push(forall(&params, body));
                } else {
                    branches.push(body);
                }
            }
        }
        if branches.is_empty() {
            let _ = writeln!(s, "  ; {name}: no rule changes anything, not exported");
            continue;
        }
        let mut pre: Vec<String> = args
            .iter()
            .map(|(n, _)| format!("({GRASPABLE} {n})"))
            .collect();
        w.distinct(&args, &mut pre);
        let params: Vec<String> = args.iter().map(|(n, t)| w.typed_var(n, t)).collect();
        let _ = writeln!(s, "  (:action {name}");
        let _ = writeln!(s, "    :parameters ({})", params.join(" "));
        let _ = writeln!(s, "    :precondition {}", and(&pre));
        let _ = writeln!(s, "    :effect (and");
        for b in &branches {
            let _ = writeln!(s, "      {b}");
        }
        let _ = writeln!(s, "    ))");
    }
}
