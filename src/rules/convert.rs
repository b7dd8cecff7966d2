//! Rule sets to and from the model AST. Learned rules name their variables by binding
//! order (action arguments, then deictic references): `x`, `y`, `z`, `w`, `v5`, `v6`...;
//! probabilities are rounded with [`round_distribution`] so the printed ones sum to 1.

use std::collections::HashMap;

use crate::logic::{Arg, Lit, MAX_ARITY, Semantics, Symbols};
use crate::syntax::ast::{self, Atom, Comments, Conjunction, Literal, Term};
use crate::syntax::{Loc, Spanned, round_distribution};

use super::error::RuleError;
use super::outcome::Outcome;
use super::rule::Rule;
use super::rule_set::{DefaultRule, RuleSet, Support};

/// The most variables one rule binds (action arguments and deictic references).
const MAX_VARS: usize = 255;

/// The name of variable `i` in binding order: `x`, `y`, `z`, `w`, then `v5`, `v6`, ...
pub fn var_name(i: usize) -> String {
    match i {
        0 => "x".to_string(),
        1 => "y".to_string(),
        2 => "z".to_string(),
        3 => "w".to_string(),
        _ => format!("v{}", i + 1),
    }
}

fn lit_to_ast(l: Lit, symbols: &Symbols) -> Literal {
    let args = l
        .args()
        .map(|a| match a {
            Arg::Var(v) => Term::var(&var_name(v as usize)),
            Arg::Obj(o) => Term::constant(symbols.object_name(o)),
        })
        .collect();
    Literal {
        positive: l.positive(),
        atom: Atom::new(symbols.predicate_name(l.pred()), args),
    }
}

fn conj(lits: &[Lit], symbols: &Symbols) -> Conjunction {
    Conjunction::new(lits.iter().map(|&l| lit_to_ast(l, symbols)).collect())
}

/// `[(p, Some(changes))..., (p_noise, None)]`, rounded to printed precision, without
/// outcomes that round to zero (noise is always kept), each with its support if given.
fn outcomes_to_ast(
    outcomes: &[(f64, Option<Conjunction>)],
    support: Option<&[u64]>,
) -> Vec<ast::OutcomeDecl> {
    let probs: Vec<f64> = outcomes.iter().map(|(p, _)| p.max(0.0)).collect();
    let rounded = round_distribution(&probs);
    let mut out: Vec<(f64, ast::OutcomeEffect, Option<u64>)> = outcomes
        .iter()
        .zip(rounded)
        .enumerate()
        .filter(|(_, ((_, c), p))| c.is_none() || *p > 0.0)
        .map(|(j, ((_, c), p))| {
            let effect = match c {
                Some(c) => ast::OutcomeEffect::Changes(c.clone()),
                None => ast::OutcomeEffect::Noise,
            };
            (p, effect, support.and_then(|s| s.get(j).copied()))
        })
        .collect();
    // Probability descending, noise last (the printer's canonical order as well).
    out.sort_by(|a, b| {
        let an = matches!(a.1, ast::OutcomeEffect::Noise);
        let bn = matches!(b.1, ast::OutcomeEffect::Noise);
        an.cmp(&bn).then(b.0.total_cmp(&a.0))
    });
    out.into_iter()
        .map(|(p, e, n)| ast::OutcomeDecl {
            support: n.map(Spanned::unspanned),
            ..ast::OutcomeDecl::new(p, e)
        })
        .collect()
}

impl Rule {
    /// The rule as a `(rule ...)` declaration, names from `symbols`.
    pub fn to_ast(&self, symbols: &Symbols) -> ast::RuleDecl {
        self.to_ast_as(symbols, symbols.action_name(self.action))
    }

    /// The rule with its action written as `name` (a learned action `c3`, say).
    pub fn to_ast_as(&self, symbols: &Symbols, name: &str) -> ast::RuleDecl {
        self.to_ast_supported(symbols, name, None)
    }

