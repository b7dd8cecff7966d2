//! The capel language: text -> spanned AST -> text.
//!
//! Step one, [`parse_file`]: pest pairs from `grammar/capel.pest` become the AST of
//! [`ast`] (nothing else touches pest). Step two, [`print_file`]: the canonical printer,
//! which reparses its own output as a soundness check. Errors are [`Diagnostics`].

pub mod ast;
mod diagnostics;
mod names;
mod nearest;
mod parse;
mod real;
mod span;

pub use diagnostics::{Diagnostics, Fix, Problem, Source, line_source, source};
pub use names::{is_name, reads_as_name};
pub use nearest::{closest, edit_distance};
pub use parse::{
    DEFAULT_MAX_ACTIONS, EXPECTATION_KINDS, Partial, parse_domain, parse_file, parse_formula,
    parse_model, parse_partial, parse_scenario, property_keys,
};
pub use real::{DECIMALS, Real, round_distribution};
pub use span::{Loc, Span, Spanned};
mod canonical;
mod inline;
mod print;

pub use canonical::{canonical, canonical_model, natural_cmp};
pub use inline::{
    atom as print_atom, conj as print_conjunction, literal as print_literal, term as print_term,
};
pub use print::{print_checked, print_file, print_model};
