//! Experiences in relational form: atoms interned against the domain's symbols, the
//! action symbol resolved (the `action` field, or the domain's single action applied to
//! `object`).

use std::path::Path;

use crate::logic::{Example, LogicError, State, Symbols, parse_ground_atom};
use crate::syntax::{Diagnostics, Problem, Span, source};

use super::jsonl::{Line, stream_experiences};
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

/// Reads a `.jsonl` file as a stream and converts every experience as it is read; every
/// bad line is reported (with its number, before any caller learns from the data), and
/// memory holds the experiences and their examples, not the file's text.
pub fn read_examples(path: &Path, symbols: &mut Symbols) -> Result<Dataset, Diagnostics> {
    let mut data = Dataset {
        experiences: Vec::new(),
        examples: Vec::new(),
        lines: Vec::new(),
    };
    let name = path.display();
    let read = stream_experiences(path, |e, line| {
        let problem = match to_example(&e, symbols) {
            Ok(ex) if let Some(atom) = type_change(&ex, symbols) => (
                format!("type-change {atom}"),
                Problem::error(
                    "capel::experience::type-change",
                    format!(
                        "{name}:{}: the action changes `{atom}`, an object's type",
                        line.number
                    ),
                    line.span,
                )
                .label("in this experience")
                .help("an object's type holds in every state: write the same type atoms in `before` and `after`"),
            ),
            Ok(ex) => {
                data.examples.push(ex);
                data.experiences.push(e);
                data.lines.push(*line);
                return Vec::new();
            }
            Err(err) => (
                err.to_string(),
                Problem::error(
                    "capel::experience::atom",
                    format!("{name}:{}: {err}", line.number),
                    line.span,
                )
                .label("in this experience")
                .help(
                    miette::Diagnostic::help(&err)
                        .map(|h| h.to_string())
                        .unwrap_or_else(|| "check the experience against the domain".to_string()),
                ),
            ),
        };
        vec![problem]
    })?;
    if read == 0 {
        return Err(Problem::error(
            "capel::experience::empty",
            format!("`{name}` holds no experiences"),
            Span::default(),
        )
        .label("empty")
        .help("collect some with `capel collect SCENARIO -o DATA.jsonl`: nothing can be learned or scored from no experience")
        .in_source(&source(&name.to_string(), ""))
        .into());
    }
    Ok(data)
}
