//! libPRADA's text formats (Lang's libPRADA and Höfer's fork, `relational::`): NID rule
//! sets (`rules.dat`: `ACTION:`/`CONTEXT:`/`OUTCOMES:` blocks, `<no-change>`,
//! `<noise>`, a `default()` rule), experiences as state-action-state text (`sas_sas`)
//! and the symbol file (`symbols.dat`), read and written to and from capel's model AST,
//! experience records and domains.
//!
//! Names. libPRADA's variables are `X Y Z V W U` (argument indices 0..5) and its
//! objects are integers 10..99; capel's variables are named by binding order (`?x ?y ?z
//! ?w ...`) and its objects by name. An object `oN` with 10 <= N <= 99 is libPRADA's
//! `N`; otherwise objects are numbered from 10 in name order and the numbering is kept
//! in a `# capel objects:` comment, which the reader honours.
//!
//! Semantics (`rules.rs`). libPRADA binds a rule's free (deictic) variables jointly: the
//! rule covers an example when exactly one substitution, with values different from the
//! action's arguments, makes the whole context true (two deictic variables may take one
//! object). capel binds references one after another, each to the one object not yet
//! bound that satisfies its own restriction, then tests the context. A libPRADA rule
//! with at most one deictic variable is read exactly (its restriction is every context
//! literal that mentions the variable); with more, the reference of each variable takes
//! the literals that mention it and earlier variables only, and the converted rule can
//! cover different examples (reported). A capel rule is written with its restrictions
//! and context joined; libPRADA covers the same examples when the rule has at most one
//! reference and its context does not mention it (reported otherwise). capel's model
//! header, directions and per-action default rules, and each rule's split into
//! restrictions and context, go in `# capel` comments that libPRADA skips, so a capel
//! file converted to libPRADA and back is the same model.
//!
//! Files, each importing only those before it: `error`, `text` (literals, object
//! numbers), `blocks` (rule-file text), `rules`, `experiences`, `symbols`; `detect`.

mod blocks;
mod detect;
mod error;
mod experiences;
mod rules;
mod symbols;
mod text;

pub use detect::{FileKind, detect};
pub use error::LibpradaError;
pub use experiences::{experiences_to_sas, sas_to_experiences};
pub use rules::{model_to_prada, prada_to_model};
pub use symbols::{domain_to_symbols, symbols_to_domain};
pub use text::MAX_OBJECTS;
