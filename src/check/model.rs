//! Model checks: actions against the domain's templates, rules' symbols and variables,
//! outcome probabilities and contradictions.

use super::checker::Checker;
use super::words::{list, plural};
use crate::syntax::ast::{
    Conjunction, DefaultRuleDecl, Domain, LearnedAction, Model, OutcomeDecl, OutcomeEffect,
    RuleDecl, Term,
};
use crate::syntax::{Problem, Span};

/// The strategies a model header may name.
pub const STRATEGIES: &[&str] = &[
    "capel-simul",
    "act-eff",
    "eff-act",
    "action-only",
    "effect-only",
    "random",
    "rules",
    "libprada",
];

/// What a model header's `:final` may name (see `cluster::FinalModels`).
pub const FINAL_MODELS: &[&str] = &["nearest", "members"];

/// Probabilities must sum to one within this, after the printer's rounding.
const SUM_TOLERANCE: f64 = 1e-6;

/// A model read from libPRADA (`:strategy libprada`) keeps libPRADA's printed
/// probabilities, three significant digits each (below 0.001 printed as 0): they sum to
/// one within this per outcome.
const LIBPRADA_TOLERANCE_PER_OUTCOME: f64 = 1e-3;

impl Checker {
    pub(super) fn model(&mut self, m: &Model, d: &Domain) {
        if let Some(s) = &m.header.strategy
            && !STRATEGIES.contains(&s.node.as_str())
        {
            self.report(
                Problem::error(
                    "capel::check::strategy",
                    format!("unknown strategy `{}`", s.node),
                    s.span,
                )
                .label("not a strategy")
                .help(format!("use one of {}", list(STRATEGIES))),
            );
        }
        if let Some(f) = &m.header.final_models
            && !FINAL_MODELS.contains(&f.node.as_str())
        {
            self.report(
                Problem::error(
                    "capel::check::final",
                    format!("unknown final models `{}`", f.node),
                    f.span,
                )
                .label("not a kind of final model")
                .help(format!("use one of {}", list(FINAL_MODELS))),
            );
        }
        if let Some(c) = &m.header.coverage
            && crate::logic::Semantics::from_name(&c.node).is_none()
        {
            let names: Vec<&str> = crate::logic::Semantics::ALL
                .iter()
                .map(|s| s.name())
                .collect();
            self.report(
                Problem::error(
                    "capel::check::coverage",
                    format!("unknown coverage semantics `{}`", c.node),
                    c.span,
                )
                .label("not a semantics")
                .help(format!(
                    "use one of {} (`pasula`: an outcome explains a state where its literals hold; `changes`: only where it made them true)",
                    list(&names)
                )),
            );
        }
        self.unique("action", m.actions.iter().map(|a| &a.name));
        self.libprada = m
            .header
            .strategy
            .as_ref()
            .is_some_and(|s| s.node == "libprada");
        for a in &m.actions {
            self.learned_action(a, d);
        }
        self.libprada = false;
    }

    fn learned_action(&mut self, a: &LearnedAction, d: &Domain) {
        // The template gives the arity: the action itself, a named template, or the only one.
        let template = match &a.template {
            Some(t) => {
                let found = d.action(&t.node);
                if found.is_none() {
                    self.unknown_action(t, d);
                }
                found
            }
            None => d.action(&a.name.node).or(if d.actions.len() == 1 {
                d.actions.first()
            } else {
                None
            }),
        };
        if template.is_none() && a.template.is_none() {
            let names: Vec<&str> = d.actions.iter().map(|x| x.name.node.as_str()).collect();
            self.report(
                Problem::error(
                    "capel::check::undeclared-action",
                    format!("action `{}` is neither a domain action nor says which template it instantiates", a.name.node),
                    a.name.span,
                )
                .label("which template?")
                .help(format!("add `:template NAME` with one of {}", list(&names))),
            );
        }
        if let Some(dir) = &a.direction {
            let [x, y, z] = dir.node.map(|r| r.get());
            let norm = (x * x + y * y + z * z).sqrt();
            if (norm - 1.0).abs() > 1e-2 {
                self.report(
                    Problem::error(
                        "capel::check::direction",
                        format!("the direction has length {norm:.4}, not 1"),
                        dir.span,
                    )
                    .label("not a unit vector")
                    .help("divide the vector by its length"),
                );
            }
        }
        self.unique("rule", a.rules.iter().filter_map(|r| r.name.as_ref()));
        for r in &a.rules {
            self.rule(r, a, template.map(|t| t.arity()), d);
        }
        if let Some(def) = &a.default {
            self.default_rule(def);
        }
    }