    /// [`Rule::to_ast_as`] with each outcome's support (the rule's outcomes in order,
    /// then noise).
    fn to_ast_supported(
        &self,
        symbols: &Symbols,
        name: &str,
        support: Option<&Vec<u64>>,
    ) -> ast::RuleDecl {
        let action = Atom::new(
            name,
            (0..self.arity).map(|i| Term::var(&var_name(i))).collect(),
        );
        let deictic = self
            .deictic
            .iter()
            .enumerate()
            .map(|(i, r)| ast::DeicticRef {
                var: Spanned::unspanned(var_name(self.arity + i)),
                restriction: conj(r, symbols),
                loc: Loc::default(),
            })
            .collect();
        let mut outcomes: Vec<(f64, Option<Conjunction>)> = self
            .outcomes
            .iter()
            .map(|o| (o.probability, Some(conj(&o.changes, symbols))))
            .collect();
        outcomes.push((self.noise, None));
        ast::RuleDecl {
            name: None,
            action,
            deictic,
            context: conj(&self.context, symbols),
            outcomes: outcomes_to_ast(&outcomes, support.map(Vec::as_slice)),
            comments: Comments::default(),
            loc: Loc::default(),
        }
    }
}

impl RuleSet {
    /// The rule set as a model action named after its action symbol (no direction or
    /// experience count: callers fill those in).
    pub fn to_ast(&self, symbols: &Symbols) -> ast::LearnedAction {
        self.to_ast_as(symbols, symbols.action_name(self.action), None)
    }

    /// The rule set as model action `name` (e.g. CAPEL's `c3`), optionally recording the
    /// domain action it instantiates (`:template push`); rules then read `(c3 ?x)`.
    pub fn to_ast_as(
        &self,
        symbols: &Symbols,
        name: &str,
        template: Option<&str>,
    ) -> ast::LearnedAction {
        self.to_ast_supported(symbols, name, template, None)
    }

    /// [`RuleSet::to_ast_as`], every outcome with its `:support` when `support` is given.
    pub fn to_ast_supported(
        &self,
        symbols: &Symbols,
        name: &str,
        template: Option<&str>,
        support: Option<&Support>,
    ) -> ast::LearnedAction {
        let default = outcomes_to_ast(
            &[
                (self.default.no_change, Some(Conjunction::default())),
                (self.default.noise, None),
            ],
            support.map(|s| s.default.as_slice()),
        );
        ast::LearnedAction {
            name: Spanned::unspanned(name.to_string()),
            template: template.map(|t| Spanned::unspanned(t.to_string())),
            direction: None,
            experiences: None,
            rules: self
                .rules
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    r.to_ast_supported(symbols, name, support.and_then(|s| s.rules.get(i)))
                })
                .collect(),
            default: Some(ast::DefaultRuleDecl {
                outcomes: default,
                loc: Loc::default(),
            }),
            comments: Comments::default(),
            loc: Loc::default(),
        }
    }

    /// The same rules for another action symbol: a learned action `c3` read back with
    /// [`RuleSet::from_ast`] gets its own symbol; retarget it to its template (`push`) to
    /// match the experiences it was learned from.
    pub fn retarget(&mut self, action: crate::logic::ActionId) {
        self.action = action;
        for r in &mut self.rules {
            r.action = action;
        }
    }

    /// Reads a model action. Its action symbol is interned with the arity of its
    /// template (or of its first rule) when the domain does not declare it.
    pub fn from_ast(
        action: &ast::LearnedAction,
        symbols: &mut Symbols,
    ) -> Result<RuleSet, RuleError> {
        let name = action.name.node.as_str();
        let id = match symbols.action(name) {
            Some(id) => id,
            None => {
                let arity = action
                    .template
                    .as_ref()
                    .and_then(|t| symbols.action(&t.node))
                    .map(|t| symbols.action_arity(t))
                    .or_else(|| action.rules.first().map(|r| r.action.args.len()))
                    .unwrap_or(1);
                symbols.add_action(name, arity)?
            }
        };
        let mut rules = Vec::with_capacity(action.rules.len());
        for r in &action.rules {
            rules.push(rule_from_ast(r, id, name, symbols)?);
        }
        let mut default = DefaultRule {
            no_change: 0.0,
            noise: 0.0,
        };
        match &action.default {
            Some(d) => {
                for o in &d.outcomes {
                    match &o.effect {
                        ast::OutcomeEffect::Noise => default.noise += o.probability.get(),
                        ast::OutcomeEffect::Changes(c) if c.is_empty() => {
                            default.no_change += o.probability.get()
                        }
                        ast::OutcomeEffect::Changes(_) => {
                            return Err(RuleError::DefaultChanges { span: o.loc.0 });
                        }
                    }
                }
            }
            None => default = DefaultRule::default(),
        }
        Ok(RuleSet {
            action: id,
            rules,
            default,
            // The model's `:coverage`, which the caller sets.
            semantics: Semantics::default(),
        })
    }
}

