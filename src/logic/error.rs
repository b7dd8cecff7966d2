//! Errors raised while interning symbols and reading ground atoms.

use miette::Diagnostic;
use thiserror::Error;

#[derive(Clone, Debug, Error, Diagnostic, PartialEq, Eq)]
pub enum LogicError {
    #[error("unknown predicate `{name}`")]
    #[diagnostic(
        code(capel::logic::unknown_predicate),
        help("declare it in the domain's `:predicates` or `:types`")
    )]
    UnknownPredicate { name: String },

    #[error("`{name}` takes {expected} argument(s), found {found}")]
    #[diagnostic(
        code(capel::logic::arity),
        help("check the predicate's declaration in the domain")
    )]
    Arity {
        name: String,
        expected: usize,
        found: usize,
    },

    #[error("unknown action `{name}`")]
    #[diagnostic(
        code(capel::logic::unknown_action),
        help("declare it in the domain with `(:action {name} ?o)`")
    )]
    UnknownAction { name: String },

    #[error("`{text}` is not a ground atom")]
    #[diagnostic(
        code(capel::logic::bad_atom),
        help("write a ground atom as `(predicate object ...)`, e.g. `(jointClosed o3)`")
    )]
    BadAtom { text: String },

    #[error("predicate `{name}` has arity {arity}; capel supports at most {max}")]
    #[diagnostic(
        code(capel::logic::arity_limit),
        help("split the relation into predicates of lower arity")
    )]
    ArityLimit {
        name: String,
        arity: usize,
        max: usize,
    },

    #[error("too many {what} (at most {max})")]
    #[diagnostic(
        code(capel::logic::symbol_limit),
        help("capel interns symbols as 15-bit integers")
    )]
    TooMany { what: &'static str, max: usize },

    #[error("the domain declares {count} actions; say which one each experience used")]
    #[diagnostic(
        code(capel::logic::ambiguous_action),
        help("add an `\"action\"` field to every experience")
    )]
    AmbiguousAction { count: usize },
}
