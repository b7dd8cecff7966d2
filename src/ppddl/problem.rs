//! The PPDDL problem of a planning task: typed objects, the initial state, the goal
//! with its reward.

use std::fmt::Write as _;

use super::sexpr::{GRASPABLE, and, literal, ppddl_name, split_atom};
use crate::syntax::ast::{Conjunction, Domain};

/// A planning task to export with [`ppddl_problem`].
#[derive(Clone, Debug, Default)]
pub struct PpddlTask {
    /// The task's name (the problem's name, made a PPDDL name).
    pub name: String,
    /// Every object, in the scenario's order.
    pub objects: Vec<String>,
    /// The objects the learned actions apply to.
    pub graspable: Vec<String>,
    /// The initial state as text atoms, `(jointClosed o3)`, type atoms `(handle o3)`
    /// among them (they give the objects' PDDL types).
    pub atoms: Vec<String>,
    /// The goal, a conjunction of literals over the objects.
    pub goal: Conjunction,
    /// The task's action limit (`:max-actions`), written as the horizon.
    pub max_actions: usize,
}

/// The PPDDL problem of `task` for the domain `ppddl_domain` writes for `domain`:
/// typed objects, the graspable ones and the non-type atoms as the initial state, the
/// goal with a reward of 1 for reaching it, and the task's action limit as a horizon
/// comment (PPDDL has no horizon).
pub fn ppddl_problem(task: &PpddlTask, domain: &Domain, domain_name: &str) -> String {
    let types: Vec<&str> = domain.types.iter().map(|t| t.node.as_str()).collect();
    let typed = !types.is_empty();
    let mut obj_type: Vec<(String, String)> = Vec::new();
    let mut init: Vec<String> = task
        .graspable
        .iter()
        .map(|o| format!("({GRASPABLE} {o})"))
        .collect();
    for a in &task.atoms {
        match split_atom(a) {
            Some((p, args)) if typed && types.contains(&p) && args.len() == 1 => {
                obj_type.push((args[0].to_string(), p.to_string()));
            }
            _ => init.push(a.clone()),
        }
    }
    let objects: Vec<String> = task
        .objects
        .iter()
        .map(|o| {
            if !typed {
                return o.clone();
            }
            let t = obj_type
                .iter()
                .find(|(n, _)| n == o)
                .map_or("object", |(_, t)| t.as_str());
            format!("{o} - {t}")
        })
        .collect();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "; horizon: at most {} actions (the task's :max-actions)",
        task.max_actions
    );
    let _ = writeln!(s, "(define (problem {})", ppddl_name(&task.name));
    let _ = writeln!(s, "  (:domain {})", ppddl_name(domain_name));
    let _ = writeln!(s, "  (:objects {})", objects.join(" "));
    let _ = writeln!(s, "  (:init {})", init.join(" "));
    let goal: Vec<String> = task.goal.literals.iter().map(|l| literal(l, &[])).collect();
    let _ = writeln!(s, "  (:goal {})", and(&goal));
    let _ = writeln!(s, "  (:goal-reward 1)");
    let _ = writeln!(s, "  (:metric maximize (reward)))");
    s
}
