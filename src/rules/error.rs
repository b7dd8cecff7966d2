//! Errors converting model ASTs into rule sets.

use miette::Diagnostic;
use thiserror::Error;

use crate::logic::LogicError;
use crate::syntax::Span;

#[derive(Debug, Error, Diagnostic)]
pub enum RuleError {
    #[error(transparent)]
    #[diagnostic(transparent)]
    Logic(#[from] LogicError),

    #[error("variable `?{name}` is not bound by the action or a deictic reference before use")]
    #[diagnostic(
        code(capel::rules::unbound_variable),
        help("bind it with `:deictic ((?{name} ...))` or add it to the action")
    )]
    UnboundVariable {
        name: String,
        #[label("used here")]
        span: Span,
    },

    #[error("action arguments must be variables, found `{name}`")]
    #[diagnostic(
        code(capel::rules::constant_argument),
        help("write `?{name}` and restrict it in the context")
    )]
    ConstantArgument {
        name: String,
        #[label("a constant")]
        span: Span,
    },

    #[error("action argument `?{name}` appears twice")]
    #[diagnostic(
        code(capel::rules::duplicate_argument),
        help("give every action argument its own variable")
    )]
    DuplicateArgument {
        name: String,
        #[label("again here")]
        span: Span,
    },

    #[error("rule for `{found}` inside action `{expected}`")]
    #[diagnostic(
        code(capel::rules::wrong_action),
        help("a rule's `:action` must name the action it belongs to")
    )]
    WrongAction {
        expected: String,
        found: String,
        #[label("here")]
        span: Span,
    },

    #[error("the default rule can only predict no change or noise")]
    #[diagnostic(
        code(capel::rules::default_changes),
        help("write `(default :outcomes ((P (and)) (Q noise)))`")
    )]
    DefaultChanges {
        #[label("this outcome changes literals")]
        span: Span,
    },

    #[error("a rule binds at most {max} variables")]
    #[diagnostic(
        code(capel::rules::too_many_variables),
        help("drop deictic references")
    )]
    TooManyVariables { max: usize },
}
