//! libPRADA's text formats (Lang's libPRADA and Höfer's fork, `relational::`): NID rule
//! sets (`rules.dat`: `ACTION:`/`CONTEXT:`/`OUTCOMES:` blocks, `<no-change>`,
//! `<noise>`, a `default()` rule), experiences as state-action-state text (`sas_sas`)
//! and the symbol file (`symbols.dat`), read and written to and from capel's model AST,
//! experience records and domains.
//!
//! Names. libPRADA's variables are `X Y Z V W U` (argument indices 0..5) and its
//! objects are integers 10..99; capel's variables are named by binding order (`?x ?y ?z
//! ?w ...`) and its objects by name. An object `oN` with 10 <= N <= 99 is libPRADA's
//! `N`; otherwise objects are numbered from 10 in name order and the numbering is kept
//! in a `# capel objects:` comment, which the reader honours.
//!
//! Semantics (`rules.rs`). libPRADA binds a rule's free (deictic) variables jointly: the
//! rule covers an example when exactly one substitution, with values different from the
//! action's arguments, makes the whole context true (two deictic variables may take one
//! object). capel binds references one after another, each to the one object not yet
//! bound that satisfies its own restriction, then tests the context. A libPRADA rule
//! with at most one deictic variable is read exactly (its restriction is every context
//! literal that mentions the variable); with more, the reference of each variable takes
//! the literals that mention it and earlier variables only, and the converted rule can
//! cover different examples (reported). A capel rule is written with its restrictions
//! and context joined; libPRADA covers the same examples when the rule has at most one
//! reference and its context does not mention it (reported otherwise). capel's model
//! header, directions and per-action default rules, and each rule's split into
//! restrictions and context, go in `# capel` comments that libPRADA skips, so a capel
//! file converted to libPRADA and back is the same model.

mod blocks;
mod experiences;
mod rules;
mod symbols;

pub use experiences::{experiences_to_sas, sas_to_experiences};
pub use rules::{model_to_prada, prada_to_model};
pub use symbols::{domain_to_symbols, symbols_to_domain};

use miette::Diagnostic;
use thiserror::Error;

/// The most objects libPRADA numbers (10..=99).
pub const MAX_OBJECTS: usize = 90;

/// Why a libPRADA file cannot be read, or a capel file cannot be written as one.
#[derive(Debug, Error, Diagnostic)]
pub enum LibpradaError {
    /// The text is not libPRADA's format.
    #[error("line {line}: {message}")]
    #[diagnostic(
        code(capel::libprada::syntax),
        help(
            "libPRADA rules are `ACTION:`/`CONTEXT:`/`OUTCOMES:` blocks; experiences are a state line, an action line `push(12)` and a state line"
        )
    )]
    Syntax {
        /// The line (1-based).
        line: usize,
        /// What is wrong there.
        message: String,
    },

    /// The input says something the other format cannot (more objects or variables than
    /// libPRADA numbers, objects named in a rule, `# capel:` comments that hold no model).
    #[error("{message}")]
    #[diagnostic(code(capel::libprada::unsupported), help("{help}"))]
    Unsupported {
        /// What cannot be converted.
        message: String,
        /// How to get a file that converts.
        help: String,
    },
}

impl LibpradaError {
    pub(crate) fn syntax(line: usize, message: impl Into<String>) -> Self {
        LibpradaError::Syntax {
            line,
            message: message.into(),
        }
    }

    pub(crate) fn unsupported(message: impl Into<String>, help: impl Into<String>) -> Self {
        LibpradaError::Unsupported {
            message: message.into(),
            help: help.into(),
        }
    }
}

/// What a text file holds, judged by its content.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A capel model (`(model ...`).
    CapelModel,
    /// A capel domain (`(domain ...`).
    CapelDomain,
    /// capel experiences, JSON Lines.
    CapelExperiences,
    /// libPRADA rules (`ACTION:` blocks).
    PradaRules,
    /// libPRADA's symbol file (`name arity action|primitive ...` lines).
    PradaSymbols,
    /// libPRADA's state-action-state experiences.
    PradaExperiences,
}

/// The kind of `text` (`None` when it is none of them).
pub fn detect(text: &str) -> Option<FileKind> {
    let body: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with(';') && !l.starts_with('#'))
        .collect();
    let first = body.first()?;
    if first.starts_with("(model") {
        return Some(FileKind::CapelModel);
    }
    if first.starts_with("(domain") {
        return Some(FileKind::CapelDomain);
    }
    if first.starts_with('{') {
        return Some(FileKind::CapelExperiences);
    }
    if body.contains(&"ACTION:") {
        return Some(FileKind::PradaRules);
    }
    let symbol_line = |l: &&str| {
        let w: Vec<&str> = l.split_whitespace().collect();
        w.len() >= 3 && w[1].parse::<usize>().is_ok() && !w[0].contains('(')
    };
    if body.iter().all(|l| symbol_line(l) || l.starts_with('[')) {
        return Some(FileKind::PradaSymbols);
    }
    if first.contains('(') || first.is_empty() {
        return Some(FileKind::PradaExperiences);
    }
    None
}

