//! Step one: text -> pest pairs -> spanned AST. The only module that touches pest.
//!
//! Syntax errors come from pest (one per file: pest stops at the first) and are mapped in
//! [`error`]; errors found while building the AST (unknown or repeated properties, values
//! of the wrong shape, missing clauses) are all collected and reported together. The
//! builder files mirror `ast/`: [`formula`], [`domain`], [`model`], [`scenario`], with
//! the `:key value` engine they share in [`property`].

mod builder;
mod domain;
mod error;
mod formula;
mod grammar;
mod model;
mod nesting;
mod property;
mod recover;
mod scenario;

use pest::Parser as _;

use super::ast::{Conjunction, File};
use super::diagnostics::{Diagnostics, Problem, source};
use super::span::Span;

use error::{detailed_error, syntax_error};

pub use recover::Partial;
pub use scenario::{DEFAULT_MAX_ACTIONS, EXPECTATION_KINDS};

use recover::MAX_SYNTAX_ERRORS;

use builder::{Builder, Pending, comment, span_of};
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
