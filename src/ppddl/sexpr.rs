//! S-expressions: capel terms and literals as PPDDL text, `and`/`forall`/`probabilistic`
//! formulas, decimal probabilities and PPDDL names, for the domain and problem writers.

use crate::syntax::ast::{Literal, Term};

/// The predicate the export adds for the objects actions may be applied to.
pub const GRASPABLE: &str = "graspable";

fn term(t: &Term, names: &[(String, String)]) -> String {
    match t {
        Term::Var(v) => {
            let renamed = names
                .iter()
                .find(|(from, _)| from == &v.node)
                .map(|(_, to)| to.clone());
            format!("?{}", renamed.unwrap_or_else(|| v.node.clone()))
        }
        Term::Const(c) => c.node.clone(),
    }
}

pub(super) fn literal(l: &Literal, names: &[(String, String)]) -> String {
    let mut s = format!("({}", l.atom.predicate.node);
    for t in &l.atom.args {
        s.push(' ');
        s.push_str(&term(t, names));
    }
    s.push(')');
    if l.positive { s } else { format!("(not {s})") }
}

pub(super) fn and(parts: &[String]) -> String {
    if parts.is_empty() {
        "(and)".to_string()
    } else {
        format!("(and {})", parts.join(" "))
    }
}

/// `(forall (?a - T) (forall (?b - U) body))`: one variable per quantifier, which
/// every reader accepts (pddlgym's parser takes one).
pub(super) fn forall(params: &[String], body: String) -> String {
    params
        .iter()
        .rev()
        .fold(body, |inner, p| format!("(forall ({p}) {inner})"))
}

/// A probability as a plain decimal with a point (`0.8`, `1.0`, `0.0005`): the number
/// syntax every PPDDL reader accepts (no exponent).
pub fn decimal(p: f64) -> String {
    let p = if p.is_finite() {
        p.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = format!("{p}");
    if s.contains('.') { s } else { format!("{s}.0") }
}

/// A name PPDDL accepts: letters, digits, `-` and `_`, starting with a letter.
pub(super) fn ppddl_name(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_alphabetic()) {
        out.insert(0, 'm');
    }
    out
}

/// `(probabilistic P1 E1 ...)` of a rule's outcomes that change something.
pub(super) fn probabilistic(effects: &[(f64, String)]) -> String {
    format!(
        "(probabilistic {})",
        effects
            .iter()
            .map(|(p, e)| format!("{} {e}", decimal(*p)))
            .collect::<Vec<_>>()
            .join(" ")
    )
}

/// `(pred a b)` as its predicate and arguments.
pub(super) fn split_atom(a: &str) -> Option<(&str, Vec<&str>)> {
    let inner = a.trim().strip_prefix('(')?.strip_suffix(')')?;
    let mut parts = inner.split_whitespace();
    let pred = parts.next()?;
    Some((pred, parts.collect()))
}
