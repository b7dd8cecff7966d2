//! The parser pest derives from `grammar/capel.pest`. Its `Rule` enum names grammar
//! rules; the builders use it as `G` so that it never meets the AST's rules.

/// The derived parser; `CapelParser::parse(Rule::file, text)` gives a file's pairs.
#[derive(pest_derive::Parser)]
#[grammar = "../grammar/capel.pest"]
pub struct CapelParser;
