//! A rule's effect: its outcomes that change something as weighted PPDDL conjunctions,
//! in branches by the options its context leaves open under change semantics.

use super::rule_view::RuleView;
use super::sexpr::{and, literal};
use super::writer::Writer;
use crate::logic::Semantics;
use crate::syntax::Real;
use crate::syntax::ast::{Literal, OutcomeDecl, OutcomeEffect, RuleDecl};

/// The outcomes that change something, as `(probability, PPDDL conjunction)`; the
/// probabilities sum to at most 1 (an excess of the printed rounding is taken from the
/// largest).
fn effects(r: &RuleDecl, names: &[(String, String)], types: &[&str]) -> Vec<(f64, String)> {
    let mut out: Vec<(f64, String)> = Vec::new();
    for o in &r.outcomes {
        let p = o.probability.node.get();
        if let OutcomeEffect::Changes(c) = &o.effect
            && p > 0.0
        {
            let lits: Vec<String> = c
                .literals
                .iter()
                .filter(|l| !types.contains(&l.atom.predicate.node.as_str()))
                .map(|l| literal(l, names))
                .collect();
            if !lits.is_empty() {
                out.push((p, and(&lits)));
            }
        }
    }
    let sum: f64 = out.iter().map(|(p, _)| p).sum();
    if sum > 1.0
        && let Some(max) = out.iter_mut().max_by(|a, b| a.0.total_cmp(&b.0))
    {
        max.0 -= sum - 1.0;
    }
    out
}

/// One branch of a rule's effect: the condition on which outcomes are options (empty
/// under Pasula semantics, where every outcome always is) and the outcomes that change
/// something, with their probabilities there.
pub(super) type Branch = (Vec<String>, Vec<(f64, String)>);

/// Under change semantics at most this many outcomes of one rule may be undecided by
/// its context (each doubles the branches).
pub(super) const MAX_UNDECIDED: usize = 10;

/// The branches of rule `r`'s effect (see [`Branch`]). Under change semantics an
/// outcome is an option where all its literals are false: where the rule's context
/// decides that, nothing is written; for the `u` outcomes it leaves open there is one
/// branch per subset of them, with the options' probabilities renormalised as capel's
/// learner, scorer and planner do. `None` when `u` exceeds [`MAX_UNDECIDED`].
pub(super) fn effect_branches(
    r: &RuleDecl,
    view: &RuleView<'_>,
    map: &[String],
    names: &[(String, String)],
    w: &Writer<'_>,
    sem: Semantics,
) -> Option<Vec<Branch>> {
    if sem == Semantics::Pasula {
        let effects = effects(r, names, w.types);
        return Some(if effects.is_empty() {
            Vec::new()
        } else {
            vec![(Vec::new(), effects)]
        });
    }
    let same = |a: &Literal, b: &Literal| a.positive == b.positive && a.atom == b.atom;
    let mut noise = 0.0;
    // Outcomes that are always options, and the undecided ones with the literals the
    // context leaves open.
    let mut always: Vec<&OutcomeDecl> = Vec::new();
    let mut undecided: Vec<(&OutcomeDecl, Vec<&Literal>)> = Vec::new();
    for o in &r.outcomes {
        let p = o.probability.node.get();
        let OutcomeEffect::Changes(c) = &o.effect else {
            noise += p;
            continue;
        };
        if p <= 0.0
            || c.literals
                .iter()
                .any(|l| view.pre.iter().any(|q| same(q, l)))
        {
            continue; // never an option: the context says a literal already holds
        }
        let open: Vec<&Literal> = c
            .literals
            .iter()
            .filter(|l| {
                let flipped = Literal {
                    positive: !l.positive,
                    atom: l.atom.clone(),
                };
                !view.pre.iter().any(|q| same(q, &flipped))
            })
            .collect();
        if open.is_empty() {
            always.push(o);
        } else {
            undecided.push((o, open));
        }
    }
    if undecided.len() > MAX_UNDECIDED {
        return None;
    }
    let mut out = Vec::new();
    for subset in 0u32..1 << undecided.len() {
        let mut conds = Vec::new();
        let mut options: Vec<&OutcomeDecl> = always.clone();
        for (i, (o, open)) in undecided.iter().enumerate() {
            if subset >> i & 1 == 1 {
                options.push(o);
                conds.extend(open.iter().map(|l| w.neg(l, view, map)));
            } else {
                let held: Vec<String> = open.iter().map(|l| w.lit(l, view, map)).collect();
                conds.push(match held.as_slice() {
                    [one] => one.clone(),
                    _ => format!("(or {})", held.join(" ")),
                });
            }
        }
        let mass = noise
            + options
                .iter()
                .map(|o| o.probability.node.get())
                .sum::<f64>();
        if mass <= 0.0 {
            continue;
        }
        let mut sub = r.clone();
        sub.outcomes = options
            .iter()
            .map(|o| {
                let mut o = (*o).clone();
                o.probability.node = Real(o.probability.node.get() / mass);
                o
            })
            .collect();
        let effects = effects(&sub, names, w.types);
        if !effects.is_empty() {
            out.push((conds, effects));
        }
    }
    Some(out)
}
