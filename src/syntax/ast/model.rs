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

#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub name: Ident,
    pub header: ModelHeader,
    pub actions: Vec<LearnedAction>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// The `:key value` pairs after the model's name, printed in this field order.
/// Only `:domain` is required.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelHeader {
    pub domain: Ident,
    /// What the outcomes mean (`pasula` or `changes`, [`Semantics`]);
    /// a model without it reads as `pasula`.
    pub coverage: Option<Ident>,
    /// The experience file the model was learned from.
    pub data: Option<Spanned<String>>,
    /// `capel-simul`, `act-eff`, `eff-act`, `action-only`, `effect-only`, `random`, or
    /// `rules` for a model learned without clustering.
    pub strategy: Option<Ident>,
    pub k: Option<Spanned<u64>>,
    pub seed: Option<Spanned<u64>>,
    pub iterations: Option<Spanned<u64>>,
    pub alpha: Option<Spanned<Real>>,
    pub beta: Option<Spanned<Real>>,
    pub p_min: Option<Spanned<Real>>,
    /// Which multi-effect penalty was used (`specialise` or `printed`).
    pub eff: Option<Ident>,
    /// The total loss of Eq. 2 and its terms.
    pub loss: Option<Spanned<Real>>,
    pub loss_action: Option<Spanned<Real>>,
    pub loss_likelihood: Option<Spanned<Real>>,
    pub loss_penalty: Option<Spanned<Real>>,
    pub loss_eff: Option<Spanned<Real>>,
    /// Which experiences the printed rule sets were learned from: `nearest` (every
    /// experience whose nearest centroid the action's is) or `members` (the cluster's).
    pub final_models: Option<Ident>,
    /// The loss of Eq. 2 of the printed rule sets on the experiences they were learned
    /// from, and its likelihood term.
    pub final_loss: Option<Spanned<Real>>,
    pub final_loss_likelihood: Option<Spanned<Real>>,
    /// The rule learner's alpha for the printed rule sets when it differs from the
    /// clustering's `:alpha` (chosen by cross-validation: `:folds`, `:validation-ll`).
    pub final_alpha: Option<Spanned<Real>>,
    /// When `:alpha` was chosen by cross-validation: the number of folds, and the
    /// held-out log-likelihood at that alpha (summed over folds and actions).
    pub folds: Option<Spanned<u64>>,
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
    pub name: Ident,
    /// The domain action template this action instantiates, when it is not itself a
    /// domain action (`:template push`); defaults to the domain's only template.
    pub template: Option<Ident>,
    /// The learned centroid: a unit vector in the grasped object's frame.
    pub direction: Option<Spanned<[Real; 3]>>,
    /// How many experiences the action's cluster holds.
    pub experiences: Option<Spanned<u64>>,
    pub rules: Vec<RuleDecl>,
    pub default: Option<DefaultRuleDecl>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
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
    pub context: Conjunction,
    /// The outcomes, the noise outcome (if any) among them.
    pub outcomes: Vec<OutcomeDecl>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// `(?y (and (plane ?y) (jointClosed ?y)))`.
#[derive(Clone, Debug, PartialEq)]
pub struct DeicticRef {
    pub var: Ident,
    pub restriction: Conjunction,
    pub loc: Loc,
}

/// `(0.59 (and (jointOpen ?y) (not (jointClosed ?y))))`: a probability and the literals
/// that change (`(and)` is the no-change outcome).
#[derive(Clone, Debug, PartialEq)]
pub struct OutcomeDecl {
    pub probability: Spanned<Real>,
    pub effect: OutcomeEffect,
    /// `:support N`: how many of the experiences the model was learned from the outcome
    /// explains (noise: how many no other outcome of its rule explains).
    pub support: Option<Spanned<u64>>,
    pub loc: Loc,
}

#[derive(Clone, Debug, PartialEq)]
pub enum OutcomeEffect {
    Changes(Conjunction),
    Noise,
}

/// `(default :outcomes ((0.97 (and)) (0.03 noise)))`: the rule for examples that no
/// rule, or more than one, covers. It predicts no change or noise.
#[derive(Clone, Debug, PartialEq)]
pub struct DefaultRuleDecl {
    pub outcomes: Vec<OutcomeDecl>,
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
    pub fn new(probability: f64, effect: OutcomeEffect) -> Self {
        OutcomeDecl {
            probability: Spanned::unspanned(Real(probability)),
            effect,
            support: None,
            loc: Loc::default(),
        }
    }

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
