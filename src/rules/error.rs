//! Errors converting model ASTs into rule sets.

use miette::Diagnostic;
use thiserror::Error;

use crate::logic::LogicError;
use crate::syntax::Span;

/// What can be wrong with a rule or model when it becomes a rule set.
#[derive(Debug, Error, Diagnostic)]
pub enum RuleError {
    /// A literal or symbol the logic layer rejects.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Logic(#[from] LogicError),

    /// A variable used before the action or a deictic reference binds it.
    #[error("variable `?{name}` is not bound by the action or a deictic reference before use")]
    #[diagnostic(
        code(capel::rules::unbound_variable),
        help("bind it with `:deictic ((?{name} ...))` or add it to the action")
    )]
    UnboundVariable {
        /// The variable's name, without `?`.
        name: String,
        /// Where it is used.
        #[label("used here")]
        span: Span,
    },

    /// An action argument that is a constant, not a variable.
    #[error("action arguments must be variables, found `{name}`")]
    #[diagnostic(
        code(capel::rules::constant_argument),
        help("write `?{name}` and restrict it in the context")
    )]
    ConstantArgument {
        /// The constant.
        name: String,
        /// Where it stands.
        #[label("a constant")]
        span: Span,
    },

    /// An action argument variable that appears twice.
    #[error("action argument `?{name}` appears twice")]
    #[diagnostic(
        code(capel::rules::duplicate_argument),
        help("give every action argument its own variable")
    )]
    DuplicateArgument {
        /// The variable's name, without `?`.
        name: String,
        /// Where it appears again.
        #[label("again here")]
        span: Span,
    },

    /// A rule whose `:action` is not the action it is listed under.
    #[error("rule for `{found}` inside action `{expected}`")]
    #[diagnostic(
        code(capel::rules::wrong_action),
        help("a rule's `:action` must name the action it belongs to")
    )]
    WrongAction {
        /// The action it is listed under.
        expected: String,
        /// The action it names.
        found: String,
        /// Where it names it.
        #[label("here")]
        span: Span,
    },

    /// A default rule with an outcome that changes literals.
    #[error("the default rule can only predict no change or noise")]
    #[diagnostic(
        code(capel::rules::default_changes),
        help("write `(default :outcomes ((P (and)) (Q noise)))`")
    )]
    DefaultChanges {
        /// The outcome.
        #[label("this outcome changes literals")]
        span: Span,
    },

    /// A rule with more variables than a substitution holds.
    #[error("a rule binds at most {max} variables")]
    #[diagnostic(
        code(capel::rules::too_many_variables),
        help("drop deictic references")
    )]
    TooManyVariables {
        /// The most variables a rule may bind.
        max: usize,
    },
}
