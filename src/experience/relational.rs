//! Experiences in relational form: atoms interned against the domain's symbols, the
//! action symbol resolved (the `action` field, or the domain's single action applied to
//! `object`).

use std::path::Path;

use crate::logic::{Example, LogicError, State, Symbols, parse_ground_atom};
use crate::syntax::{Diagnostics, Problem, Span};

use super::jsonl::{Line, LineProblems, read_experiences};
use super::record::Experience;

/// The relational example of one experience.
pub fn to_example(e: &Experience, symbols: &mut Symbols) -> Result<Example, LogicError> {
    let action = match &e.action {
        Some(name) => symbols
            .action(name)
            .ok_or_else(|| LogicError::UnknownAction { name: name.clone() })?,
        None => {
            let mut all = symbols.actions();
            match (all.next(), all.next()) {
                (Some((a, _)), None) => a,
                _ => {
                    return Err(LogicError::AmbiguousAction {
                        count: symbols.actions().count(),
                    });
                }
            }
        }
    };
    let arity = symbols.action_arity(action);
    if arity != 1 {
        return Err(LogicError::Arity {
            name: symbols.action_name(action).to_string(),
            expected: arity,
            found: 1,
        });
    }
    let object = symbols.intern_object(&e.object)?;
    let mut before = Vec::with_capacity(e.before.len());
    for a in &e.before {
        before.push(parse_ground_atom(a, symbols)?);
    }
    let mut after = Vec::with_capacity(e.after.len());
    for a in &e.after {
        after.push(parse_ground_atom(a, symbols)?);
    }
    Ok(Example::new(
        action,
        vec![object],
        State::new(before),
        State::new(after),
    ))
}

/// The first type atom an example adds or removes, as text.
fn type_change(ex: &Example, symbols: &Symbols) -> Option<String> {
    let atom = ex
        .added
        .iter()
        .chain(&ex.removed)
        .find(|a| symbols.is_type(a.pred()))?;
    let args: Vec<&str> = atom.args().map(|o| symbols.object_name(o)).collect();
    Some(format!(
        "({} {})",
        symbols.predicate_name(atom.pred()),
        args.join(" ")
    ))
}

/// Experiences read from a file with their relational form.
#[derive(Clone, Debug)]
pub struct Dataset {
    /// The experiences, in file order.
    pub experiences: Vec<Experience>,
    /// Their relational examples, one per experience.
    pub examples: Vec<Example>,
    /// Where each was written.
    pub lines: Vec<Line>,
}

/// Reads a `.jsonl` file and converts every experience; every bad line is reported.
pub fn read_examples(path: &Path, symbols: &mut Symbols) -> Result<Dataset, Diagnostics> {
    let (records, src) = read_experiences(path)?;
    let mut diags = LineProblems::default();
    let mut data = Dataset {
        experiences: Vec::new(),
        examples: Vec::new(),
        lines: Vec::new(),
    };
    if records.is_empty() {
        return Err(Problem::error(
            "capel::experience::empty",
            format!("`{}` holds no experiences", path.display()),
            Span::default(),
        )
        .label("empty")
        .help("collect some with `capel collect SCENARIO -o DATA.jsonl`: nothing can be learned or scored from no experience")
        .in_source(&src)
        .into());
    }
    for (e, line) in records {
        match to_example(&e, symbols) {
            Ok(ex) if let Some(atom) = type_change(&ex, symbols) => diags.push(
                format!("type-change {atom}"),
                Problem::error(
                    "capel::experience::type-change",
                    format!(
                        "{}:{}: the action changes `{atom}`, an object's type",
                        path.display(),
                        line.number
                    ),
                    line.span,
                )
                .label("in this experience")
                .help("an object's type holds in every state: write the same type atoms in `before` and `after`")
                .in_source(&src),
            ),
            Ok(ex) => {
                data.examples.push(ex);
                data.experiences.push(e);
                data.lines.push(line);
            }
            Err(err) => diags.push(
                err.to_string(),
                Problem::error(
                    "capel::experience::atom",
                    format!("{}:{}: {err}", path.display(), line.number),
                    line.span,
                )
                .label("in this experience")
                .help(
                    miette::Diagnostic::help(&err)
                        .map(|h| h.to_string())
                        .unwrap_or_else(|| "check the experience against the domain".to_string()),
                )
                .in_source(&src),
            ),
        }
    }
    diags.finish().into_result(data)
}
