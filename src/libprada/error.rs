//! The one error of every libPRADA conversion: text that is not libPRADA's format, or
//! input the other format cannot express.

use miette::Diagnostic;
use thiserror::Error;

/// Why a libPRADA file cannot be read, or a capel file cannot be written as one.
#[derive(Debug, Error, Diagnostic)]
pub enum LibpradaError {
    /// The text is not libPRADA's format.
    #[error("line {line}: {message}")]
    #[diagnostic(
        code(capel::libprada::syntax),
        help(
            "libPRADA rules are `ACTION:`/`CONTEXT:`/`OUTCOMES:` blocks; experiences are a state line, an action line `push(12)` and a state line"
        )
    )]
    Syntax {
        /// The line (1-based).
        line: usize,
        /// What is wrong there.
        message: String,
    },

    /// The input says something the other format cannot (more objects or variables than
    /// libPRADA numbers, objects named in a rule, `# capel:` comments that hold no model).
    #[error("{message}")]
    #[diagnostic(code(capel::libprada::unsupported), help("{help}"))]
    Unsupported {
        /// What cannot be converted.
        message: String,
        /// How to get a file that converts.
        help: String,
    },
}

impl LibpradaError {
    pub(super) fn syntax(line: usize, message: impl Into<String>) -> Self {
        LibpradaError::Syntax {
            line,
            message: message.into(),
        }
    }

    pub(super) fn unsupported(message: impl Into<String>, help: impl Into<String>) -> Self {
        LibpradaError::Unsupported {
            message: message.into(),
            help: help.into(),
        }
    }
}
