//! Comments that ride along in the AST, so that the printer can keep them.

/// Whole-line comments (without the leading `;` and one space) attached to the item that
/// follows them.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Comments(pub Vec<String>);

impl Comments {
    /// Whether no comment lines are attached.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}
