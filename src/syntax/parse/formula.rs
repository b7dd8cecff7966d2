//! Formulas: atoms, literals and conjunctions, shared by every file kind.

use pest::iterators::Pair;

use super::builder::{Builder, children, ident, span_of, variable};
use super::grammar::Rule as G;
use crate::syntax::ast::{Atom, Conjunction, Literal, Term};
use crate::syntax::span::Loc;

impl Builder {
    fn term(&mut self, pair: Pair<'_, G>) -> Term {
        match pair.as_rule() {
            G::variable => Term::Var(variable(&pair)),
            _ => Term::Const(ident(&pair)),
        }
    }

    pub(super) fn atom(&mut self, pair: Pair<'_, G>) -> Atom {
        let loc = Loc(span_of(&pair));
        let mut inner = children(pair).filter(|p| p.as_rule() != G::COMMENT);
        let predicate = inner.next().map(|p| ident(&p)).unwrap_or_default();
        let args = inner.map(|p| self.term(p)).collect();
        Atom {
            predicate,
            args,
            loc,
        }
    }

    fn literal(&mut self, pair: Pair<'_, G>) -> Literal {
        let inner = children(pair).find(|p| p.as_rule() != G::COMMENT);
        match inner {
            Some(p) if p.as_rule() == G::negation => {
                let atom = children(p)
                    .find(|p| p.as_rule() == G::atom)
                    .map(|a| self.atom(a));
                Literal::neg(atom.unwrap_or_else(|| Atom::new("", vec![])))
            }
            Some(p) => Literal::pos(self.atom(p)),
            None => Literal::pos(Atom::new("", vec![])),
        }
    }

    pub(super) fn formula(&mut self, pair: Pair<'_, G>) -> Conjunction {
        let loc = Loc(span_of(&pair));
        let Some(inner) = children(pair).find(|p| p.as_rule() != G::COMMENT) else {
            return Conjunction::default();
        };
        let literals = match inner.as_rule() {
            G::conjunction => children(inner)
                .filter(|p| p.as_rule() == G::literal)
                .map(|l| self.literal(l))
                .collect(),
            _ => vec![self.literal(inner)],
        };
        Conjunction { literals, loc }
    }
}
