//! A model: learned (or hand-written) actions, each with its NID rule set.
//!
//! ```text
//! (model box-handle :domain furniture :strategy capel-simul :k 9 :seed 3 :loss 412.07
//!   (action c3 :direction (0.12 0.24 0.96) :experiences 57
//!     (rule
//!       :action (c3 ?x)
//!       :deictic ((?y (and (plane ?y) (jointClosed ?y))))
//!       :context (and (handle ?x) (jointOpen ?x))
//!       :outcomes ((0.59 (and (jointOpen ?y) (not (jointClosed ?y))))
//!                  (0.4 (and))
//!                  (0.01 noise)))
//!     (default :outcomes ((0.97 (and)) (0.03 noise)))))
//! ```

use super::comments::Comments;
use super::formula::{Atom, Conjunction, Ident, Literal, Term};
use super::semantics::Semantics;
use crate::syntax::real::Real;
use crate::syntax::span::{Loc, Spanned};

/// `(model NAME :domain D ... (action ...)...)`: learned actions with their rules, as
/// `capel learn` prints them.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The model's name.
    pub name: Ident,
    /// How the model was learned, and its losses.
    pub header: ModelHeader,
    /// The learned actions, each with its rule set.
    pub actions: Vec<LearnedAction>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the whole form was written.
    pub loc: Loc,
}

/// The `:key value` pairs after the model's name, printed in this field order.
/// Only `:domain` is required.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelHeader {
    /// The domain whose symbols the rules use.
    pub domain: Ident,
    /// What the outcomes mean (`pasula` or `changes`, [`Semantics`]);
    /// a model without it reads as `pasula`.
    pub coverage: Option<Ident>,
    /// The experience file the model was learned from.
    pub data: Option<Spanned<String>>,
    /// `capel-simul`, `act-eff`, `eff-act`, `action-only`, `effect-only`, `random`, or
    /// `rules` for a model learned without clustering.
    pub strategy: Option<Ident>,
    /// The number of learned actions (clusters) asked for.
    pub k: Option<Spanned<u64>>,
    /// The learner's random seed.
    pub seed: Option<Spanned<u64>>,
    /// The clustering's iteration limit per optimisation phase.
    pub iterations: Option<Spanned<u64>>,
    /// The rule learner's complexity penalty (Pasula's alpha).
    pub alpha: Option<Spanned<Real>>,
    /// The weight of the multi-effect penalty in the loss (paper: 1).
    pub beta: Option<Spanned<Real>>,
    /// The noise outcome's probability of any one successor state.
    pub p_min: Option<Spanned<Real>>,
    /// Which multi-effect penalty was used (`specialise` or `printed`).
    pub eff: Option<Ident>,
    /// The total loss of Eq. 2 and its terms.
    pub loss: Option<Spanned<Real>>,
    /// The action (direction) term of the loss.
    pub loss_action: Option<Spanned<Real>>,
    /// The likelihood term of the loss.
    pub loss_likelihood: Option<Spanned<Real>>,
    /// The rule complexity term of the loss.
    pub loss_penalty: Option<Spanned<Real>>,
    /// The multi-effect penalty term of the loss.
    pub loss_eff: Option<Spanned<Real>>,
    /// Which experiences the printed rule sets were learned from: `nearest` (every
    /// experience whose nearest centroid the action's is) or `members` (the cluster's).
    pub final_models: Option<Ident>,
    /// The loss of Eq. 2 of the printed rule sets on the experiences they were learned
    /// from, and its likelihood term.
    pub final_loss: Option<Spanned<Real>>,
    /// The likelihood term of `final_loss`.
    pub final_loss_likelihood: Option<Spanned<Real>>,
    /// The rule learner's alpha for the printed rule sets when it differs from the
    /// clustering's `:alpha` (chosen by cross-validation: `:folds`, `:validation-ll`).
    pub final_alpha: Option<Spanned<Real>>,
    /// When `:alpha` was chosen by cross-validation: the number of folds, and the
    /// held-out log-likelihood at that alpha (summed over folds and actions).
    pub folds: Option<Spanned<u64>>,
    /// The held-out log-likelihood at the chosen alpha.
    pub validation_ll: Option<Spanned<Real>>,
    /// How the learner priced the default rule's examples (`fitted` or `prada`).
    pub default_cost: Option<Ident>,
    /// The pseudo-count of the Dirichlet prior the printed probabilities were refitted
    /// with (absent: maximum likelihood).
    pub prior: Option<Spanned<Real>>,
}

