//! Export: a model as a PPDDL domain (`:probabilistic-effects`), and a planning task as
//! a PPDDL problem, for planners outside capel.
//!
//! Each NID rule becomes one action `ck-rN` whose parameters are the rule's variables
//! (action arguments, then deictic references). Its precondition is what capel's
//! grounding (`plan::Grounding`) requires of a rule instance: the action's objects are
//! graspable (`(graspable ?x)`, listed in the problem), the variables name distinct
//! objects (`(not (= ?x ?y))`, `:equality`), and the deictic restrictions and the
//! context hold. The domain's types become PDDL types (`:typing`): a positive type
//! literal on a variable is its parameter type; a variable with only negative type
//! literals gets one action per type it may have (`ck-rN-tJ`), so that `(not (handle
//! ?y))` keeps its meaning. Every effect is a top-level `(and (probabilistic ...))` over
//! the outcomes that change something, with decimal probabilities; the noise outcome is
//! folded into "no change", as is the rest of the probability mass. Rules that change
//! nothing (and the default rule) become no action, named in a comment.
//!
//! Two parts of capel's semantics are not expressed (PPDDL has them only through
//! quantified preconditions, which not every reader steps): a deictic reference must
//! pick out exactly one object, and an example covered by two rules of one action falls
//! to the default rule (no change). The exported domain lets a rule apply for every
//! binding that satisfies it; in states where capel's references are unique and at
//! most one rule of an action applies (the scenarios' task states and every state a
//! plan reaches in the tests), the two agree.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use crate::rules::var_name;
use crate::syntax::ast::{Conjunction, Domain, Literal, Model, OutcomeEffect, Term};

/// The predicate the export adds for the objects actions may be applied to.
pub const GRASPABLE: &str = "graspable";

/// A planning task to export with [`ppddl_problem`].
#[derive(Clone, Debug, Default)]
pub struct Task {
    pub name: String,
    /// Every object, in the scenario's order.
    pub objects: Vec<String>,
    /// The objects the learned actions apply to.
    pub graspable: Vec<String>,
    /// The initial state as text atoms, `(jointClosed o3)`, type atoms `(handle o3)`
    /// among them (they give the objects' PDDL types).
    pub atoms: Vec<String>,
    pub goal: Conjunction,
    /// The task's action limit (`:max-actions`), written as the horizon.
    pub max_actions: usize,
}

fn term(t: &Term, names: &[(String, String)]) -> String {
    match t {
        Term::Var(v) => {
            let renamed = names
                .iter()
                .find(|(from, _)| from == &v.node)
                .map(|(_, to)| to.clone());
            format!("?{}", renamed.unwrap_or_else(|| v.node.clone()))
        }
        Term::Const(c) => c.node.clone(),
    }
}

fn literal(l: &Literal, names: &[(String, String)]) -> String {
    let mut s = format!("({}", l.atom.predicate.node);
    for t in &l.atom.args {
        s.push(' ');
        s.push_str(&term(t, names));
    }
    s.push(')');
    if l.positive { s } else { format!("(not {s})") }
}

fn and(parts: &[String]) -> String {
    if parts.is_empty() {
        "(and)".to_string()
    } else {
        format!("(and {})", parts.join(" "))
    }
}

/// A probability as a plain decimal with a point (`0.8`, `1.0`, `0.0005`): the number
/// syntax every PPDDL reader accepts (no exponent).
pub fn decimal(p: f64) -> String {
    let p = if p.is_finite() {
        p.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = format!("{p}");
    if s.contains('.') { s } else { format!("{s}.0") }
}

/// A name PPDDL accepts: letters, digits, `-` and `_`, starting with a letter.
fn ppddl_name(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_alphabetic()) {
        out.insert(0, 'm');
    }
    out
}

