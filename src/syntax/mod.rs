//! The capel language: text -> spanned AST -> text.
//!
//! Step one, [`parse`]: pest pairs from `grammar/capel.pest` become the AST of [`ast`]
//! (nothing else touches pest). Step two, [`print`]: the canonical printer, which reparses
//! its own output as a soundness check. Errors become miette diagnostics ([`diagnostics`]).

pub mod ast;
mod real;
mod span;

pub use real::{DECIMALS, Real, round_distribution};
pub use span::{Loc, Span, Spanned};
