//! Parentheses outside strings and comments, found before pest runs: the nesting depth
//! (pest and the builder recurse once per level, so depth is bounded up front) and the
//! form a missing `)` left open.

use crate::syntax::diagnostics::Problem;
use crate::syntax::span::Span;

/// The deepest nesting a file may have. Real files nest about seven levels deep.
pub const MAX_DEPTH: usize = 100;

/// The parentheses of `text` outside strings and comments: (byte offset, opens).
fn parens(text: &str) -> impl Iterator<Item = (usize, bool)> + '_ {
    let mut in_string = false;
    let mut in_comment = false;
    text.char_indices().filter_map(move |(i, c)| {
        match c {
            '\n' => {
                in_string = false;
                in_comment = false;
            }
            _ if in_comment => {}
            '"' => in_string = !in_string,
            _ if in_string => {}
            ';' => in_comment = true,
            '(' => return Some((i, true)),
            ')' => return Some((i, false)),
            _ => {}
        }
        None
    })
}

/// A problem at the first `(` nested deeper than [`MAX_DEPTH`], if any.
pub fn too_deep(text: &str) -> Option<Problem> {
    let mut depth = 0usize;
    for (i, open) in parens(text) {
        if open {
            depth += 1;
            if depth > MAX_DEPTH {
                return Some(
                    Problem::error(
                        "capel::syntax::depth",
                        format!("parentheses nested more than {MAX_DEPTH} deep"),
                        Span::new(i, i + 1),
                    )
                    .label("too deep")
                    .help("capel forms nest a few levels deep; look for a run of `(` without their `)`"),
                );
            }
        } else {
            depth = depth.saturating_sub(1);
        }
    }
    None
}

/// When `text` has more `(` than `)`: the innermost form still open at byte `at`, where
/// the parser gave up. That is where a `)` is missing.
pub fn unclosed_at(text: &str, at: usize) -> Option<usize> {
    let (opens, closes) =
        parens(text).fold(
            (0usize, 0usize),
            |(o, c), (_, open)| {
                if open { (o + 1, c) } else { (o, c + 1) }
            },
        );
    if opens <= closes {
        return None;
    }
    let mut stack = Vec::new();
    for (i, open) in parens(text).take_while(|&(i, _)| i < at) {
        if open {
            stack.push(i);
        } else {
            stack.pop();
        }
    }
    stack.pop()
}

/// A parenthesised form: where it opens and closes, and how deep (the root is 1).
#[derive(Clone, Copy, Debug)]
pub struct Form {
    pub open: usize,
    pub close: usize,
    pub depth: usize,
}

/// Every closed form of `text`, in the order they close.
pub fn forms(text: &str) -> Vec<Form> {
    let mut stack = Vec::new();
    let mut out = Vec::new();
    for (i, open) in parens(text) {
        if open {
            stack.push(i);
        } else if let Some(o) = stack.pop() {
            out.push(Form {
                open: o,
                close: i,
                depth: stack.len() + 1,
            });
        }
    }
    out
}