/// The type choices of one variable: `[Some(t)]` for a positive type literal, the
/// types a negative literal leaves, `[None]` (any object) without type literals;
/// `None` when the literals contradict each other.
fn type_choices(var: &str, lits: &[&Literal], types: &[&str]) -> Option<Vec<Option<String>>> {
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

/// Every combination of one choice per variable.
fn product(choices: &[Vec<Option<String>>]) -> Vec<Vec<Option<String>>> {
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

/// The outcomes that change something, as `(probability, PPDDL conjunction)`; the
/// probabilities sum to at most 1 (an excess of the printed rounding is taken from the
/// largest).
fn effects(
    r: &crate::syntax::ast::Rule,
    names: &[(String, String)],
    types: &[&str],
) -> Vec<(f64, String)> {
    let mut out: Vec<(f64, String)> = Vec::new();
    for o in &r.outcomes {
        let p = o.probability.node.get();
        if let OutcomeEffect::Changes(c) = &o.effect
            && p > 0.0
        {
            let lits: Vec<String> = c
                .literals
                .iter()
                .filter(|l| !types.contains(&l.atom.predicate.node.as_str()))
                .map(|l| literal(l, names))
                .collect();
            if !lits.is_empty() {
                out.push((p, and(&lits)));
            }
        }
    }
    let sum: f64 = out.iter().map(|(p, _)| p).sum();
    if sum > 1.0
        && let Some(max) = out.iter_mut().max_by(|a, b| a.0.total_cmp(&b.0))
    {
        max.0 -= sum - 1.0;
    }
    out
}

/// The PPDDL domain of `model` over `domain`'s types and predicates.
pub fn ppddl_domain(model: &Model, domain: &Domain) -> String {
    let model = &crate::syntax::canonical_model(model);
    let types: Vec<&str> = domain.types.iter().map(|t| t.node.as_str()).collect();
    let typed = !types.is_empty();
    let any = |t: &Option<String>| t.clone().unwrap_or_else(|| "object".to_string());
    let mut s = String::new();
    let _ = writeln!(
        s,
        "; capel model `{}` (domain `{}`) as a PPDDL domain: one action per NID rule.",
        model.name.node, domain.name.node
    );
    for line in [
        "; Preconditions: the action's objects are graspable, all variables name distinct",
        "; objects, the deictic restrictions and the context hold. Noise outcomes and the",
        "; rest of each rule's probability are no change. Not expressed: that a deictic",
        "; reference picks out exactly one object, and that two rules of one action covering",
        "; a state leave it unchanged (capel's default rule).",
    ] {
        let _ = writeln!(s, "{line}");
    }
    let _ = writeln!(s, "(define (domain {})", ppddl_domain_name(model, domain));
    let _ = writeln!(
        s,
        "  (:requirements :strips{} :equality :negative-preconditions :probabilistic-effects :rewards)",
        if typed { " :typing" } else { "" }
    );
    if typed {
        let _ = writeln!(s, "  (:types {} - object)", types.join(" "));
    }
    let param = |name: &str, ty: &str| {
        if typed {
            format!("?{name} - {ty}")
        } else {
            format!("?{name}")
        }
    };
    let mut preds: Vec<String> = vec![format!("({GRASPABLE} {})", param("o", "object"))];
    for p in &domain.predicates {
        let params: Vec<String> = (0..p.arity())
            .map(|i| param(&format!("a{i}"), "object"))
            .collect();
        preds.push(
            format!("({} {})", p.name.node, params.join(" "))
                .trim_end()
                .replace(" )", ")"),
        );
    }
    let _ = writeln!(s, "  (:predicates {})", preds.join(" "));
    for a in &model.actions {
        for (ri, r) in a.rules.iter().enumerate() {
            let rule_name = format!("{}-r{}", ppddl_name(&a.name.node), ri + 1);
            // Variables in binding order, named as the learner names them.
            let names: Vec<(String, String)> = r
                .bound_variables()
                .iter()
                .enumerate()
                .map(|(i, v)| (v.to_string(), var_name(i)))
                .collect();
            let arity = r.action.args.len();
            let mut pre: Vec<&Literal> = Vec::new();
            for d in &r.deictic {
                pre.extend(d.restriction.literals.iter());
            }
            pre.extend(r.context.literals.iter());
            let effects = effects(r, &names, &types);
            if effects.is_empty() {
                let _ = writeln!(s, "  ; {rule_name}: predicts no change, not exported");
                continue;
            }
            let choices: Option<Vec<Vec<Option<String>>>> = if typed {
                names
                    .iter()
                    .map(|(v, _)| type_choices(v, &pre, &types))
                    .collect()
            } else {
                Some(vec![vec![None]; names.len()])
            };
            let Some(choices) = choices else {
                let _ = writeln!(
                    s,
                    "  ; {rule_name}: its type literals contradict each other, not exported"
                );
                continue;
            };
            let variants = product(&choices);
            let mut body: Vec<String> = Vec::new();
            for (n, _) in names.iter().take(arity) {
                body.push(format!("({GRASPABLE} {})", term(&Term::var(n), &names)));
            }
            let effect = format!(
                "(and (probabilistic {}))",
                effects
                    .iter()
                    .map(|(p, e)| format!("{} {e}", decimal(*p)))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            for (vi, variant) in variants.iter().enumerate() {
                let name = if variants.len() == 1 {
                    rule_name.clone()
                } else {
                    format!("{rule_name}-t{}", vi + 1)
                };
                let params: Vec<String> = names
                    .iter()
                    .zip(variant)
                    .map(|((_, n), t)| param(n, &any(t)))
                    .collect();
                let mut conds = body.clone();
                for i in 0..names.len() {
                    for j in i + 1..names.len() {
                        let (ti, tj) = (&variant[i], &variant[j]);
                        if ti.is_some() && tj.is_some() && ti != tj {
                            continue; // different types: distinct already
                        }
                        conds.push(format!("(not (= ?{} ?{}))", names[i].1, names[j].1));
                    }
                }
                for l in &pre {
                    if typed && types.contains(&l.atom.predicate.node.as_str()) {
                        continue; // the parameter types say it
                    }
                    conds.push(literal(l, &names));
                }
                let _ = writeln!(s, "  (:action {name}");
                let _ = writeln!(s, "    :parameters ({})", params.join(" "));
                let _ = writeln!(s, "    :precondition {}", and(&conds));
                let _ = writeln!(s, "    :effect {effect})");
            }
        }
    }
    s.push_str(")\n");
    s
}

/// `(pred a b)` as its predicate and arguments.
fn split_atom(a: &str) -> Option<(&str, Vec<&str>)> {
    let inner = a.trim().strip_prefix('(')?.strip_suffix(')')?;
    let mut parts = inner.split_whitespace();
    let pred = parts.next()?;
    Some((pred, parts.collect()))
}

/// The PPDDL problem of `task` for the domain `ppddl_domain` writes for `domain`:
/// typed objects, the graspable ones and the non-type atoms as the initial state, the
/// goal with a reward of 1 for reaching it, and the task's action limit as a horizon
/// comment (PPDDL has no horizon).
pub fn ppddl_problem(task: &Task, domain: &Domain, domain_name: &str) -> String {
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

/// The name `ppddl_domain` gives the domain of `model`.
pub fn ppddl_domain_name(model: &Model, domain: &Domain) -> String {
    ppddl_name(&format!("{}-{}", domain.name.node, model.name.node))
}
