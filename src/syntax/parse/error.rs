//! Syntax errors: pest's error turned into one [`Problem`] with readable token names.

use super::grammar::{CapelParser, Rule as G};
use super::nesting::unclosed_at;
use crate::syntax::diagnostics::{Fix, Problem, Source};
use crate::syntax::span::Span;
use pest::Parser as _;

/// A readable name for a grammar rule in "expected ..." messages.
fn token_name(r: G) -> String {
    let fixed = match r {
        G::name => "a name",
        G::variable => "a variable (`?x`)",
        G::number => "a number",
        G::integer => "a whole number",
        G::string | G::string_body => "a quoted string",
        G::keyword | G::property => "a `:keyword`",
        G::vector3 => "three numbers `(x y z)`",
        G::atom => "an atom `(pred ...)`",
        G::negation => "`(not ...)`",
        G::literal => "a literal",
        G::conjunction => "`(and ...)`",
        G::formula => "a formula",
        G::noise => "`noise`",
        G::outcome => "an outcome `(p CHANGES)`",
        G::deictic_ref => "a deictic reference `(?y RESTRICTION)`",
        G::rule => "`(rule ...)`",
        G::default_rule => "`(default ...)`",
        G::learned_action => "`(action ...)`",
        G::predicate_decl => "a predicate `(name ?arg ...)`",
        G::types => "`(:types ...)`",
        G::predicates => "`(:predicates ...)`",
        G::action_decl => "`(:action ...)`",
        G::domain => "`(domain ...)`",
        G::model => "`(model ...)`",
        G::scenario => "`(scenario ...)`",
        G::list => "a list `( ... )`",
        G::EOI => "end of file",
        G::action_clause => "`:action`",
        G::deictic_clause => "`:deictic`",
        G::context_clause => "`:context`",
        G::outcomes_clause => "`:outcomes`",
        G::outcome_support => "`:support N`",
        G::model_instance => "a model `(name \"file.urdf\" ...)`",
        G::object_decl => "an object `(name type ...)`",
        _ => "",
    };
    if !fixed.is_empty() {
        return fixed.to_string();
    }
    let raw = format!("{r:?}");
    match raw.strip_prefix("kw_") {
        Some("action_key") => "`:action`".to_string(),
        Some(word) => {
            let sections = [
                "types",
                "predicates",
                "deictic",
                "context",
                "outcomes",
                "models",
                "objects",
                "relations",
                "locks",
                "blocks",
                "configs",
                "collect",
                "tasks",
                "expect",
            ];
            if sections.contains(&word) {
                format!("`:{word}`")
            } else {
                format!("`{word}`")
            }
        }
        None => format!("`{}`", raw.replace('_', " ")),
    }
}

/// Parses again with pest's error detail on, which also records the literal tokens
/// (`)`, `:action`) that were expected. It costs time, so only failing inputs pay it.
pub(super) fn detailed_error(start: G, text: &str) -> pest::error::Error<G> {
    pest::set_error_detail(true);
    let result = CapelParser::parse(start, text);
    pest::set_error_detail(false);
    match result {
        Err(e) => e,
        // INVARIANT: the same input failed a moment ago; report a generic error if not.
        Ok(_) => pest::error::Error::new_from_pos(
            pest::error::ErrorVariant::CustomError {
                message: "syntax error".to_string(),
            },
            pest::Position::from_start(text),
        ),
    }
}

