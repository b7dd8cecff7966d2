//! Model (rule) files: the header's properties, learned actions, NID rules and their
//! default rules.

use pest::iterators::Pair;

use super::builder::{Builder, Form, children, ident, span_of, variable};
use super::grammar::Rule as G;
use crate::syntax::ast::{
    Atom, Comments, Conjunction, DefaultRuleDecl, DeicticRef, Ident, LearnedAction, Model,
    ModelHeader, OutcomeDecl, OutcomeEffect, RuleDecl,
};
use crate::syntax::diagnostics::Problem;
use crate::syntax::real::Real;
use crate::syntax::span::{Loc, Span, Spanned};

pub(super) const MODEL_KEYS: &[&str] = &[
    ":domain",
    ":coverage",
    ":prior",
    ":data",
    ":strategy",
    ":k",
    ":seed",
    ":iterations",
    ":alpha",
    ":beta",
    ":p-min",
    ":eff",
    ":loss",
    ":loss-action",
    ":loss-likelihood",
    ":loss-penalty",
    ":loss-eff",
    ":final",
    ":final-loss",
    ":final-loss-likelihood",
    ":final-alpha",
    ":folds",
    ":validation-ll",
    ":default-cost",
];
pub(super) const ACTION_KEYS: &[&str] = &[":template", ":direction", ":experiences"];

impl Builder {
    pub(super) fn model(&mut self, pair: Pair<'_, G>, comments: Comments) -> Model {
        let form = Form::of(pair);
        let (loc, name) = (form.loc, form.name);
        let mut actions = Vec::new();
        for (mut leading, item) in form.children {
            if item.as_rule() == G::learned_action {
                let comments = self.attach(&mut leading);
                actions.push(self.learned_action(item, comments));
            }
        }
        let mut props = self.props("a model", MODEL_KEYS, form.props.into_iter());
        let domain = self.p_name(&mut props, ":domain");
        let header = ModelHeader {
            domain: domain.unwrap_or_else(|| {
                self.problem(
                    Problem::error("capel::syntax::missing-property", "the model names no domain", name.span)
                        .label("this model")
                        .help("add `:domain NAME` after the model's name, e.g. `(model m :domain furniture ...)`"),
                );
                Ident::default()
            }),
            coverage: self.p_name(&mut props, ":coverage"),
            data: self.p_string(&mut props, ":data"),
            strategy: self.p_name(&mut props, ":strategy"),
            k: self.p_int(&mut props, ":k"),
            seed: self.p_int(&mut props, ":seed"),
            iterations: self.p_int(&mut props, ":iterations"),
            alpha: self.p_real(&mut props, ":alpha"),
            beta: self.p_real(&mut props, ":beta"),
            p_min: self.p_real(&mut props, ":p-min"),
            eff: self.p_name(&mut props, ":eff"),
            loss: self.p_real(&mut props, ":loss"),
            loss_action: self.p_real(&mut props, ":loss-action"),
            loss_likelihood: self.p_real(&mut props, ":loss-likelihood"),
            loss_penalty: self.p_real(&mut props, ":loss-penalty"),
            loss_eff: self.p_real(&mut props, ":loss-eff"),
            final_models: self.p_name(&mut props, ":final"),
            final_loss: self.p_real(&mut props, ":final-loss"),
            final_loss_likelihood: self.p_real(&mut props, ":final-loss-likelihood"),
            final_alpha: self.p_real(&mut props, ":final-alpha"),
            folds: self.p_int(&mut props, ":folds"),
            validation_ll: self.p_real(&mut props, ":validation-ll"),
            default_cost: self.p_name(&mut props, ":default-cost"),
            prior: self.p_real(&mut props, ":prior"),
        };
        props.finish(self);
        Model {
            name,
            header,
            actions,
            comments,
            loc,
        }
    }

    fn learned_action(&mut self, pair: Pair<'_, G>, comments: Comments) -> LearnedAction {
        let form = Form::of(pair);
        let (loc, name) = (form.loc, form.name);
        let mut rules = Vec::new();
        let mut default: Option<DefaultRuleDecl> = None;
        // A comment before the default rule goes to the rule after it.
        let mut pending = Vec::new();
        for (leading, item) in form.children {
            pending.extend(leading);
            match item.as_rule() {
                G::rule => {
                    let comments = self.attach(&mut pending);
                    rules.push(self.rule(item, comments));
                }
                G::default_rule => {
                    let span = span_of(&item);
                    let d = self.default_rule(item);
                    if let Some(first) = &default {
                        self.problem(
                            Problem::error(
                                "capel::syntax::duplicate-default",
                                format!("action `{}` has two default rules", name.node),
                                span,
                            )
                            .label("second default rule")
                            .help(format!(
                                "keep one; the first starts at byte {}",
                                first.loc.0.start
                            )),
                        );
                    } else {
                        default = Some(d);
                    }
                }
                _ => {}
            }
        }
        let mut props = self.props("an action", ACTION_KEYS, form.props.into_iter());
        let a = LearnedAction {
            name,
            template: self.p_name(&mut props, ":template"),
            direction: self.p_vec3(&mut props, ":direction"),
            experiences: self.p_int(&mut props, ":experiences"),
            rules,
            default,
            comments,
            loc,
        };
        props.finish(self);
        a
    }

