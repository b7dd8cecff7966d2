//! Terms, atoms, literals and conjunctions: the logic every file kind shares.

use crate::syntax::span::{Loc, Span, Spanned};

/// A name as written: predicate, object, type, action, file name.
pub type Ident = Spanned<String>;

/// An argument: a variable `?x` (stored without the `?`) or a constant such as `o3`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Term {
    Var(Ident),
    Const(Ident),
}

impl Term {
    pub fn var(name: &str) -> Self {
        Term::Var(Spanned::unspanned(name.to_string()))
    }

    pub fn constant(name: &str) -> Self {
        Term::Const(Spanned::unspanned(name.to_string()))
    }

    pub fn ident(&self) -> &Ident {
        match self {
            Term::Var(v) | Term::Const(v) => v,
        }
    }

    pub fn is_var(&self) -> bool {
        matches!(self, Term::Var(_))
    }
}

/// `(pred t1 t2 ...)`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Atom {
    pub predicate: Ident,
    pub args: Vec<Term>,
    /// Where the whole `( ... )` was written.
    pub loc: Loc,
}

impl Atom {
    pub fn new(predicate: &str, args: Vec<Term>) -> Self {
        Atom {
            predicate: Spanned::unspanned(predicate.to_string()),
            args,
            loc: Loc::default(),
        }
    }
}

/// An atom or its negation `(not (pred ...))`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Literal {
    pub positive: bool,
    pub atom: Atom,
}

impl Literal {
    pub fn pos(atom: Atom) -> Self {
        Literal {
            positive: true,
            atom,
        }
    }

    pub fn neg(atom: Atom) -> Self {
        Literal {
            positive: false,
            atom,
        }
    }

    pub fn span(&self) -> Span {
        self.atom.loc.0
    }
}

/// `(and l1 l2 ...)`; a lone literal is read as a conjunction of one.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Conjunction {
    pub literals: Vec<Literal>,
    pub loc: Loc,
}

impl Conjunction {
    pub fn new(literals: Vec<Literal>) -> Self {
        Conjunction {
            literals,
            loc: Loc::default(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.literals.is_empty()
    }
}

impl PartialEq<Vec<Literal>> for Conjunction {
    fn eq(&self, other: &Vec<Literal>) -> bool {
        &self.literals == other
    }
}
