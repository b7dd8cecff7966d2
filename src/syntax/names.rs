//! What the grammar's `name` rule accepts (`grammar/capel.pest`), for text that does not
//! go through the parser: experience fields, model names from file stems, renames.

/// Whether `s` has the shape of a name, `[A-Za-z_][A-Za-z0-9_-]*`.
pub fn is_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'))
}

/// Whether the grammar reads `s` as a name: its shape, and not a reserved word.
pub fn reads_as_name(s: &str) -> bool {
    is_name(s) && !matches!(s, "and" | "not" | "noise")
}
