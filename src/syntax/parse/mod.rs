//! Step one: text -> pest pairs -> spanned AST. The only module that touches pest.
//!
//! Syntax errors come from pest (one per file: pest stops at the first) and are mapped in
//! [`error`]; errors found while building the AST (unknown or repeated properties, values
//! of the wrong shape, missing clauses) are all collected and reported together. The
//! builder files mirror `ast/`: [`formula`], [`domain`], [`model`], [`scenario`], with
//! the `:key value` engine they share in [`property`].

mod domain;
mod error;
mod formula;
mod model;
mod nesting;
mod property;
mod recover;
mod scenario;

use pest::Parser as _;
use pest::iterators::Pair;

use super::ast::{Comments, Conjunction, File, Ident};
use super::diagnostics::{Diagnostics, Problem, Source, source};
use super::span::{Loc, Span, Spanned};

use error::{detailed_error, syntax_error};

pub use recover::Partial;
pub use scenario::{DEFAULT_MAX_ACTIONS, EXPECTATION_KINDS};

use recover::MAX_SYNTAX_ERRORS;

/// The parser pest derives from `grammar/capel.pest`. Its `Rule` enum names grammar
/// rules; it is used as `G` here so that it never meets the AST's rules.
mod grammar {
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/capel.pest"]
    pub struct CapelParser;
}

use grammar::{CapelParser, Rule as G};

/// The `:keys` a form takes, by the word that opens it (`model`, `action`, `rule`,
/// `default`, `scenario`, `object`, `instance`, `lock`, `block`, `config`, `collect`,
/// `task`, an expectation kind) or, for a section, its keyword (`domain`'s
/// `:types`...): what an editor completes after `:`.
pub fn property_keys(form: &str) -> &'static [&'static str] {
    match form {
        "domain" => &[":types", ":predicates", ":action"],
        "model" => model::MODEL_KEYS,
        "action" => model::ACTION_KEYS,
        "rule" => &[":action", ":deictic", ":context", ":outcomes"],
        "default" => &[":outcomes"],
        "outcome" => &[":support"],
        "scenario" => &[
            ":domain",
            ":models",
            ":objects",
            ":relations",
            ":locks",
            ":blocks",
            ":configs",
            ":collect",
            ":tasks",
            ":expect",
        ],
        "instance" => scenario::INSTANCE_KEYS,
        "object" => scenario::OBJECT_KEYS,
        "lock" => scenario::LOCK_KEYS,
        "block" => scenario::BLOCK_KEYS,
        "config" => scenario::CONFIG_KEYS,
        "collect" => scenario::COLLECT_KEYS,
        "task" => scenario::TASK_KEYS,
        "effect" => scenario::EFFECT_KEYS,
        "never" => scenario::NEVER_KEYS,
        "plan" => scenario::PLAN_KEYS,
        "snapshot" => scenario::SNAPSHOT_KEYS,
        _ => &[],
    }
}

/// Parses one file of any kind. `path` names the file in diagnostics.
pub fn parse_file(text: &str, path: &str) -> Result<File, Diagnostics> {
    let partial = parse_partial(text, path);
    match partial.file {
        Some(file) => partial.problems.into_result(file),
        None => Err(partial.problems),
    }
}

/// Parses one file as far as it goes: after a syntax error, the item it is in is set
/// aside and parsing goes on (module `recover`), so every item's problems are reported.
pub fn parse_partial(text: &str, path: &str) -> Partial {
    let src = source(path, text);
    if let Some(p) = nesting::too_deep(text) {
        return Partial::new(None, vec![p.in_source(&src)], Vec::new());
    }
    let mut work = std::borrow::Cow::Borrowed(text);
    let mut problems = Vec::new();
    let mut skipped = Vec::new();
    while problems.len() < MAX_SYNTAX_ERRORS {
        let pairs = match CapelParser::parse(G::file, &work) {
            Ok(pairs) => pairs,
            Err(_) => {
                let e = detailed_error(G::file, &work);
                let at = match e.location {
                    pest::error::InputLocation::Pos(p) => p,
                    pest::error::InputLocation::Span((a, _)) => a,
                };
                let p = syntax_error(e, &work, &src);
                let unclosed = p.code == "capel::syntax::unclosed";
                problems.push(p);
                match recover::repair(work.to_mut(), at, unclosed) {
                    Some(skip) => skipped.extend(skip),
                    None => break,
                }
                continue;
            }
        };
        let comments: Vec<Span> = pairs
            .clone()
            .flatten()
            .filter(|p| p.as_rule() == G::COMMENT)
            .map(|p| span_of(&p))
            .collect();
        let mut b = Builder::new(src.clone());
        let file = b.file(pairs);
        let kept: std::collections::HashSet<(usize, usize)> =
            b.kept.iter().map(|s| (s.start, s.end)).collect();
        let dropped = comments
            .into_iter()
            .filter(|s| !kept.contains(&(s.start, s.end)))
            .collect();
        problems.extend(b.problems);
        if file.is_none() {
            problems.push(
                Problem::error("capel::syntax", "empty file", Span::default())
                    .help(
                        "a capel file holds one `(domain ...)`, `(model ...)` or `(scenario ...)`",
                    )
                    .in_source(&src),
            );
        }
        return Partial::new(file, problems, skipped).dropping(dropped);
    }
    Partial::new(None, problems, skipped)
}

