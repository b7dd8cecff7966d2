//! The PPDDL domain of a model: its header, types and predicates, and its actions in
//! one of the two forms.

use std::fmt::Write as _;

use super::learned_actions::learned_actions;
use super::rule_actions::rule_actions;
use super::sexpr::{GRASPABLE, ppddl_name};
use super::writer::Writer;
use crate::syntax::ast::{Domain, Model};

/// How [`ppddl_domain`] writes a model's rules.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PpddlForm {
    /// One action per learned action `ck(?x)`; each rule is a conditional effect whose
    /// condition is that the rule, and no other rule of the action, covers the state
    /// (its deictic variables bound by a `forall` effect: at most one binding satisfies
    /// it). Readers need `:conditional-effects` (plado, Fast Downward after
    /// determinisation); the size grows with the rules, quadratically at most.
    #[default]
    Actions,
    /// One action per rule and typing of its variables, capel's semantics as quantified
    /// preconditions; for readers without conditional effects (pddlgym). The number of
    /// actions grows with the product of the variables' type choices.
    Rules,
}

/// The PPDDL domain of `model` over `domain`'s types and predicates, in `form`.
pub fn ppddl_domain(model: &Model, domain: &Domain, form: PpddlForm) -> String {
    let model = &crate::syntax::canonical_model(model);
    let types: Vec<&str> = domain.types.iter().map(|t| t.node.as_str()).collect();
    let typed = !types.is_empty();
    let w = Writer {
        types: &types,
        typed,
        tests: form == PpddlForm::Actions,
    };
    let mut s = String::new();
    let (what, lines, conditional): (&str, &[&str], &str) = match form {
        PpddlForm::Rules => (
            "one action per NID rule",
            &[
                "; Preconditions are what capel's grounding requires of a rule instance: the action's",
                "; objects are graspable, all variables name distinct objects, each deictic reference",
                "; picks out exactly one object (no other satisfies its restriction), the context",
                "; holds, and no other rule of the action covers the state (capel's default rule, no",
                "; change, takes states two rules cover). Noise outcomes and the rest of each rule's",
                "; probability are no change.",
            ],
            "",
        ),
        PpddlForm::Actions => (
            "one action per learned action",
            &[
                "; The precondition is that the action's objects are graspable. Each rule is one",
                "; conditional effect, its deictic variables bound by `forall`: it applies when its",
                "; variables name distinct objects, each deictic reference picks out exactly one",
                "; object (no other satisfies its restriction), the context holds, and no other rule",
                "; of the action covers the state. When no rule applies (capel's default rule, also",
                "; for states two rules cover) nothing changes. Type literals are written as",
                "; `(exists (?ty - T) (= ?v ?ty))`. Noise outcomes and the rest of each rule's",
                "; probability are no change.",
            ],
            " :conditional-effects",
        ),
    };
    let _ = writeln!(
        s,
        "; capel model `{}` (domain `{}`) as a PPDDL domain: {what}.",
        model.name.node, domain.name.node
    );
    for line in lines {
        let _ = writeln!(s, "{line}");
    }
    let _ = writeln!(s, "(define (domain {})", ppddl_domain_name(model, domain));
    let _ = writeln!(
        s,
        "  (:requirements :strips{} :equality :negative-preconditions :disjunctive-preconditions :quantified-preconditions{conditional} :probabilistic-effects :rewards)",
        if typed { " :typing" } else { "" }
    );
    if typed {
        // Flat types (every parameter and quantified variable has a domain type);
        // `object`, the predicates' argument type, is listed for readers that want every
        // type declared.
        let _ = writeln!(s, "  (:types {} object)", types.join(" "));
    }
    let mut preds: Vec<String> = vec![format!("({GRASPABLE} {})", w.typed_var("?o", &None))];
    for p in &domain.predicates {
        let params: Vec<String> = (0..p.arity())
            .map(|i| w.typed_var(&format!("?a{i}"), &None))
            .collect();
        preds.push(
            format!("({} {})", p.name.node, params.join(" "))
                .trim_end()
                .replace(" )", ")"),
        );
    }
    let _ = writeln!(s, "  (:predicates {})", preds.join(" "));
    match form {
        PpddlForm::Rules => rule_actions(model, &w, &mut s),
        PpddlForm::Actions => learned_actions(model, &w, &mut s),
    }
    s.push_str(")\n");
    s
}

/// The name `ppddl_domain` gives the domain of `model`.
pub fn ppddl_domain_name(model: &Model, domain: &Domain) -> String {
    ppddl_name(&format!("{}-{}", domain.name.node, model.name.node))
}