    fn unknown_action(&mut self, name: &crate::syntax::ast::Ident, d: &Domain) {
        let names: Vec<&str> = d.actions.iter().map(|x| x.name.node.as_str()).collect();
        self.report(
            Problem::error(
                "capel::check::undeclared-action",
                format!("action `{}` is not declared", name.node),
                name.span,
            )
            .label("not in the domain")
            .help(format!(
                "domain `{}` declares {}",
                d.name.node,
                list(&names)
            )),
        );
    }

    fn rule(&mut self, r: &RuleDecl, a: &LearnedAction, arity: Option<usize>, d: &Domain) {
        self.rule_action(r, a, arity);
        let act = &r.action;
        // Bound variables, in binding order.
        let mut bound: Vec<&str> = Vec::new();
        for t in &act.args {
            match t {
                Term::Var(v) if bound.contains(&v.node.as_str()) => self.report(
                    Problem::error(
                        "capel::check::variable",
                        format!("`?{}` is an argument twice", v.node),
                        v.span,
                    )
                    .label("repeated")
                    .help("give each action argument its own variable"),
                ),
                Term::Var(v) => bound.push(&v.node),
                Term::Const(c) => self.constant_in_rule(c.span, &c.node),
            }
        }
        for dref in &r.deictic {
            if bound.contains(&dref.var.node.as_str()) {
                self.report(
                    Problem::error(
                        "capel::check::variable",
                        format!("`?{}` is bound twice", dref.var.node),
                        dref.var.span,
                    )
                    .label("already bound")
                    .help("a deictic reference introduces a new variable; pick a fresh name"),
                );
            }
            bound.push(&dref.var.node);
            if !dref.restriction.literals.iter().any(|l| {
                l.positive
                    && l.atom
                        .args
                        .iter()
                        .any(|t| t.ident().node == dref.var.node && t.is_var())
            }) {
                self.report(
                    Problem::error(
                        "capel::check::deictic",
                        format!(
                            "the restriction of `?{}` does not mention it in a positive literal",
                            dref.var.node
                        ),
                        dref.loc.0,
                    )
                    .label("cannot pick out an object")
                    .help(format!(
                        "restrict `?{}` with a positive literal such as `(plane ?{})`",
                        dref.var.node, dref.var.node
                    )),
                );
            }
            self.rule_formula(&dref.restriction, &bound, d);
        }
        self.rule_formula(&r.context, &bound, d);
        for o in &r.outcomes {
            if let OutcomeEffect::Changes(c) = &o.effect {
                self.rule_formula(c, &bound, d);
            }
        }
        let span = r.loc.0;
        self.outcomes(&r.outcomes, Span::new(span.start, span.start + 5), false);
    }

    /// A rule's `:action` names its learned action, with the action's arity.
    fn rule_action(&mut self, r: &RuleDecl, a: &LearnedAction, arity: Option<usize>) {
        let act = &r.action;
        if !act.predicate.node.is_empty() && act.predicate.node != a.name.node {
            self.report(
                Problem::error(
                    "capel::check::rule-action",
                    format!(
                        "a rule of action `{}` is written for `{}`",
                        a.name.node, act.predicate.node
                    ),
                    act.predicate.span,
                )
                .label("a different action")
                .help(format!(
                    "write `:action ({} ...)` or move the rule into `(action {} ...)`",
                    a.name.node, act.predicate.node
                )),
            );
        }
        if let Some(n) = arity
            && n != act.args.len()
            && !act.predicate.node.is_empty()
        {
            self.report(
                Problem::error(
                    "capel::check::arity",
                    format!(
                        "action `{}` takes {n} argument{}, but is given {}",
                        a.name.node,
                        plural(n),
                        act.args.len()
                    ),
                    act.loc.0,
                )
                .label(format!(
                    "{} argument{}",
                    act.args.len(),
                    plural(act.args.len())
                ))
                .help(format!("give the action exactly {n} variable{}", plural(n))),
            );
        }
    }

    fn constant_in_rule(&mut self, span: Span, name: &str) {
        self.report(
            Problem::error("capel::check::constant", format!("a rule cannot name object `{name}`"), span)
                .label("a constant")
                .help("rules speak of variables: use an action argument or a `:deictic` reference such as `(?y (and (plane ?y)))`"),
        );
    }

    fn rule_formula(&mut self, c: &Conjunction, bound: &[&str], d: &Domain) {
        for l in &c.literals {
            self.literal_symbol(l, d);
            for t in &l.atom.args {
                match t {
                    Term::Var(v) if !bound.contains(&v.node.as_str()) => self.report(
                        Problem::error("capel::check::unbound", format!("variable `?{}` is never bound", v.node), v.span)
                            .label("unbound")
                            .help(format!(
                                "bind `?{}` as an action argument or with a deictic reference `:deictic ((?{} RESTRICTION))`",
                                v.node, v.node
                            )),
                    ),
                    Term::Var(_) => {}
                    Term::Const(c) => self.constant_in_rule(c.span, &c.node),
                }
            }
        }
    }