impl Builder {
    /// The file's one form, with the comments before it.
    fn file(&mut self, mut pairs: pest::iterators::Pairs<'_, G>) -> Option<File> {
        let mut file = None;
        let mut comments = Pending::new();
        for item in pairs.next()?.into_inner() {
            let kind = item.as_rule();
            match kind {
                G::COMMENT => comments.push(comment(&item)),
                G::domain | G::model | G::scenario => {
                    let leading = self.attach(&mut comments);
                    file = Some(match kind {
                        G::domain => File::Domain(self.domain(item, leading)),
                        G::model => File::Model(self.model(item, leading)),
                        _ => File::Scenario(self.scenario(item, leading)),
                    });
                }
                // Comments after the file's form belong to no item.
                _ => {}
            }
        }
        file
    }
}

/// Parses a file that must be a domain.
pub fn parse_domain(text: &str, path: &str) -> Result<super::ast::Domain, Diagnostics> {
    match parse_file(text, path)? {
        File::Domain(d) => Ok(d),
        other => Err(wrong_kind(&other, "domain", text, path)),
    }
}

/// Parses a file that must be a model (rule file).
pub fn parse_model(text: &str, path: &str) -> Result<super::ast::Model, Diagnostics> {
    match parse_file(text, path)? {
        File::Model(m) => Ok(m),
        other => Err(wrong_kind(&other, "model", text, path)),
    }
}

/// Parses a file that must be a scenario.
pub fn parse_scenario(text: &str, path: &str) -> Result<super::ast::Scenario, Diagnostics> {
    match parse_file(text, path)? {
        File::Scenario(s) => Ok(s),
        other => Err(wrong_kind(&other, "scenario", text, path)),
    }
}

/// Parses a goal or condition: a conjunction or a single literal, e.g. from `--goal`.
pub fn parse_formula(text: &str, path: &str) -> Result<Conjunction, Diagnostics> {
    let src = source(path, text);
    if let Some(p) = nesting::too_deep(text) {
        return Err(p.in_source(&src).into());
    }
    let mut pairs = match CapelParser::parse(G::formula_input, text) {
        Ok(pairs) => pairs,
        Err(_) => {
            return Err(syntax_error(detailed_error(G::formula_input, text), text, &src).into());
        }
    };
    let mut b = Builder::new(src);
    let formula = pairs
        .next()
        .and_then(|p| p.into_inner().find(|p| p.as_rule() == G::formula));
    let conj = formula.map(|f| b.formula(f)).unwrap_or_default();
    Diagnostics::new(b.problems).into_result(conj)
}

fn wrong_kind(file: &File, expected: &str, text: &str, path: &str) -> Diagnostics {
    let src = source(path, text);
    Problem::error(
        "capel::syntax::kind",
        format!("expected a {expected} file, found a {} file", file.kind()),
        file.name().span,
    )
    .label(format!("this is a {}", file.kind()))
    .help(format!("pass a file that starts with `({expected} ...`"))
    .in_source(&src)
    .into()
}

/// Builds the AST of one file from its pairs, collecting every problem it finds.
struct Builder {
    src: Source,
    problems: Vec<Problem>,
    /// The comments given to an item (the others are lost when the file is printed).
    kept: Vec<Span>,
}

impl Builder {
    fn new(src: Source) -> Self {
        Builder {
            src,
            problems: Vec::new(),
            kept: Vec::new(),
        }
    }

    fn problem(&mut self, p: Problem) {
        self.problems.push(p.in_source(&self.src));
    }
}

/// A form `(KEYWORD NAME PROPERTY... CHILD...)` taken apart: its location, name and
/// property pairs, and its other children each with the comments written before it.
struct Form<'a> {
    loc: Loc,
    name: Ident,
    props: Vec<Pair<'a, G>>,
    children: Vec<(Pending, Pair<'a, G>)>,
}

impl<'a> Form<'a> {
    fn of(pair: Pair<'a, G>) -> Self {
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
type Pending = Vec<(String, Span)>;

impl Builder {
    /// Gives the pending comments to the item that follows them; the printer keeps them.
    fn attach(&mut self, pending: &mut Pending) -> Comments {
        let taken = std::mem::take(pending);
        self.kept.extend(taken.iter().map(|(_, span)| *span));
        Comments(taken.into_iter().map(|(text, _)| text).collect())
    }
}

fn comment(pair: &Pair<'_, G>) -> (String, Span) {
    (comment_text(pair), span_of(pair))
}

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

fn span_of(pair: &Pair<'_, G>) -> Span {
    pair.as_span().into()
}

fn ident(pair: &Pair<'_, G>) -> Ident {
    Spanned::new(pair.as_str().to_string(), span_of(pair))
}

/// A variable's name without its `?`.
fn variable(pair: &Pair<'_, G>) -> Ident {
    Spanned::new(pair.as_str()[1..].to_string(), span_of(pair))
}

/// The children of a pair without keywords (fixed words carry no content).
fn children<'a>(pair: Pair<'a, G>) -> impl Iterator<Item = Pair<'a, G>> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dropped_comment_is_found_where_it_is_when_its_text_repeats() {
        let text = "(domain d\n  ; same\n  (:predicates\n    (p ?x ; same\n    )))\n";
        let partial = parse_partial(text, "d.capel");
        let second = text.rfind("; same").unwrap_or_default();
        assert_eq!(
            partial.dropped_comments,
            vec![Span::new(second, second + "; same".len())]
        );
    }

    #[test]
    fn a_syntax_error_sets_aside_only_its_item() {
        let text = "(domain d\n  (:predicates\n    (p ?x 1)\n    (q ?y)))\n";
        let partial = parse_partial(text, "d.capel");
        let names: Vec<&str> = match &partial.file {
            Some(File::Domain(d)) => d.predicates.iter().map(|p| p.name.node.as_str()).collect(),
            _ => Vec::new(),
        };
        assert_eq!(names, ["q"], "{:?}", partial.problems);
        assert_eq!(partial.problems.problems.len(), 1);
    }
}
