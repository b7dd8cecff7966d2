//! Errors raised while interning symbols and reading ground atoms.

use miette::Diagnostic;
use thiserror::Error;

/// Why a name or an atom could not be turned into integers (each with its own code).
#[derive(Clone, Debug, Error, Diagnostic, PartialEq, Eq)]
pub enum LogicError {
    #[error("unknown predicate `{name}`")]
    #[diagnostic(
        code(capel::logic::unknown_predicate),
        help("declare it in the domain's `:predicates` or `:types`")
    )]
    /// A predicate (or type) the domain does not declare.
    UnknownPredicate {
        /// The name as written.
        name: String,
    },

    #[error("`{name}` takes {expected} argument(s), found {found}")]
    #[diagnostic(
        code(capel::logic::arity),
        help("check the predicate's declaration in the domain")
    )]
    /// A predicate given the wrong number of arguments.
    Arity {
        /// The predicate.
        name: String,
        /// Its declared arity.
        expected: usize,
        /// The arguments given.
        found: usize,
    },

    #[error("unknown action `{name}`")]
    #[diagnostic(
        code(capel::logic::unknown_action),
        help("declare it in the domain with `(:action {name} ?o)`")
    )]
    /// An action the domain does not declare.
    UnknownAction {
        /// The name as written.
        name: String,
    },

    #[error("`{text}` is not a ground atom")]
    #[diagnostic(
        code(capel::logic::bad_atom),
        help("write a ground atom as `(predicate object ...)`, e.g. `(jointClosed o3)`")
    )]
    /// Text that is not `(predicate object ...)`.
    BadAtom {
        /// The text read.
        text: String,
    },

    #[error("predicate `{name}` has arity {arity}; capel supports at most {max}")]
    #[diagnostic(
        code(capel::logic::arity_limit),
        help("split the relation into predicates of lower arity")
    )]
    /// A predicate of more arguments than packed atoms hold ([`crate::logic::MAX_ARITY`]).
    ArityLimit {
        /// The predicate.
        name: String,
        /// Its declared arity.
        arity: usize,
        /// The most capel holds.
        max: usize,
    },

    #[error("too many {what} (at most {max})")]
    #[diagnostic(
        code(capel::logic::symbol_limit),
        help("capel interns symbols as 15-bit integers")
    )]
    /// More symbols of one kind than 15 bits number.
    TooMany {
        /// `predicates`, `objects` or `actions`.
        what: &'static str,
        /// The most capel holds.
        max: usize,
    },

    #[error("the domain declares {count} actions; say which one each experience used")]
    #[diagnostic(
        code(capel::logic::ambiguous_action),
        help("add an `\"action\"` field to every experience")
    )]
    /// An experience without an action name in a domain of several actions.
    AmbiguousAction {
        /// How many actions the domain declares.
        count: usize,
    },
}
