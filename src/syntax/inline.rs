//! The one-line text of the small forms — terms, atoms, literals, conjunctions, outcomes,
//! vectors and joint thresholds — that the printer, the canonical order and diagnostics
//! share.

use super::ast::{Atom, Conjunction, JointBound, Literal, OutcomeDecl, OutcomeEffect, Term};
use super::real::Real;

/// A term as written: `?x` or `o1`.
pub fn term(t: &Term) -> String {
    match t {
        Term::Var(v) => format!("?{}", v.node),
        Term::Const(c) => c.node.clone(),
    }
}

/// An atom as written: `(on o1 o2)`.
pub fn atom(a: &Atom) -> String {
    let mut s = format!("({}", a.predicate.node);
    for t in &a.args {
        s.push(' ');
        s.push_str(&term(t));
    }
    s.push(')');
    s
}

/// A literal: the atom, or `(not ...)` around it.
pub fn literal(l: &Literal) -> String {
    if l.positive {
        atom(&l.atom)
    } else {
        format!("(not {})", atom(&l.atom))
    }
}

/// Always `(and ...)`, even for one literal, so every conjunction reads alike.
pub fn conj(c: &Conjunction) -> String {
    let mut s = String::from("(and");
    for l in &c.literals {
        s.push(' ');
        s.push_str(&literal(l));
    }
    s.push(')');
    s
}

/// An outcome: `(0.7 (and ...))` or `(0.1 noise)`, with `:support` when recorded.
pub(super) fn outcome_text(o: &OutcomeDecl) -> String {
    let support = o
        .support
        .as_ref()
        .map_or(String::new(), |n| format!(" :support {}", n.node));
    match &o.effect {
        OutcomeEffect::Noise => format!("({} noise{support})", o.probability.node),
        OutcomeEffect::Changes(c) => format!("({} {}{support})", o.probability.node, conj(c)),
    }
}

/// Three reals in parentheses: `(0.0 0.0 -1.0)`.
pub(super) fn vec3(v: &[Real; 3]) -> String {
    format!("({} {} {})", v[0], v[1], v[2])
}

/// A joint threshold: `:open-above 0.3`, `:closed-below 0.1`.
pub(super) fn bound(b: JointBound, open: bool) -> String {
    let word = if open { "open" } else { "closed" };
    match b {
        JointBound::Above(x) => format!(":{word}-above {x}"),
        JointBound::Below(x) => format!(":{word}-below {x}"),
    }
}