/// Maps pest's error on `text` (the file as the parser saw it: after recovery, with items
/// blanked) to a problem in `src`.
pub(super) fn syntax_error(e: pest::error::Error<G>, text: &str, src: &Source) -> Problem {
    let literals: Vec<String> = e
        .parse_attempts()
        .map(|a| {
            a.expected_tokens()
                .into_iter()
                .map(|t| t.to_string())
                // Parentheses and `:keywords`; words and number pieces are named by rules.
                .filter(|t| t == "(" || t == ")" || (t.starts_with(':') && t.len() > 1))
                .map(|t| format!("`{t}`"))
                .collect()
        })
        .unwrap_or_default();
    let span = token_span(&e.location, text);
    let found = if span.start >= text.len() {
        "end of file".to_string()
    } else {
        format!("`{}`", &text[span.start..span.end])
    };
    match e.variant {
        pest::error::ErrorVariant::ParsingError {
            positives,
            negatives,
        } => {
            let mut expected: Vec<String> = positives
                .into_iter()
                .filter(|r| !matches!(r, G::COMMENT | G::WHITESPACE | G::comment_text))
                .map(token_name)
                .collect();
            expected.extend(literals);
            expected.sort();
            expected.dedup();
            let list = or_list(&expected);
            if expected.iter().any(|t| t == "`)`")
                && let Some(open) = unclosed_at(text, span.start)
                && text[open..span.start].contains('\n')
            {
                return unclosed(text, open, &found, span.start, src);
            }
            let unexpected: Vec<String> = negatives.into_iter().map(token_name).collect();
            let message = if list.is_empty() {
                format!("unexpected {found}")
            } else {
                format!("expected {list}, found {found}")
            };
            let mut p = Problem::error("capel::syntax", message, span)
                .label(if list.is_empty() {
                    "not expected here".to_string()
                } else {
                    format!("expected {list}")
                })
                .in_source(src);
            // A misspelled keyword: the expected word nearest to the one found.
            let words: Vec<&str> = expected
                .iter()
                .filter_map(|t| t.strip_prefix('`')?.strip_suffix('`'))
                .filter(|t| {
                    t.trim_start_matches(':')
                        .chars()
                        .all(|c| c.is_ascii_alphabetic() || c == '-')
                })
                .collect();
            p = p.replace_with(crate::syntax::nearest::closest(
                &text[span.start..span.end],
                &words,
            ));
            p = p.help(if !unexpected.is_empty() {
                format!("{} cannot appear here", unexpected.join(", "))
            } else if found == "end of file" {
                "a `(` is missing its `)`".to_string()
            } else {
                syntax_help(&found)
            });
            p
        }
        pest::error::ErrorVariant::CustomError { message } => {
            Problem::error("capel::syntax", message, span)
                .label("here")
                .in_source(src)
        }
    }
}

/// The whole token at pest's error location, not just its first byte, within `text`.
fn token_span(location: &pest::error::InputLocation, text: &str) -> Span {
    let span = match *location {
        pest::error::InputLocation::Pos(p) => Span::new(p, p),
        pest::error::InputLocation::Span((a, b)) => Span::new(a, b),
    };
    let end = text[span.start.min(text.len())..]
        .char_indices()
        .find(|&(i, c)| c.is_whitespace() || (i > 0 && (c == '(' || c == ')')))
        .map(|(i, c)| span.start + if i == 0 { c.len_utf8() } else { i })
        .unwrap_or(text.len());
    Span::new(
        span.start.min(text.len()),
        end.max(span.start).min(text.len()),
    )
}

/// `a`, `a or b`, `a, b or c`; empty for no tokens.
fn or_list(expected: &[String]) -> String {
    match expected.len() {
        0 => String::new(),
        1 => expected[0].clone(),
        _ => {
            let (last, rest) = expected
                .split_last()
                .map(|(l, r)| (l.clone(), r.to_vec()))
                .unwrap_or_default();
            format!("{} or {last}", rest.join(", "))
        }
    }
}

/// A `(` whose `)` is missing, reported where it opens rather than where the parser
/// noticed (often lines later).
fn unclosed(text: &str, open: usize, found: &str, at: usize, src: &Source) -> Problem {
    let head_end = text[open + 1..]
        .find(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .map_or(text.len(), |i| open + 1 + i);
    let head = &text[open..head_end];
    let line = text[..at].matches('\n').count() + 1;
    Problem::error(
        "capel::syntax::unclosed",
        format!("`{head}` is missing its `)`"),
        Span::new(open, head_end),
    )
    .label("opened here, never closed")
    .help(format!(
        "close it with `)` where the form ends; the parser found {found} on line {line} instead"
    ))
    .fix({
        // The file as written: recovery may have blanked the items after `open`.
        let end = close_at(src.inner(), open, at);
        Fix {
            span: Span::new(end, end),
            text: ")".to_string(),
        }
    })
    .in_source(src)
}

/// Where the missing `)` of the form opened at `open` goes: after the last token written
/// before `at`, where the parser noticed (comments and blank lines skipped).
fn close_at(text: &str, open: usize, at: usize) -> usize {
    let at = at.min(text.len());
    let mut end = open;
    let mut line_start = open;
    for line in text[open..at].split_inclusive('\n') {
        let code = line.split(';').next().unwrap_or_default();
        if !code.trim().is_empty() {
            end = line_start + code.trim_end().len();
        }
        line_start += line.len();
    }
    end
}

fn syntax_help(found: &str) -> String {
    if found.starts_with("`?") {
        "variables appear as arguments of atoms and in `:deictic` references".to_string()
    } else if found == "`)`" {
        "a form is missing something before its `)`; see docs/src/formats.md for the file formats"
            .to_string()
    } else {
        "see docs/src/formats.md#file-formats for what may appear here".to_string()
    }
}