/// libPRADA's name of variable `i` (`X Y Z V W U`).
pub(crate) fn var_char(i: usize) -> Option<char> {
    ['X', 'Y', 'Z', 'V', 'W', 'U'].get(i).copied()
}

/// A literal of libPRADA text: `-on(X Y)`, `inA(12)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct PLit {
    pub positive: bool,
    pub pred: String,
    pub args: Vec<String>,
}

impl PLit {
    pub fn write(&self) -> String {
        format!(
            "{}{}({})",
            if self.positive { "" } else { "-" },
            self.pred,
            self.args.join(" ")
        )
    }
}

/// The literals of one line of libPRADA text (`box(X) -glued(X) on(X Y)`).
pub(crate) fn parse_lits(text: &str, line: usize) -> Result<Vec<PLit>, LibpradaError> {
    let mut out = Vec::new();
    let mut rest = text.trim();
    while !rest.is_empty() {
        let (positive, body) = match rest.strip_prefix('-') {
            Some(b) => (false, b),
            None => (true, rest),
        };
        let open = body
            .find('(')
            .ok_or_else(|| LibpradaError::syntax(line, format!("`{rest}` is not a literal")))?;
        let close = body[open..]
            .find(')')
            .map(|c| c + open)
            .ok_or_else(|| LibpradaError::syntax(line, format!("`{rest}`: no `)`")))?;
        let pred = body[..open].trim();
        if pred.is_empty() || !pred.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(LibpradaError::syntax(
                line,
                format!("`{pred}` is not a symbol name"),
            ));
        }
        let args = body[open + 1..close]
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|a| !a.is_empty())
            .map(str::to_string)
            .collect();
        out.push(PLit {
            positive,
            pred: pred.to_string(),
            args,
        });
        rest = body[close + 1..].trim_start();
    }
    Ok(out)
}

/// Object numbering between capel names and libPRADA's integers.
#[derive(Clone, Debug, Default)]
pub(crate) struct Objects {
    /// `(capel name, libPRADA number)`.
    pub pairs: Vec<(String, u32)>,
    /// Whether the numbering is not the plain `oN <-> N` and must be written down.
    pub explicit: bool,
}

impl Objects {
    /// A numbering for `names`: `oN -> N` when every name is of that form with
    /// 10 <= N <= 99, else 10, 11, ... in name order.
    pub fn for_names(names: &[String]) -> Result<Self, LibpradaError> {
        let plain = |n: &str| {
            n.strip_prefix('o')
                .and_then(|d| d.parse::<u32>().ok())
                .filter(|d| (10..=99).contains(d) && n == format!("o{d}"))
        };
        if names.iter().all(|n| plain(n).is_some()) {
            return Ok(Objects {
                pairs: names
                    .iter()
                    .map(|n| (n.clone(), plain(n).unwrap_or_default()))
                    .collect(),
                explicit: false,
            });
        }
        if names.len() > MAX_OBJECTS {
            return Err(LibpradaError::unsupported(
                format!(
                    "{} objects, but libPRADA numbers at most {MAX_OBJECTS} (10..99)",
                    names.len()
                ),
                "split the experiences by scene",
            ));
        }
        let mut sorted = names.to_vec();
        sorted.sort_by_key(|a| natural(a));
        Ok(Objects {
            pairs: sorted.into_iter().zip(10u32..).collect(),
            explicit: true,
        })
    }

    pub fn number(&self, name: &str) -> Option<u32> {
        self.pairs.iter().find(|(n, _)| n == name).map(|(_, i)| *i)
    }

    pub fn name(&self, number: u32) -> String {
        self.pairs
            .iter()
            .find(|(_, i)| *i == number)
            .map_or_else(|| format!("o{number}"), |(n, _)| n.clone())
    }

    /// `# capel objects: o1=10 o2=11`.
    pub fn comment(&self) -> String {
        let parts: Vec<String> = self.pairs.iter().map(|(n, i)| format!("{n}={i}")).collect();
        format!("# capel objects: {}", parts.join(" "))
    }

    /// The numbering of a `# capel objects:` comment line.
    pub fn from_comment(line: &str) -> Option<Self> {
        let rest = line.trim().strip_prefix("# capel objects:")?;
        let mut pairs = Vec::new();
        for p in rest.split_whitespace() {
            let (n, i) = p.split_once('=')?;
            pairs.push((n.to_string(), i.parse().ok()?));
        }
        Some(Objects {
            pairs,
            explicit: true,
        })
    }
}

/// Sort key: `o2` before `o10`.
fn natural(s: &str) -> (String, u64, String) {
    let digits_at = s.find(|c: char| c.is_ascii_digit()).unwrap_or(s.len());
    let (head, tail) = s.split_at(digits_at);
    let end = tail
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(tail.len());
    (
        head.to_string(),
        tail[..end].parse().unwrap_or(0),
        tail[end..].to_string(),
    )
}

/// A capel atom `(on o22 o13)` as predicate and arguments.
pub(crate) fn split_atom(a: &str) -> Option<(&str, Vec<&str>)> {
    let inner = a.trim().strip_prefix('(')?.strip_suffix(')')?;
    let mut parts = inner.split_whitespace();
    let pred = parts.next()?;
    Some((pred, parts.collect()))
}
