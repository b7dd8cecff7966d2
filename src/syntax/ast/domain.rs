//! A domain: the state symbols (object types and predicates) and the action templates.
//!
//! ```text
//! (domain furniture
//!   (:types frame plane handle knob latch1 latch2 box)
//!   (:predicates (blocked ?o) (blocking ?o) (joint ?o) (jointOpen ?o) (jointClosed ?o))
//!   (:action push ?o))
//! ```

use super::comments::Comments;
use super::formula::Ident;
use crate::syntax::span::Loc;

#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub name: Ident,
    /// Object types; each is also a unary predicate, `(handle o3)`.
    pub types: Vec<Ident>,
    pub predicates: Vec<PredicateDecl>,
    /// Relational action symbols with their parameters (`push ?o`). Learned actions
    /// `c1..cK` take the signature of the template they were learned for.
    pub actions: Vec<ActionDecl>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

/// `(jointOpen ?o)`: a predicate and its parameter names (the arity is their count).
#[derive(Clone, Debug, PartialEq)]
pub struct PredicateDecl {
    pub name: Ident,
    pub params: Vec<Ident>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

impl PredicateDecl {
    pub fn arity(&self) -> usize {
        self.params.len()
    }
}

/// `(:action push ?o)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionDecl {
    pub name: Ident,
    pub params: Vec<Ident>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    pub loc: Loc,
}

impl ActionDecl {
    pub fn arity(&self) -> usize {
        self.params.len()
    }
}

impl Domain {
    /// The arity of a state symbol: 1 for a type, the declared arity for a predicate.
    pub fn arity_of(&self, symbol: &str) -> Option<usize> {
        if self.types.iter().any(|t| t.node == symbol) {
            return Some(1);
        }
        self.predicates
            .iter()
            .find(|p| p.name.node == symbol)
            .map(PredicateDecl::arity)
    }

    pub fn action(&self, name: &str) -> Option<&ActionDecl> {
        self.actions.iter().find(|a| a.name.node == name)
    }
}
