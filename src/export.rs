//! Export: a model as a PPDDL domain (`:probabilistic-effects`), and a planning task as
//! a PPDDL problem, for planners outside capel.
//!
//! Each NID rule becomes one action `ck-rN` whose parameters are the rule's variables
//! (action arguments, then deictic references), whose precondition is the context and
//! the deictic restrictions, and whose effect is `probabilistic` over the outcomes that
//! change something. The noise outcome is folded into "no change", as is the rest of the
//! probability mass; the default rule, which predicts no change, becomes no action.
//! PPDDL cannot say that a deictic reference picks out exactly one object, nor that the
//! rules of an action cover an example uniquely: the exported domain lets a rule apply
//! for every binding that satisfies it.

use std::fmt::Write as _;

use crate::rules::var_name;
use crate::syntax::ast::{Conjunction, Domain, Literal, Model, OutcomeEffect, Term};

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

fn conj(lits: &[&Literal], names: &[(String, String)]) -> String {
    let parts: Vec<String> = lits.iter().map(|l| literal(l, names)).collect();
    format!("(and {})", parts.join(" ")).replace("(and )", "(and)")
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

/// The PPDDL domain of `model` over `domain`'s predicates.
pub fn ppddl_domain(model: &Model, domain: &Domain) -> String {
    let model = &crate::syntax::canonical_model(model);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "; capel model `{}` (domain `{}`) as a PPDDL domain.",
        model.name.node, domain.name.node
    );
    let _ = writeln!(
        s,
        "; One action per NID rule. Noise outcomes are folded into no change, and so is the"
    );
    let _ = writeln!(
        s,
        "; rest of each rule's probability. Deictic references are parameters whose"
    );
    let _ = writeln!(
        s,
        "; restrictions are preconditions; PPDDL cannot require them to pick out exactly one object."
    );
    let _ = writeln!(
        s,
        "(define (domain {})",
        ppddl_name(&format!("{}-{}", domain.name.node, model.name.node))
    );
    let _ = writeln!(
        s,
        "  (:requirements :probabilistic-effects :negative-preconditions)"
    );
    let mut preds: Vec<String> = domain
        .types
        .iter()
        .map(|t| format!("({} ?o)", t.node))
        .collect();
    for p in &domain.predicates {
        let params: Vec<String> = (0..p.arity()).map(|i| format!("?a{i}")).collect();
        preds.push(format!("({} {})", p.name.node, params.join(" ")).replace(" )", ")"));
    }
    let _ = writeln!(s, "  (:predicates {})", preds.join(" "));
    for a in &model.actions {
        for (ri, r) in a.rules.iter().enumerate() {
            // Variables in binding order, named as the learner names them.
            let names: Vec<(String, String)> = r
                .bound_variables()
                .iter()
                .enumerate()
                .map(|(i, v)| (v.to_string(), var_name(i)))
                .collect();
            let params: Vec<String> = names.iter().map(|(_, n)| format!("?{n}")).collect();
            let mut pre: Vec<&Literal> = Vec::new();
            for d in &r.deictic {
                pre.extend(d.restriction.literals.iter());
            }
            pre.extend(r.context.literals.iter());
            let _ = writeln!(s, "  (:action {}-r{}", ppddl_name(&a.name.node), ri + 1);
            let _ = writeln!(s, "    :parameters ({})", params.join(" "));
            let _ = writeln!(s, "    :precondition {}", conj(&pre, &names));
            let mut effects: Vec<String> = Vec::new();
            for o in &r.outcomes {
                if let OutcomeEffect::Changes(c) = &o.effect
                    && !c.is_empty()
                {
                    let lits: Vec<&Literal> = c.literals.iter().collect();
                    effects.push(format!("{} {}", o.probability.node, conj(&lits, &names)));
                }
            }
            if effects.is_empty() {
                let _ = writeln!(s, "    :effect (and))");
            } else {
                let _ = writeln!(s, "    :effect (probabilistic {}))", effects.join(" "));
            }
        }
    }
    s.push_str(")\n");
    s
}

/// A PPDDL problem: `objects`, the initial `atoms` (as text, `(jointClosed o3)`), the goal.
pub fn ppddl_problem(
    name: &str,
    domain_name: &str,
    objects: &[&str],
    atoms: &[String],
    goal: &Conjunction,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "(define (problem {})", ppddl_name(name));
    let _ = writeln!(s, "  (:domain {})", ppddl_name(domain_name));
    let _ = writeln!(s, "  (:objects {})", objects.join(" "));
    let _ = writeln!(s, "  (:init {})", atoms.join(" "));
    let lits: Vec<&Literal> = goal.literals.iter().collect();
    let _ = writeln!(s, "  (:goal {}))", conj(&lits, &[]));
    s
}

/// The name `ppddl_domain` gives the domain of `model`.
pub fn ppddl_domain_name(model: &Model, domain: &Domain) -> String {
    ppddl_name(&format!("{}-{}", domain.name.node, model.name.node))
}
