//! The spanned AST of every capel file kind, one file per concept.
//!
//! Built by [`crate::syntax::parse_file`], printed by [`crate::syntax::print_file`].

mod comments;
mod domain;
mod formula;
mod model;
mod scenario;
mod semantics;

pub use comments::Comments;

pub use domain::{ActionDecl, Domain, PredicateDecl};
pub use formula::{Atom, Conjunction, Ident, Literal, Term};
pub use model::{
    DefaultRuleDecl, DeicticRef, LearnedAction, Model, ModelHeader, OutcomeDecl, OutcomeEffect,
    RuleDecl,
};
pub use scenario::{
    Block, CollectPlan, Config, DEFAULT_SETTLE_TOLERANCE, Expect, Expectation, JointBound,
    JointSetting, Lock, ModelInstance, ObjectDecl, PoseSetting, Relation, Scenario, Task,
};
pub use semantics::Semantics;

use super::span::Spanned;

/// One parsed file: which kind it is follows from its first keyword.
#[derive(Clone, Debug, PartialEq)]
#[expect(
    clippy::large_enum_variant,
    reason = "one value per file read; boxing the model would cost every user a deref"
)]
pub enum File {
    /// A `(domain ...)` file.
    Domain(Domain),
    /// A `(model ...)` file: learned rules.
    Model(Model),
    /// A `(scenario ...)` file.
    Scenario(Scenario),
}

impl File {
    /// `domain`, `model` or `scenario`: the keyword that opens the file.
    pub fn kind(&self) -> &'static str {
        match self {
            File::Domain(_) => "domain",
            File::Model(_) => "model",
            File::Scenario(_) => "scenario",
        }
    }

    /// The name the file gives itself, e.g. `furniture`.
    pub fn name(&self) -> &Ident {
        match self {
            File::Domain(d) => &d.name,
            File::Model(m) => &m.name,
            File::Scenario(s) => &s.name,
        }
    }
}

/// A `Spanned` list, for sections whose position matters in diagnostics.
pub type SpannedVec<T> = Spanned<Vec<T>>;