/// `(action c3 :direction (x y z) :experiences 57 RULE... DEFAULT)`.
#[derive(Clone, Debug, PartialEq)]
pub struct LearnedAction {
    /// The learned action's name, `c1`..`cK`.
    pub name: Ident,
    /// The domain action template this action instantiates, when it is not itself a
    /// domain action (`:template push`); defaults to the domain's only template.
    pub template: Option<Ident>,
    /// The learned centroid: a unit vector in the grasped object's frame.
    pub direction: Option<Spanned<[Real; 3]>>,
    /// How many experiences the action's cluster holds.
    pub experiences: Option<Spanned<u64>>,
    /// The action's NID rules.
    pub rules: Vec<RuleDecl>,
    /// The rule for examples no rule (or several) covers; none when omitted.
    pub default: Option<DefaultRuleDecl>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the whole form was written.
    pub loc: Loc,
}

/// One NID rule.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleDecl {
    /// An optional name, `(rule open-handle :action ...)`.
    pub name: Option<Ident>,
    /// `(c3 ?x)`: the action symbol and its argument variables.
    pub action: Atom,
    /// Deictic references, each binding a new variable to the unique object that
    /// satisfies its restriction.
    pub deictic: Vec<DeicticRef>,
    /// The literals that must hold for the rule to apply.
    pub context: Conjunction,
    /// The outcomes, the noise outcome (if any) among them.
    pub outcomes: Vec<OutcomeDecl>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the whole form was written.
    pub loc: Loc,
}

/// `(?y (and (plane ?y) (jointClosed ?y)))`.
#[derive(Clone, Debug, PartialEq)]
pub struct DeicticRef {
    /// The variable the reference binds, without its `?`.
    pub var: Ident,
    /// What picks out the object: it must hold of exactly one.
    pub restriction: Conjunction,
    /// Where the reference was written.
    pub loc: Loc,
}

/// `(0.59 (and (jointOpen ?y) (not (jointClosed ?y))))`: a probability and the literals
/// that change (`(and)` is the no-change outcome).
#[derive(Clone, Debug, PartialEq)]
pub struct OutcomeDecl {
    /// The outcome's probability.
    pub probability: Spanned<Real>,
    /// The literals it changes, or noise.
    pub effect: OutcomeEffect,
    /// `:support N`: how many of the experiences the model was learned from the outcome
    /// explains (noise: how many no other outcome of its rule explains).
    pub support: Option<Spanned<u64>>,
    /// Where the outcome was written.
    pub loc: Loc,
}

/// What an outcome does.
#[derive(Clone, Debug, PartialEq)]
pub enum OutcomeEffect {
    /// The literals that change; `(and)` changes nothing.
    Changes(Conjunction),
    /// Anything may happen (Pasula's noise outcome).
    Noise,
}

/// `(default :outcomes ((0.97 (and)) (0.03 noise)))`: the rule for examples that no
/// rule, or more than one, covers. It predicts no change or noise.
#[derive(Clone, Debug, PartialEq)]
pub struct DefaultRuleDecl {
    /// The outcomes: no change and noise only.
    pub outcomes: Vec<OutcomeDecl>,
    /// Where the whole form was written.
    pub loc: Loc,
}

impl ModelHeader {
    /// The semantics `:coverage` names; Pasula's when it is absent (or unknown: the
    /// checker reports that).
    pub fn semantics(&self) -> Semantics {
        self.coverage
            .as_ref()
            .and_then(|c| Semantics::from_name(&c.node))
            .unwrap_or_default()
    }
}

impl RuleDecl {
    /// The number of literals in context and deictic restrictions (the PEN term).
    pub fn literal_count(&self) -> usize {
        self.context.literals.len()
            + self
                .deictic
                .iter()
                .map(|d| d.restriction.literals.len())
                .sum::<usize>()
    }

    /// All outcome literals that change, outcome by outcome (noise excluded).
    pub fn changes(&self) -> impl Iterator<Item = &[Literal]> {
        self.outcomes.iter().filter_map(|o| match &o.effect {
            OutcomeEffect::Changes(c) => Some(c.literals.as_slice()),
            OutcomeEffect::Noise => None,
        })
    }
}

impl OutcomeDecl {
    /// An outcome with `probability`, no support count and no span.
    pub fn new(probability: f64, effect: OutcomeEffect) -> Self {
        OutcomeDecl {
            probability: Spanned::unspanned(Real(probability)),
            effect,
            support: None,
            loc: Loc::default(),
        }
    }

    /// Whether it is the noise outcome.
    pub fn is_noise(&self) -> bool {
        matches!(self.effect, OutcomeEffect::Noise)
    }
}

impl RuleDecl {
    /// The rule's variables in binding order: action arguments, then deictic references.
    pub fn bound_variables(&self) -> Vec<&str> {
        let mut vars: Vec<&str> = Vec::new();
        for arg in &self.action.args {
            if let Term::Var(v) = arg
                && !vars.contains(&v.node.as_str())
            {
                vars.push(&v.node);
            }
        }
        for d in &self.deictic {
            if !vars.contains(&d.var.node.as_str()) {
                vars.push(&d.var.node);
            }
        }
        vars
    }
}
