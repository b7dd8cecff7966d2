//! libPRADA's symbol file (`symbols.dat`: `name arity action|primitive binary` lines)
//! to and from capel domains.

use std::fmt::Write as _;

use super::error::LibpradaError;
use crate::syntax::ast::{ActionDecl, Comments, Domain, PredicateDecl};
use crate::syntax::{Loc, Spanned};

/// The symbols of `domain` (types and predicates as primitive symbols) and the action
/// symbols `actions` (`(name, arity)`: the domain's templates, a model's learned
/// actions), actions first.
pub fn domain_to_symbols(domain: &Domain, actions: &[(String, usize)]) -> String {
    let mut s = String::new();
    for (a, n) in actions {
        let _ = writeln!(s, "{a} {n} action binary");
    }
    for t in &domain.types {
        let _ = writeln!(s, "{} 1 primitive binary", t.node);
    }
    for p in &domain.predicates {
        let _ = writeln!(s, "{} {} primitive binary", p.name.node, p.arity());
    }
    s
}

fn params(n: usize) -> Vec<Spanned<String>> {
    const NAMES: [&str; 6] = ["o", "b", "c", "d", "e", "f"];
    (0..n)
        .map(|i| {
            Spanned::unspanned(
                NAMES
                    .get(i)
                    .map_or_else(|| format!("a{i}"), |s| (*s).to_string()),
            )
        })
        .collect()
}

/// A capel domain `name` of a symbol file: primitive symbols become predicates (libPRADA
/// has no object types), action symbols action templates; a symbol listed twice counts
/// once. Derived symbols (conjunction, count, ...) are not supported.
pub fn symbols_to_domain(text: &str, name: &str) -> Result<Domain, LibpradaError> {
    let mut predicates: Vec<PredicateDecl> = Vec::new();
    let mut actions: Vec<ActionDecl> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        if l.starts_with('[') {
            break; // the types section
        }
        let w: Vec<&str> = l.split_whitespace().collect();
        let (Some(sym), Some(arity), Some(kind)) = (w.first(), w.get(1), w.get(2)) else {
            return Err(LibpradaError::syntax(
                i + 1,
                "expected `name arity kind range`",
            ));
        };
        let arity: usize = arity
            .parse()
            .map_err(|_| LibpradaError::syntax(i + 1, format!("`{arity}` is not an arity")))?;
        match *kind {
            "action" => {
                if !actions.iter().any(|a| a.name.node == *sym) {
                    actions.push(ActionDecl {
                        name: Spanned::unspanned(sym.to_string()),
                        params: params(arity),
                        comments: Comments::default(),
                        loc: Loc::default(),
                    });
                }
            }
            "primitive" => {
                if !predicates.iter().any(|p| p.name.node == *sym) {
                    predicates.push(PredicateDecl {
                        name: Spanned::unspanned(sym.to_string()),
                        params: params(arity),
                        comments: Comments::default(),
                        loc: Loc::default(),
                    });
                }
            }
            other => {
                return Err(LibpradaError::unsupported(
                    format!("line {}: `{sym}` is a `{other}` symbol", i + 1),
                    "capel domains have primitive predicates only: define derived symbols as rules' literals",
                ));
            }
        }
    }
    Ok(Domain {
        name: Spanned::unspanned(name.to_string()),
        types: Vec::new(),
        predicates,
        actions,
        comments: Comments::default(),
        loc: Loc::default(),
    })
}
