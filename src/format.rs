//! `capel fmt`'s library step: a file's canonical text, refused when the printer would
//! drop one of its comments (comments inside a form, or after its last item).

use std::path::{Path, PathBuf};

use crate::load::parse_text;
use crate::syntax::{Diagnostics, Problem, Span, print_checked};

/// A file and its canonical form.
#[derive(Clone, Debug)]
pub struct Formatted {
    /// The file (`-`: standard input).
    pub path: PathBuf,
    /// Its canonical text.
    pub text: String,
    /// Whether `text` differs from the file's.
    pub changed: bool,
}

/// Reads, parses and prints one file. Problems: syntax errors, a printer that does not
/// reparse to the same file, comments that would be dropped.
pub fn format_path(path: &Path) -> Result<Formatted, Diagnostics> {
    format_text(path, crate::load::read_text(path)?)
}

/// [`format_path`] of `text`, the contents of `path` (an editor's unsaved buffer).
pub fn format_text(path: &Path, text: String) -> Result<Formatted, Diagnostics> {
    let loaded = parse_text(path, text)?;
    let name = path.display().to_string();
    let text = print_checked(&loaded.file, &name)?;
    let before = comment_spans(&loaded.text);
    let after = comment_spans(&text).len();
    if after < before.len() {
        // Point at the first comment the parser did not keep (by place: its text may
        // appear again elsewhere).
        let lost = crate::syntax::parse_partial(&loaded.text, &name)
            .dropped_comments
            .first()
            .copied()
            .unwrap_or_default();
        let n = before.len() - after;
        return Err(Problem::error(
            "capel::fmt::comment",
            format!("formatting would drop {n} comment{}", if n == 1 { "" } else { "s" }),
            lost,
        )
        .label("not kept")
        .help("the printer keeps whole-line comments written before an item; move this one onto its own line before the item it describes")
        .in_source(&loaded.src)
        .into());
    }
    Ok(Formatted {
        path: path.to_path_buf(),
        changed: text != loaded.text,
        text,
    })
}

/// The spans of the `;` comments in a capel text (strings may hold `;`).
fn comment_spans(text: &str) -> Vec<Span> {
    let mut spans = Vec::new();
    let mut in_string = false;
    let mut start = None;
    for (i, c) in text.char_indices() {
        match (start, c) {
            (Some(s), '\n') => {
                spans.push(Span::new(s, i));
                start = None;
            }
            (Some(_), _) => {}
            (None, '"') => in_string = !in_string,
            (None, ';') if !in_string => start = Some(i),
            (None, '\n') => in_string = false,
            _ => {}
        }
    }
    if let Some(s) = start {
        spans.push(Span::new(s, text.len()));
    }
    spans
}

#[cfg(test)]
#[allow(clippy::panic, reason = "test code: a failure should stop the run")]
mod tests {
    use super::*;

    #[test]
    fn a_dropped_comment_is_reported_where_it_is_even_when_its_text_repeats() {
        // The first `; note` precedes an item and is kept; the second follows the last
        // item of a form and would be dropped.
        let text = "; note\n(domain d\n  (:types t)\n  (:predicates\n    (p ?o) ; note\n  ))\n";
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let path = dir.path().join("d.capel");
        std::fs::write(&path, text).unwrap_or_else(|e| panic!("{e}"));
        let Err(diags) = format_path(&path) else {
            panic!("formatting dropped a comment without a report");
        };
        let problem = &diags.problems[0];
        let second = text.rfind("; note").unwrap_or_default();
        assert_eq!(problem.code, "capel::fmt::comment");
        assert_eq!(problem.span.start, second, "{}", diags.render_plain());
    }
}