fn rule_from_ast(
    r: &ast::RuleDecl,
    id: crate::logic::ActionId,
    name: &str,
    symbols: &mut Symbols,
) -> Result<Rule, RuleError> {
    if r.action.predicate.node != name {
        return Err(RuleError::WrongAction {
            expected: name.to_string(),
            found: r.action.predicate.node.clone(),
            span: r.action.loc.0,
        });
    }
    let mut vars: HashMap<String, u8> = HashMap::new();
    for arg in &r.action.args {
        match arg {
            Term::Var(v) => {
                if vars.contains_key(&v.node) {
                    return Err(RuleError::DuplicateArgument {
                        name: v.node.clone(),
                        span: v.span,
                    });
                }
                let next = vars.len() as u8;
                vars.insert(v.node.clone(), next);
            }
            Term::Const(c) => {
                return Err(RuleError::ConstantArgument {
                    name: c.node.clone(),
                    span: c.span,
                });
            }
        }
    }
    let arity = vars.len();
    let mut deictic = Vec::with_capacity(r.deictic.len());
    for d in &r.deictic {
        if vars.len() >= MAX_VARS {
            return Err(RuleError::TooManyVariables { max: MAX_VARS });
        }
        let next = vars.len() as u8;
        vars.insert(d.var.node.clone(), next);
        deictic.push(lits_from_ast(&d.restriction, &vars, symbols)?);
    }
    let context = lits_from_ast(&r.context, &vars, symbols)?;
    let mut rule = Rule::new(id, arity, deictic, context);
    rule.noise = 0.0;
    for o in &r.outcomes {
        match &o.effect {
            ast::OutcomeEffect::Noise => rule.noise += o.probability.get(),
            ast::OutcomeEffect::Changes(c) => rule.outcomes.push(Outcome::new(
                lits_from_ast(c, &vars, symbols)?,
                o.probability.get(),
            )),
        }
    }
    Ok(rule)
}

fn lits_from_ast(
    c: &Conjunction,
    vars: &HashMap<String, u8>,
    symbols: &mut Symbols,
) -> Result<Vec<Lit>, RuleError> {
    let mut out = Vec::with_capacity(c.literals.len());
    for l in &c.literals {
        let pname = &l.atom.predicate.node;
        let pred =
            symbols
                .predicate(pname)
                .ok_or_else(|| crate::logic::LogicError::UnknownPredicate {
                    name: pname.clone(),
                })?;
        let expected = symbols.arity(pred);
        if l.atom.args.len() != expected || expected > MAX_ARITY {
            return Err(crate::logic::LogicError::Arity {
                name: pname.clone(),
                expected,
                found: l.atom.args.len(),
            }
            .into());
        }
        let mut args = Vec::with_capacity(expected);
        for t in &l.atom.args {
            args.push(match t {
                Term::Var(v) => {
                    Arg::Var(
                        *vars
                            .get(&v.node)
                            .ok_or_else(|| RuleError::UnboundVariable {
                                name: v.node.clone(),
                                span: v.span,
                            })?,
                    )
                }
                Term::Const(o) => Arg::Obj(symbols.intern_object(&o.node)?),
            });
        }
        out.push(Lit::new(l.positive, pred, &args));
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}