    fn default_rule(&mut self, def: &DefaultRuleDecl) {
        for o in &def.outcomes {
            if let OutcomeEffect::Changes(c) = &o.effect
                && !c.is_empty()
            {
                self.report(
                        Problem::error("capel::check::default-rule", "the default rule predicts a change", o.loc.0)
                            .label("a change")
                            .help("the default rule predicts only no change `(and)` and `noise`; write a rule for this effect"),
                    );
            }
        }
        let span = def.loc.0;
        self.outcomes(&def.outcomes, Span::new(span.start, span.start + 8), true);
    }

    /// Probabilities in [0, 1] summing to one; one noise outcome at most; no outcome that
    /// both adds and deletes a literal; no two outcomes with the same changes.
    fn outcomes(&mut self, os: &[OutcomeDecl], head: Span, is_default: bool) {
        self.probabilities(os, head, is_default);
        self.changes(os);
    }

    /// Probabilities in [0, 1] summing to one (within libPRADA's rounding for its
    /// models), and at least one outcome.
    fn probabilities(&mut self, os: &[OutcomeDecl], head: Span, is_default: bool) {
        let mut sum = 0.0;
        for o in os {
            let p = o.probability.node.quantized();
            sum += p;
            if !(0.0..=1.0).contains(&p) {
                self.report(
                    Problem::error(
                        "capel::check::probability",
                        format!("probability {} is not between 0 and 1", o.probability.node),
                        o.probability.span,
                    )
                    .label("out of range")
                    .help("outcome probabilities lie in [0, 1] and sum to 1"),
                );
            }
        }
        let tolerance = if self.libprada {
            SUM_TOLERANCE + LIBPRADA_TOLERANCE_PER_OUTCOME * os.len() as f64
        } else {
            SUM_TOLERANCE
        };
        if !os.is_empty() && (sum - 1.0).abs() > tolerance {
            let span = os
                .first()
                .map(|o| o.loc.0)
                .unwrap_or(head)
                .join(os.last().map(|o| o.loc.0).unwrap_or(head));
            self.report(
                Problem::error(
                    "capel::check::probability-sum",
                    format!("outcome probabilities sum to {}, not 1", fmt_sum(sum)),
                    span,
                )
                .label("these outcomes")
                .help(format!(
                    "adjust them so they sum to 1 (now off by {})",
                    fmt_sum(sum - 1.0)
                )),
            );
        }
        if os.is_empty() {
            self.report(
                Problem::error(
                    "capel::check::no-outcomes",
                    "the rule has no outcomes",
                    head,
                )
                .label("no outcomes")
                .help(if is_default {
                    "write `:outcomes ((1.0 (and)))`"
                } else {
                    "give at least one outcome, e.g. `(1.0 (and))`"
                }),
            );
        }
    }

    /// One noise outcome at most; no outcome that both adds and deletes a literal; no two
    /// outcomes with the same changes.
    fn changes(&mut self, os: &[OutcomeDecl]) {
        let noises: Vec<&OutcomeDecl> = os.iter().filter(|o| o.is_noise()).collect();
        if let Some(second) = noises.get(1) {
            self.report(
                Problem::error("capel::check::outcome", "two noise outcomes", second.loc.0)
                    .label("second noise outcome")
                    .help("merge them into one, adding their probabilities"),
            );
        }
        let mut seen: Vec<Vec<String>> = Vec::new();
        for o in os {
            let OutcomeEffect::Changes(c) = &o.effect else {
                continue;
            };
            for (i, l) in c.literals.iter().enumerate() {
                if c.literals[..i]
                    .iter()
                    .any(|m| m.atom == l.atom && m.positive != l.positive)
                {
                    self.report(
                        Problem::error(
                            "capel::check::contradiction",
                            format!("the outcome both adds and deletes `{}`", crate::syntax::print_atom(&l.atom)),
                            l.span(),
                        )
                        .label("contradicts an earlier literal")
                        .help("an outcome changes each atom one way: keep the addition or the deletion"),
                    );
                }
            }
            let mut key: Vec<String> = c
                .literals
                .iter()
                .map(crate::syntax::print_literal)
                .collect();
            key.sort();
            key.dedup();
            if seen.contains(&key) {
                self.report(
                    Problem::error(
                        "capel::check::outcome",
                        "two outcomes make the same changes",
                        o.loc.0,
                    )
                    .label("same changes as an earlier outcome")
                    .help("merge them into one outcome, adding their probabilities"),
                );
            } else {
                seen.push(key);
            }
        }
    }
}

fn fmt_sum(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0');
    if s.ends_with('.') {
        format!("{s}0")
    } else {
        s.to_string()
    }
}
