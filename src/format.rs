//! `capel fmt`'s library step: a file's canonical text, refused when the printer would
//! drop one of its comments (comments inside a form, or after its last item).

use std::path::{Path, PathBuf};

use crate::load::parse_path;
use crate::syntax::{Diagnostics, Problem, Span, print_checked};

/// A file and its canonical form.
#[derive(Clone, Debug)]
pub struct Formatted {
    pub path: PathBuf,
    pub text: String,
    /// Whether `text` differs from the file's.
    pub changed: bool,
}

/// Reads, parses and prints one file. Problems: syntax errors, a printer that does not
/// reparse to the same file, comments that would be dropped.
pub fn format_path(path: &Path) -> Result<Formatted, Diagnostics> {
    let loaded = parse_path(path)?;
    let name = path.display().to_string();
    let text = print_checked(&loaded.file, &name)?;
    let before = comment_spans(&loaded.text);
    let after = comment_spans(&text).len();
    if after < before.len() {
        // Point at the first comment that was not kept.
        let kept: Vec<&str> = comment_texts(&text);
        let lost = before
            .iter()
            .find(|s| !kept.contains(&loaded.text[s.start..s.end].trim()))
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

fn comment_texts(text: &str) -> Vec<&str> {
    comment_spans(text)
        .into_iter()
        .map(|s| text[s.start..s.end].trim())
        .collect()
}