    fn rule(&mut self, pair: Pair<'_, G>, comments: Comments) -> RuleDecl {
        let span = span_of(&pair);
        let mut name = None;
        let mut action: Option<Atom> = None;
        let mut deictic: Option<Vec<DeicticRef>> = None;
        let mut context: Option<Conjunction> = None;
        let mut outcomes: Option<Vec<OutcomeDecl>> = None;
        let mut seen: Vec<(&'static str, Span)> = Vec::new();
        for item in children(pair) {
            let clause = match item.as_rule() {
                G::name => {
                    name = Some(ident(&item));
                    continue;
                }
                G::action_clause => ":action",
                G::deictic_clause => ":deictic",
                G::context_clause => ":context",
                G::outcomes_clause => ":outcomes",
                _ => continue,
            };
            let item_span = span_of(&item);
            if let Some((_, first)) = seen.iter().find(|(c, _)| *c == clause) {
                let first = *first;
                self.problem(
                    Problem::error(
                        "capel::syntax::duplicate-clause",
                        format!("the rule has two `{clause}` clauses"),
                        item_span,
                    )
                    .label("second clause")
                    .help(format!(
                        "merge them into the first, at byte {}",
                        first.start
                    )),
                );
                continue;
            }
            seen.push((clause, item_span));
            match item.as_rule() {
                G::action_clause => {
                    action = children(item)
                        .find(|p| p.as_rule() == G::atom)
                        .map(|a| self.atom(a))
                }
                G::deictic_clause => {
                    deictic = Some(
                        children(item)
                            .filter(|p| p.as_rule() == G::deictic_ref)
                            .map(|d| self.deictic_ref(d))
                            .collect(),
                    )
                }
                G::context_clause => {
                    context = children(item)
                        .find(|p| p.as_rule() == G::formula)
                        .map(|f| self.formula(f))
                }
                G::outcomes_clause => outcomes = Some(self.outcomes(item)),
                _ => {}
            }
        }
        let action = action.unwrap_or_else(|| {
            self.problem(
                Problem::error(
                    "capel::syntax::missing-clause",
                    "the rule has no `:action` clause",
                    Span::new(span.start, span.start + 5),
                )
                .label("this rule")
                .help("add `:action (ACTION ?x)` naming the action and its arguments"),
            );
            Atom::new("", vec![])
        });
        let outcomes = outcomes.unwrap_or_else(|| {
            self.problem(
                Problem::error(
                    "capel::syntax::missing-clause",
                    "the rule has no `:outcomes` clause",
                    Span::new(span.start, span.start + 5),
                )
                .label("this rule")
                .help("add `:outcomes ((1.0 (and ...)))` with the rule's outcomes"),
            );
            Vec::new()
        });
        RuleDecl {
            name,
            action,
            deictic: deictic.unwrap_or_default(),
            context: context.unwrap_or_default(),
            outcomes,
            comments,
            loc: Loc(span),
        }
    }

    fn deictic_ref(&mut self, pair: Pair<'_, G>) -> DeicticRef {
        let loc = Loc(span_of(&pair));
        let mut var = Ident::default();
        let mut restriction = Conjunction::default();
        for p in children(pair) {
            match p.as_rule() {
                G::variable => var = variable(&p),
                G::formula => restriction = self.formula(p),
                _ => {}
            }
        }
        DeicticRef {
            var,
            restriction,
            loc,
        }
    }

    fn outcomes(&mut self, pair: Pair<'_, G>) -> Vec<OutcomeDecl> {
        let mut out = Vec::new();
        for o in children(pair).filter(|p| p.as_rule() == G::outcome) {
            let loc = Loc(span_of(&o));
            let mut probability = Spanned::new(Real(0.0), Span::default());
            let mut effect = OutcomeEffect::Changes(Conjunction::default());
            let mut support = None;
            for p in children(o) {
                match p.as_rule() {
                    G::number => probability = Spanned::new(Real(self.real(&p)), span_of(&p)),
                    G::noise => effect = OutcomeEffect::Noise,
                    G::formula => effect = OutcomeEffect::Changes(self.formula(p)),
                    G::outcome_support => support = self.support(p),
                    _ => {}
                }
            }
            out.push(OutcomeDecl {
                probability,
                effect,
                support,
                loc,
            });
        }
        out
    }

    /// The count of `:support N`; a count beyond `u64` is reported.
    fn support(&mut self, pair: Pair<'_, G>) -> Option<Spanned<u64>> {
        let n = children(pair).find(|p| p.as_rule() == G::integer)?;
        let span = span_of(&n);
        match n.as_str().parse::<u64>() {
            Ok(v) => Some(Spanned::new(v, span)),
            Err(_) => {
                self.problem(
                    Problem::error("capel::syntax::number", "the support is too large", span)
                        .label("not a count")
                        .help("a support is a count of experiences, below 2^64"),
                );
                None
            }
        }
    }

    fn default_rule(&mut self, pair: Pair<'_, G>) -> DefaultRuleDecl {
        let loc = Loc(span_of(&pair));
        let outcomes = children(pair)
            .find(|p| p.as_rule() == G::outcomes_clause)
            .map(|o| self.outcomes(o))
            .unwrap_or_default();
        DefaultRuleDecl { outcomes, loc }
    }
}
