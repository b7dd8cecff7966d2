//! The relational core: interned symbols, ground atoms, closed-world states, lifted
//! literals, substitutions and matching. It hands [`crate::rules`] integer-only data, so
//! no string work happens while rules are scored or learned.

mod atom;
mod error;
mod example;
mod literal;
mod matching;
mod state;
mod substitution;
mod symbols;

pub use crate::syntax::ast::Semantics;
pub use atom::{GroundAtom, parse_ground_atom};
pub use error::LogicError;
pub use example::Example;
pub use literal::{Arg, Lit};
pub use matching::{
    Binding, bind, bind_joint, holds_all, outcome_explains, outcome_makes_change, resolve_reference,
};
pub use state::State;
pub use substitution::Substitution;
pub use symbols::{ActionId, MAX_ARITY, ObjId, PredId, Symbols};
