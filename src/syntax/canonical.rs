//! The canonical order of a model: literals sorted, outcomes by probability with noise
//! last, rules by action and context, actions by name (`c2` before `c10`). Printing a
//! model prints it in this order, so `parse(print(m))` is `canonical_model(m)`.

use std::cmp::Ordering;

use super::ast::{Conjunction, File, Literal, Model, OutcomeDecl, OutcomeEffect, RuleDecl, Term};
use super::inline::{atom, conj, outcome_text};

/// The canonical form of a file: what `parse(print(file))` gives.
pub fn canonical(file: &File) -> File {
    match file {
        File::Model(m) => File::Model(canonical_model(m)),
        other => other.clone(),
    }
}

/// Sorts a model into canonical order (see the module docs).
pub fn canonical_model(model: &Model) -> Model {
    let mut m = model.clone();
    for a in &mut m.actions {
        for r in &mut a.rules {
            sort_conj(&mut r.context);
            for d in &mut r.deictic {
                sort_conj(&mut d.restriction);
            }
            sort_outcomes(&mut r.outcomes);
        }
        a.rules.sort_by_cached_key(rule_key);
        if let Some(d) = &mut a.default {
            sort_outcomes(&mut d.outcomes);
        }
    }
    m.actions
        .sort_by(|x, y| natural_cmp(&x.name.node, &y.name.node));
    m
}

fn sort_conj(c: &mut Conjunction) {
    c.literals.sort_by(literal_cmp);
}

fn literal_cmp(a: &Literal, b: &Literal) -> Ordering {
    (&a.atom.predicate.node, term_key(&a.atom.args), !a.positive).cmp(&(
        &b.atom.predicate.node,
        term_key(&b.atom.args),
        !b.positive,
    ))
}

fn term_key(args: &[Term]) -> Vec<(bool, &str)> {
    args.iter()
        .map(|t| (!t.is_var(), t.ident().node.as_str()))
        .collect()
}

fn sort_outcomes(os: &mut [OutcomeDecl]) {
    for o in os.iter_mut() {
        if let OutcomeEffect::Changes(c) = &mut o.effect {
            sort_conj(c);
        }
    }
    os.sort_by(|a, b| {
        a.is_noise()
            .cmp(&b.is_noise())
            .then(
                b.probability
                    .node
                    .quantized()
                    .total_cmp(&a.probability.node.quantized()),
            )
            .then_with(|| outcome_text(a).cmp(&outcome_text(b)))
    });
}

fn rule_key(r: &RuleDecl) -> (String, String, String, String) {
    let deictic: Vec<String> = r
        .deictic
        .iter()
        .map(|d| format!("(?{} {})", d.var.node, conj(&d.restriction)))
        .collect();
    (
        atom(&r.action),
        conj(&r.context),
        deictic.join(" "),
        r.name.as_ref().map(|n| n.node.clone()).unwrap_or_default(),
    )
}

/// `c2` before `c10`: digit runs compare as numbers.
pub fn natural_cmp(a: &str, b: &str) -> Ordering {
    fn chunks(s: &str) -> Vec<(bool, String)> {
        let mut out: Vec<(bool, String)> = Vec::new();
        for c in s.chars() {
            let digit = c.is_ascii_digit();
            match out.last_mut() {
                Some((d, text)) if *d == digit => text.push(c),
                _ => out.push((digit, c.to_string())),
            }
        }
        out
    }
    let (ca, cb) = (chunks(a), chunks(b));
    for (x, y) in ca.iter().zip(cb.iter()) {
        let ord = match (x, y) {
            ((true, p), (true, q)) => {
                let (p, q) = (p.trim_start_matches('0'), q.trim_start_matches('0'));
                p.len().cmp(&q.len()).then_with(|| p.cmp(q))
            }
            _ => x.1.cmp(&y.1),
        };
        if ord != Ordering::Equal {
            return ord;
        }
    }
    ca.len().cmp(&cb.len()).then_with(|| a.cmp(b))
}
