//! The AST builder's state and the pair helpers every builder file shares: forms taken
//! apart, comments kept for the printer, spans and names.

use pest::iterators::Pair;

use super::grammar::Rule as G;
use crate::syntax::ast::{Comments, Ident};
use crate::syntax::diagnostics::{Problem, Source};
use crate::syntax::span::{Loc, Span, Spanned};

/// Builds the AST of one file from its pairs, collecting every problem it finds.
pub(super) struct Builder {
    pub(super) src: Source,
    pub(super) problems: Vec<Problem>,
    /// The comments given to an item (the others are lost when the file is printed).
    pub(super) kept: Vec<Span>,
}

impl Builder {
    /// A builder for the file `src`, with no problems found yet.
    pub(super) fn new(src: Source) -> Self {
        Builder {
            src,
            problems: Vec::new(),
            kept: Vec::new(),
        }
    }

    /// Records a problem, placed in the file's source.
    pub(super) fn problem(&mut self, p: Problem) {
        self.problems.push(p.in_source(&self.src));
    }
}

/// A form `(KEYWORD NAME PROPERTY... CHILD...)` taken apart: its location, name and
/// property pairs, and its other children each with the comments written before it.
pub(super) struct Form<'a> {
    pub(super) loc: Loc,
    pub(super) name: Ident,
    pub(super) props: Vec<Pair<'a, G>>,
    pub(super) children: Vec<(Pending, Pair<'a, G>)>,
}

impl<'a> Form<'a> {
    /// Takes the form `pair` apart.
    pub(super) fn of(pair: Pair<'a, G>) -> Self {
        let mut form = Form {
            loc: Loc(span_of(&pair)),
            name: Ident::default(),
            props: Vec::new(),
            children: Vec::new(),
        };
        let mut pending = Vec::new();
        for item in children(pair) {
            match item.as_rule() {
                G::COMMENT => pending.push(comment(&item)),
                G::name if form.name.node.is_empty() => form.name = ident(&item),
                G::property => form.props.push(item),
                _ => form.children.push((std::mem::take(&mut pending), item)),
            }
        }
        form
    }
}

/// Comments read and not yet given to an item: their text and where they are.
pub(super) type Pending = Vec<(String, Span)>;

impl Builder {
    /// Gives the pending comments to the item that follows them; the printer keeps them.
    pub(super) fn attach(&mut self, pending: &mut Pending) -> Comments {
        let taken = std::mem::take(pending);
        self.kept.extend(taken.iter().map(|(_, span)| *span));
        Comments(taken.into_iter().map(|(text, _)| text).collect())
    }
}

/// A comment's text (see `comment_text`) and where it is.
pub(super) fn comment(pair: &Pair<'_, G>) -> (String, Span) {
    (comment_text(pair), span_of(pair))
}

/// A comment's text without its `;`, one leading space and trailing blanks.
fn comment_text(pair: &Pair<'_, G>) -> String {
    let text = pair
        .clone()
        .into_inner()
        .next()
        .map(|p| p.as_str())
        .unwrap_or("");
    text.strip_prefix(' ')
        .unwrap_or(text)
        .trim_end()
        .to_string()
}

/// Where a pair is in the file.
pub(super) fn span_of(pair: &Pair<'_, G>) -> Span {
    pair.as_span().into()
}

/// A name as it is written, with its span.
pub(super) fn ident(pair: &Pair<'_, G>) -> Ident {
    Spanned::new(pair.as_str().to_string(), span_of(pair))
}

/// A variable's name without its `?`.
pub(super) fn variable(pair: &Pair<'_, G>) -> Ident {
    Spanned::new(pair.as_str()[1..].to_string(), span_of(pair))
}

/// The children of a pair without keywords (fixed words carry no content).
pub(super) fn children<'a>(pair: Pair<'a, G>) -> impl Iterator<Item = Pair<'a, G>> {
    pair.into_inner().filter(|p| !is_keyword(p.as_rule()))
}

/// The fixed words of the grammar (`kw_*` rules).
fn is_keyword(r: G) -> bool {
    matches!(
        r,
        G::kw_action
            | G::kw_action_key
            | G::kw_and
            | G::kw_block
            | G::kw_blocks
            | G::kw_collect
            | G::kw_config
            | G::kw_configs
            | G::kw_context
            | G::kw_default
            | G::kw_deictic
            | G::kw_domain
            | G::kw_expect
            | G::kw_lock
            | G::kw_locks
            | G::kw_model
            | G::kw_models
            | G::kw_not
            | G::kw_objects
            | G::kw_outcomes
            | G::kw_predicates
            | G::kw_relations
            | G::kw_rule
            | G::kw_scenario
            | G::kw_task
            | G::kw_tasks
            | G::kw_types
    )
}
