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

/// `(domain NAME (:types ...) (:predicates ...) (:action ...)...)`: the vocabulary that
/// models and scenarios of this domain use.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// The domain's name, which models and scenarios give as `:domain NAME`.
    pub name: Ident,
    /// Object types; each is also a unary predicate, `(handle o3)`.
    pub types: Vec<Ident>,
    /// State predicates beside the types, with their parameters.
    pub predicates: Vec<PredicateDecl>,
    /// Relational action symbols with their parameters (`push ?o`). Learned actions
    /// `c1..cK` take the signature of the template they were learned for.
    pub actions: Vec<ActionDecl>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the whole form was written.
    pub loc: Loc,
}

/// `(jointOpen ?o)`: a predicate and its parameter names (the arity is their count).
#[derive(Clone, Debug, PartialEq)]
pub struct PredicateDecl {
    /// The predicate's name, e.g. `jointOpen`.
    pub name: Ident,
    /// The parameter variables, without their `?`.
    pub params: Vec<Ident>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the whole form was written.
    pub loc: Loc,
}

impl PredicateDecl {
    /// How many arguments the predicate takes.
    pub fn arity(&self) -> usize {
        self.params.len()
    }
}

/// `(:action push ?o)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionDecl {
    /// The action template's name, e.g. `push`.
    pub name: Ident,
    /// The parameter variables, without their `?`.
    pub params: Vec<Ident>,
    /// Whole-line `;` comments written just before it, kept by the printer.
    pub comments: Comments,
    /// Where the whole form was written.
    pub loc: Loc,
}

impl ActionDecl {
    /// How many arguments the action takes.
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

    /// The action template called `name`.
    pub fn action(&self, name: &str) -> Option<&ActionDecl> {
        self.actions.iter().find(|a| a.name.node == name)
    }
}
