//! Error recovery: after a syntax error the item it is in is set aside (blanked, so every
//! offset stays put) or a missing `)` is supplied, and the file is parsed again. One
//! mistake then hides neither the other items' syntax errors nor their semantic checks.

use super::nesting::forms;
use crate::syntax::ast::File;
use crate::syntax::diagnostics::{Diagnostics, Problem};
use crate::syntax::span::Span;

/// How many syntax errors one file reports before giving up.
pub const MAX_SYNTAX_ERRORS: usize = 10;

/// A file parsed as far as it goes: the AST of what parsed, and every problem found.
#[derive(Debug)]
pub struct Partial {
    /// `None` when nothing could be recovered.
    pub file: Option<File>,
    /// Syntax errors and problems found while building the AST.
    pub problems: Diagnostics,
    /// Comments no item holds (inside a form, after its last item), which printing the
    /// file drops, in file order.
    pub dropped_comments: Vec<Span>,
    /// The items set aside, with the names they declared.
    skipped: Vec<(Span, Vec<String>)>,
}

impl Partial {
    pub(super) fn new(
        file: Option<File>,
        problems: Vec<Problem>,
        skipped: Vec<(Span, Vec<String>)>,
    ) -> Self {
        Partial {
            file,
            problems: Diagnostics::new(problems),
            dropped_comments: Vec::new(),
            skipped,
        }
    }

    pub(super) fn dropping(mut self, comments: Vec<Span>) -> Self {
        self.dropped_comments = comments;
        self
    }

    /// The problems a semantic check of [`Partial::file`] found that have a cause of
    /// their own: not about a name given a default because its value was bad, not at a
    /// problem already reported, not about an item set aside.
    pub fn independent(&self, checked: Diagnostics) -> Diagnostics {
        let overlaps =
            |a: Span, b: Span| a.start < b.end.max(b.start + 1) && b.start < a.end.max(a.start + 1);
        let kept = checked.problems.into_iter().filter(|p| {
            p.span != Span::default()
                && !self
                    .problems
                    .problems
                    .iter()
                    .any(|q| overlaps(p.span, q.span))
                && !self.skipped.iter().any(|(span, names)| {
                    overlaps(p.span, *span)
                        || names.iter().any(|n| p.message.contains(&format!("`{n}`")))
                })
        });
        Diagnostics::new(kept.collect())
    }
}

/// Changes `work` so that parsing can go on past the error pest reported at `at`:
/// supplies the `)` of the form `unclosed` says is open, or blanks the item around `at`.
/// Returns the item set aside (if any), or `None` when nothing can be done.
pub(super) fn repair(
    work: &mut String,
    at: usize,
    unclosed: bool,
) -> Option<Option<(Span, Vec<String>)>> {
    if unclosed {
        // Put the `)` in the whitespace before the token the parser stopped at.
        let before = work[..at].char_indices().next_back();
        if let Some((i, c)) = before
            && c.is_ascii_whitespace()
        {
            work.replace_range(i..i + 1, ")");
            return Some(None);
        }
    }
    let all = forms(work);
    let item = |depth: usize| {
        all.iter()
            .filter(|f| f.depth == depth && f.open <= at && at <= f.close)
            .find(|f| depth == 2 || is_item_head(&work[f.open + 1..]))
            .copied()
    };
    let form = item(3).or_else(|| item(2))?;
    let mut names: Vec<String> = head_name(&work[form.open + 1..]).into_iter().collect();
    names.extend(
        all.iter()
            .filter(|f| f.depth == form.depth + 1 && form.open < f.open && f.close < form.close)
            .filter_map(|f| head_name(&work[f.open + 1..])),
    );
    let blank: String = work[form.open..=form.close]
        .bytes()
        .map(|b| if b == b'\n' { '\n' } else { ' ' })
        .collect();
    work.replace_range(form.open..=form.close, &blank);
    Some(Some((Span::new(form.open, form.close + 1), names)))
}

/// An item starts with a word (`(rule`, `(o3`, `(jointOpen`), not a number or a list.
fn is_item_head(rest: &str) -> bool {
    rest.trim_start()
        .starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
}

/// The name an item declares: its first word after a leading keyword.
fn head_name(rest: &str) -> Option<String> {
    const KEYWORDS: &[&str] = &[
        "action", "rule", "default", "lock", "block", "config", "task",
    ];
    let words = rest
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter(|w| !w.is_empty())
        .take(2)
        .collect::<Vec<_>>();
    let word = match words.as_slice() {
        [k, name, ..] if KEYWORDS.contains(k) => name,
        [name, ..] => name,
        [] => return None,
    };
    word.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        .then(|| word.to_string())
}
